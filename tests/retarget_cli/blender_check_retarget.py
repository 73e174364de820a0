# Blender 3.4 headless: imports a clip reachdb wrote on a user's character
# (BVH, FBX or glb) and checks the promise on what Blender plays:
# at the last frame the hand bone's end (the mean of its child bones' heads,
# --reach-point hand-end) within 1 mm of the goal, and the feet planted (each
# foot bone's head within 1 mm of where it is at the first frame), and the
# character's skinned mesh there in FBX and glb.
#   blender -b --factory-startup --python blender_check_retarget.py -- <checks.json>
# checks.json: a list of {"clip", "hand", "goal" (reachdb axes, m), "feet", "fps",
# "meshes" (1: the character's skin, 0: none, as in BVH)}.
import builtins
import json
import os
import sys

import bpy

TOLERANCE_M = 1e-3  # the 1 mm

# Debian's Blender 3.4 BVH importer opens files with mode 'rU' (Python 3.11 rejects it).
_open = builtins.open
builtins.open = lambda file, mode='r', *a, **k: _open(file, mode.replace('U', ''), *a, **k)


def fail(message):
    print("FAIL: " + message)
    sys.stdout.flush()
    os._exit(1)


def check(path, hand, goal, feet, fps, meshes_expected):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = round(fps)
    scene.render.fps_base = scene.render.fps / fps
    if path.endswith(".fbx"):
        bpy.ops.import_scene.fbx(filepath=path)
    elif path.endswith(".glb"):
        import numpy  # Debian's glTF add-on uses numpy.bool (removed in numpy 1.24)
        numpy.bool = bool
        bpy.ops.import_scene.gltf(filepath=path)
    else:  # reachdb's BVH is in centimetres
        bpy.ops.import_anim.bvh(filepath=path, global_scale=0.01, frame_start=1,
                                use_fps_scale=False, update_scene_duration=True,
                                rotate_mode='NATIVE')
    armatures = [o for o in bpy.data.objects if o.type == 'ARMATURE']
    if len(armatures) != 1:
        fail("%d armatures imported: expected 1" % len(armatures))
    arm = armatures[0]
    action = arm.animation_data.action if arm.animation_data else None
    if action is None:
        fail("the armature plays no action")
    start, end = (int(round(f)) for f in action.frame_range)

    def ws(name):
        bone = arm.pose.bones.get(name)
        if bone is None:
            fail("bone %s missing: bones are %s" % (name, [b.name for b in arm.pose.bones]))
        h = arm.matrix_world @ bone.head
        return (h.x, h.z, -h.y)  # Blender (x, y, z) is reachdb's (x, -z, y)

    def dist(a, b):
        return sum((p - q) ** 2 for p, q in zip(a, b)) ** 0.5

    scene.frame_set(start)
    first = {f: ws(f) for f in feet}
    slide = 0.0
    for frame in range(start, end + 1):
        scene.frame_set(frame)
        slide = max([slide] + [dist(ws(f), first[f]) for f in feet])
    scene.frame_set(end)
    children = [b.name for b in arm.pose.bones if b.parent and b.parent.name == hand]
    if not children:
        fail("hand bone %s has no children" % hand)
    points = [ws(c) for c in children]
    end_point = [sum(p[k] for p in points) / len(points) for k in range(3)]
    error = dist(end_point, goal)
    meshes = [o.name for o in bpy.data.objects if o.type == 'MESH']
    print("blender_check_retarget: %s: %d bones, %d meshes, frames %d..%d, hand end %.3f mm "
          "from the goal, feet moved %.3f mm" % (os.path.basename(path), len(arm.pose.bones),
                                                 len(meshes), start, end, error * 1e3,
                                                 slide * 1e3))
    if len(meshes) != meshes_expected:
        fail("%d meshes imported: expected %d" % (len(meshes), meshes_expected))
    if error > TOLERANCE_M:
        fail("hand end %s, goal %s: %.3f mm apart" % (end_point, goal, error * 1e3))
    if slide > TOLERANCE_M:
        fail("a foot moved %.3f mm" % (slide * 1e3))


def main():
    with _open(sys.argv[sys.argv.index("--") + 1]) as f:
        checks = json.load(f)
    for c in checks:
        check(c["clip"], c["hand"], c["goal"], c["feet"], c["fps"], c["meshes"])
    print("blender_check_retarget: %d clips OK" % len(checks))
    sys.stdout.flush()
    os._exit(0)


try:
    main()
except Exception as e:
    import traceback
    traceback.print_exc()
    fail("exception: %r" % e)
