# Blender 3.4 headless check: imports each BVH that interop_writer wrote and
# compares every joint's world head position (and the palm, the RightHand
# bone's tail, which the importer puts at the End Site) with our forward
# kinematics at the checked frames. Exits 1 on any mismatch beyond the
# tolerance in the JSON. Then exports each motion with Blender's BVH exporter
# as <name>.blender.bvh for blender_export_check. Run:
#   blender -b --factory-startup --python blender_check.py -- <folder>
import builtins
import glob
import json
import os
import sys

import bpy

# Debian's Blender 3.4 BVH importer opens files with mode 'rU', which
# Python 3.11 rejects: drop the 'U'.
_open = builtins.open


def _open_without_u(file, mode='r', *args, **kwargs):
    return _open(file, mode.replace('U', ''), *args, **kwargs)


builtins.open = _open_without_u


def to_reachdb_axes(v):
    # The importer's default axis conversion (forward -Z, up Y) maps our
    # (x, y, z) to Blender's (x, -z, y); this is the inverse.
    return (v.x, v.z, -v.y)


def distance(a, b):
    return sum((p - q) ** 2 for p, q in zip(a, b)) ** 0.5


def check(ref_path):
    with _open(ref_path) as f:
        ref = json.load(f)
    folder = os.path.dirname(ref_path)
    before = set(bpy.data.objects)
    scene = bpy.context.scene
    # global_scale takes file units to metres: Blender's unit is the metre.
    bpy.ops.import_anim.bvh(filepath=os.path.join(folder, ref['bvh']),
                            global_scale=ref['metres_per_unit'], frame_start=1,
                            use_fps_scale=False, update_scene_fps=True,
                            update_scene_duration=True, rotate_mode='NATIVE')
    (arm,) = [o for o in bpy.data.objects if o not in before]
    bones = arm.pose.bones
    fps = scene.render.fps / scene.render.fps_base
    print(f"blender_check: {ref['name']}: armature with {len(bones)} bones, "
          f"frames {scene.frame_start}..{scene.frame_end} at {fps:.3f} fps")
    failures = 0
    worst = 0.0
    if abs(fps * ref['frame_time_s'] - 1) > 1e-6:
        print(f"blender_check: {ref['name']}: scene fps {fps} does not match the BVH frame time")
        failures += 1
    if len(bones) != len(ref['frames'][0]['joints']):
        print(f"blender_check: {ref['name']}: {len(bones)} bones, expected "
              f"{len(ref['frames'][0]['joints'])}")
        failures += 1
    for frame in ref['frames']:
        # BVH frame i is Blender frame frame_start + i when use_fps_scale is
        # off: the importer keys one Blender frame per BVH frame.
        scene.frame_set(1 + frame['frame'])
        evaluated = arm.evaluated_get(bpy.context.evaluated_depsgraph_get())
        points = {name: (evaluated.matrix_world @ evaluated.pose.bones[name].head, xyz)
                  for name, xyz in frame['joints'].items()}
        points['palm'] = (evaluated.matrix_world @ evaluated.pose.bones['RightHand'].tail, frame['palm'])
        for name, (got, expected) in points.items():
            error = distance(to_reachdb_axes(got), expected)
            worst = max(worst, error)
            if error > ref['tolerance_m']:
                failures += 1
                print(f"blender_check: {ref['name']} frame {frame['frame']} {name}: "
                      f"{to_reachdb_axes(got)} vs {expected}, {error * 1000:.3f} mm")
    print(f"blender_check: {ref['name']}: {len(ref['frames'])} frames, worst error "
          f"{worst * 1000:.4f} mm, {failures} failures")
    # Blender's exporter writes the motion back (metres, Blender's Z-up axes,
    # its own channel layout): blender_export_check reads it with our reader.
    for o in bpy.context.view_layer.objects:
        o.select_set(o == arm)
    bpy.context.view_layer.objects.active = arm
    bpy.ops.export_anim.bvh(filepath=os.path.join(folder, ref['name'] + '.blender.bvh'),
                            global_scale=1.0, frame_start=1, frame_end=ref['frame_count'],
                            rotate_mode='NATIVE', root_transform_only=False)
    bpy.data.objects.remove(arm)
    return failures


def main():
    folder = sys.argv[sys.argv.index('--') + 1]
    refs = sorted(glob.glob(os.path.join(folder, '*.json')))
    if not refs:
        print(f"blender_check: no reference JSON in {folder}")
        sys.exit(1)
    failures = sum(check(r) for r in refs)
    print(f"blender_check: {len(refs)} motions, {'FAILED' if failures else 'all within tolerance'}")
    sys.exit(1 if failures else 0)


try:
    main()
except SystemExit:
    raise
except BaseException as e:  # any Python error must fail the test, not leave Blender at 0
    import traceback
    traceback.print_exc()
    sys.exit(1)
