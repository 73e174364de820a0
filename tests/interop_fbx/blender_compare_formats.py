# Import two or more files of the same motion (FBX, glTF, and BVH once the BVH
# writer lands) into Blender 3.4 one after another and check that every
# joint's world head position agrees between them within 1 mm at every frame.
#   blender -b --factory-startup --python-exit-code 1 --python blender_compare_formats.py -- \
#       <frame count> <fps> <file> <file> [<file>...]
import builtins
import os
import sys

import bpy

TOLERANCE_M = 1e-3  # the interop tolerance


def fail(message):
    print("FAIL: " + message)
    sys.stdout.flush()
    os._exit(1)


def import_file(path, fps):
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    for action in list(bpy.data.actions):
        bpy.data.actions.remove(action)
    scene = bpy.context.scene
    scene.render.fps = round(fps)
    scene.render.fps_base = scene.render.fps / fps
    if path.endswith(".fbx"):
        bpy.ops.import_scene.fbx(filepath=path)
    elif path.endswith(".glb"):
        import numpy
        numpy.bool = bool  # Debian's Blender 3.4 glTF add-on uses numpy.bool
        bpy.ops.import_scene.gltf(filepath=path)
    elif path.endswith(".bvh"):
        # Debian's Blender 3.4 BVH importer opens with mode 'rU' (removed in Python 3.11).
        real_open = builtins.open
        builtins.open = lambda f, mode='r', *a, **k: real_open(f, mode.replace('U', ''), *a, **k)
        try:
            bpy.ops.import_anim.bvh(filepath=path, global_scale=0.01, use_fps_scale=False,
                                    update_scene_fps=False, update_scene_duration=True)
        finally:
            builtins.open = real_open
    else:
        fail("unknown file type %s" % path)
    armatures = [o for o in bpy.data.objects if o.type == 'ARMATURE']
    if len(armatures) != 1:
        fail("%s: %d armatures" % (path, len(armatures)))
    return armatures[0]


def positions(arm, frame_count):
    action = arm.animation_data.action
    start = int(round(action.frame_range[0]))
    out = []
    for f in range(frame_count):
        bpy.context.scene.frame_set(start + f)
        # Blender is Z up: its (x, y, z) is reachdb's (x, -z, y).
        out.append({b.name: (lambda h: (h.x, h.z, -h.y))(arm.matrix_world @ b.head) for b in arm.pose.bones})
    return out


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    frame_count, fps, paths = int(argv[0]), float(argv[1]), argv[2:]
    if len(paths) < 2:
        fail("give at least two files")
    first = positions(import_file(paths[0], fps), frame_count)
    for path in paths[1:]:
        other = positions(import_file(path, fps), frame_count)
        worst = 0.0
        for f in range(frame_count):
            for name, p in first[f].items():
                if name not in other[f]:
                    fail("%s has no joint %s" % (path, name))
                q = other[f][name]
                worst = max(worst, sum((a - b) ** 2 for a, b in zip(p, q)) ** 0.5)
        if worst > TOLERANCE_M:
            fail("%s differs from %s by %.6f m" % (os.path.basename(path), os.path.basename(paths[0]), worst))
        print("same: %s and %s, worst joint difference %.3g m over %d frames"
              % (os.path.basename(paths[0]), os.path.basename(path), worst, frame_count))
    print("OK: formats agree")
    sys.stdout.flush()
    os._exit(0)


try:
    main()
except Exception as e:
    import traceback
    traceback.print_exc()
    fail("exception: %r" % e)
