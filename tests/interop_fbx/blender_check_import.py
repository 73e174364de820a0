# Import an FBX or glTF file written by reachdb into Blender 3.4 and check it
# against reachdb's forward kinematics (reference.json from interop_clip_tool):
# one armature, one action spanning the clip's frames at its frame rate, and
# every joint's world head position within 1 mm at the sample frames.
#   blender -b --factory-startup --python-exit-code 1 --python blender_check_import.py -- \
#       <file> <reference.json> [<tolerance in metres>]
import json
import os
import sys

import bpy

# Heads of pose bones are compared in world space: they do not depend on how
# the importer orients bones (primary bone axis, roll), only on the joint
# origins. 1 mm is the interop tolerance of the issue; the measured worst,
# from float32 key values, is below 1e-6 m (docs/fbx-gltf.md).
TOLERANCE_M = 1e-3


def fail(message):
    print("FAIL: " + message)
    sys.stdout.flush()
    os._exit(1)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    if len(argv) not in (2, 3):
        fail("usage: ... -- <file> <reference.json> [<tolerance in metres>]")
    path, reference_path = argv[:2]
    tolerance_m = float(argv[2]) if len(argv) == 3 else TOLERANCE_M
    with open(reference_path) as f:
        reference = json.load(f)[os.path.basename(path)]
    fps = reference["fps"]
    frame_count = reference["frame_count"]

    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    scene = bpy.context.scene

    if path.endswith(".fbx"):
        bpy.ops.import_scene.fbx(filepath=path)
    else:
        # Debian's Blender 3.4 glTF add-on still uses numpy.bool (removed in numpy 1.24).
        import numpy
        numpy.bool = bool
        # The glTF importer turns seconds into frames at the scene's rate.
        scene.render.fps = round(fps)
        scene.render.fps_base = scene.render.fps / fps
        bpy.ops.import_scene.gltf(filepath=path)

    armatures = [o for o in bpy.data.objects if o.type == 'ARMATURE']
    if len(armatures) != 1:
        fail("%d armatures imported: expected 1" % len(armatures))
    arm = armatures[0]
    meshes = [o for o in bpy.data.objects if o.type == 'MESH']
    if len(meshes) != (1 if reference["mesh"] else 0):
        fail("%d meshes imported: expected %d" % (len(meshes), 1 if reference["mesh"] else 0))
    if reference["mesh"]:
        mesh = meshes[0]
        if not any(m.type == 'ARMATURE' and m.object == arm for m in mesh.modifiers):
            fail("mesh %s is not deformed by the armature" % mesh.name)

    if len(bpy.data.actions) != 1:
        fail("%d actions imported: expected 1 (%s)" % (len(bpy.data.actions),
                                                        [a.name for a in bpy.data.actions]))
    action = bpy.data.actions[0]
    if arm.animation_data is None or arm.animation_data.action != action:
        fail("armature does not play action %s" % action.name)
    start, end = action.frame_range
    if abs((end - start) - (frame_count - 1)) > 1e-3:
        fail("action spans frames %g..%g: expected %d frames" % (start, end, frame_count))
    scene_fps = scene.render.fps / scene.render.fps_base
    if abs(scene_fps - fps) > 1e-6 * fps:
        fail("scene frame rate %g: expected %g" % (scene_fps, fps))

    worst = 0.0
    for frame_text, joints in reference["frames"].items():
        frame = int(frame_text)
        scene.frame_set(int(round(start)) + frame)
        for name, expected in joints.items():
            bone = arm.pose.bones.get(name)
            if bone is None:
                fail("joint %s missing: bones are %s" % (name, [b.name for b in arm.pose.bones]))
            head = arm.matrix_world @ bone.head
            # Blender is Z up: its (x, y, z) is reachdb's (x, -z, y).
            got = (head.x, head.z, -head.y)
            error = sum((g - e) ** 2 for g, e in zip(got, expected)) ** 0.5
            worst = max(worst, error)
            if error > tolerance_m:
                fail("frame %d joint %s at %s: expected %s (error %.6f m)" % (frame, name, got, expected, error))
    print("OK: %s: %d bones, frames %g..%g at %g fps, worst joint error %.3g m"
          % (os.path.basename(path), len(arm.pose.bones), start, end, scene_fps, worst))
    sys.stdout.flush()
    os._exit(0)


try:
    main()
except Exception as e:  # an importer exception is a failed check, not a Blender crash
    import traceback
    traceback.print_exc()
    fail("exception: %r" % e)
