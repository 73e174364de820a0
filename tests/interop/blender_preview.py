# Look at a BVH in Blender 3.4 headless: imports it, prints the armature's
# bone count and frame range, and renders a PNG with the skeleton drawn as
# sticks at three frames of the first half (overlaid: the first grey, the
# middle frame red; for a reach out and back that is the start and the goal),
# seen from the character's front right. Run:
#   blender -b --factory-startup --python tests/interop/blender_preview.py -- in.bvh out.png [scale]
# scale: metres per file unit (0.01 for our default centimetre files).
import builtins
import math
import sys

import bpy
from mathutils import Vector

_open = builtins.open
builtins.open = lambda f, mode='r', *a, **k: _open(f, mode.replace('U', ''), *a, **k)  # Debian 'rU' shim

args = sys.argv[sys.argv.index('--') + 1:]
bvh, png = args[0], args[1]
scale = float(args[2]) if len(args) > 2 else 0.01

for o in list(bpy.data.objects):
    bpy.data.objects.remove(o)
scene = bpy.context.scene
bpy.ops.import_anim.bvh(filepath=bvh, global_scale=scale, update_scene_fps=True,
                        update_scene_duration=True, use_fps_scale=False)
arm = [o for o in bpy.data.objects if o.type == 'ARMATURE'][0]
action = arm.animation_data.action
first, last = (int(round(x)) for x in action.frame_range)
fps = scene.render.fps / scene.render.fps_base
print(f"blender_preview: {bvh}: {len(arm.data.bones)} bones, "
      f"keyed frames {first}..{last} ({last - first + 1} frames at {fps:g} fps)")

shown = sorted({first, first + (last - first) // 4, first + (last - first) // 2})
for i, frame in enumerate(shown):
    scene.frame_set(frame)
    ev = arm.evaluated_get(bpy.context.evaluated_depsgraph_get())
    t = i / max(1, len(shown) - 1)
    mat = bpy.data.materials.new(f"frame{frame}")
    mat.diffuse_color = (0.5 + 0.5 * t, 0.5 * (1 - t), 0.5 * (1 - t), 1)
    for pb in ev.pose.bones:
        head = ev.matrix_world @ pb.head
        tail = ev.matrix_world @ pb.tail
        d = tail - head
        if d.length < 1e-4:
            continue
        bpy.ops.mesh.primitive_cylinder_add(radius=0.012, depth=d.length, location=(head + tail) / 2)
        stick = bpy.context.active_object
        stick.rotation_mode = 'QUATERNION'
        stick.rotation_quaternion = Vector((0, 0, 1)).rotation_difference(d)
        stick.data.materials.append(mat)
    if frame == shown[-1]:
        palm = ev.matrix_world @ ev.pose.bones['RightHand'].tail
        print(f"blender_preview: frame {frame}: palm (Blender axes, Z up) "
              f"{tuple(round(c, 3) for c in palm)}")

# A floor, a camera in front of and to the right of the character.
bpy.ops.mesh.primitive_plane_add(size=3, location=(0, 0, 0))
bpy.ops.object.camera_add(location=(-3.4, -2.2, 1.5))
cam = bpy.context.active_object
cam.rotation_euler = (Vector((0, 0, 0.95)) - cam.location).to_track_quat('-Z', 'Y').to_euler()
scene.camera = cam
scene.render.engine = 'BLENDER_WORKBENCH'
scene.display.shading.color_type = 'MATERIAL'
scene.render.resolution_x, scene.render.resolution_y = 640, 640
scene.render.filepath = png
bpy.ops.render.render(write_still=True)
print(f"blender_preview: wrote {png}")
