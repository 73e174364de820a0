# Renders one reach clip (FBX or glb, as `reachdb export` / `reachdb synth`
# write them) in Blender 3.4 headless, from the character's right side and
# from its front-right three-quarter, at a few times of the clip, into PNGs:
#   blender -b --factory-startup --python-exit-code 1 --python scripts/render_clip.py -- \
#       CLIP OUTDIR [TIMES]
# TIMES: how many evenly spaced frames, first and last included (4). Writes
# OUTDIR/<clip>-side-fNNN.png and OUTDIR/<clip>-34-fNNN.png. The views are
# found from the skeleton, not assumed from the importer's axes: the
# character's right is LeftArm -> RightArm at the first frame, up is
# Blender's +Z, forward is up x right. A clip with a skinned mesh (the
# unreal, unity and godot presets) is drawn as its mesh, else the joints as
# sticks from each to its parent, a ball at the Head joint.
import math
import os
import sys

import bpy
from mathutils import Vector


def fail(message):
    print("render_clip: FAIL: " + message)
    sys.stdout.flush()
    os._exit(1)


def bone(arm, name):
    # Presets may prefix joint names (e.g. "mixamorig:"); match on the suffix.
    for pb in arm.pose.bones:
        if pb.name == name or pb.name.endswith(":" + name) or pb.name.endswith("_" + name):
            return pb
    fail("no bone named %s in %s" % (name, [b.name for b in arm.pose.bones]))


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    if len(argv) not in (2, 3):
        fail("usage: ... -- CLIP OUTDIR [TIMES]")
    path, outdir = argv[0], argv[1]
    times = int(argv[2]) if len(argv) > 2 else 4
    if times < 1:
        fail("TIMES %d: give 1 or more" % times)
    os.makedirs(outdir, exist_ok=True)
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    scene = bpy.context.scene
    if path.endswith(".fbx"):
        bpy.ops.import_scene.fbx(filepath=path)
    elif path.endswith(".glb") or path.endswith(".gltf"):
        import numpy
        numpy.bool = bool  # Debian's Blender 3.4 glTF add-on still uses numpy.bool
        bpy.ops.import_scene.gltf(filepath=path)
    else:
        fail("%s: give a .fbx or .glb clip" % path)
    armatures = [o for o in bpy.data.objects if o.type == 'ARMATURE']
    if len(armatures) != 1:
        fail("%d armatures in %s: expected 1" % (len(armatures), path))
    arm = armatures[0]
    meshes = [o for o in bpy.data.objects if o.type == 'MESH']
    if arm.animation_data is None or arm.animation_data.action is None:
        fail("%s has no animation" % path)
    first, last = (int(round(x)) for x in arm.animation_data.action.frame_range)
    frames = sorted({round(first + (last - first) * i / max(1, times - 1)) for i in range(times)})

    # Views from the first frame's skeleton, world space.
    scene.frame_set(first)
    world = lambda pb: arm.matrix_world @ pb.head
    right = world(bone(arm, "RightArm")) - world(bone(arm, "LeftArm"))
    right.z = 0
    right.normalize()
    up = Vector((0, 0, 1))
    forward = up.cross(right)
    heads = [world(pb) for pb in arm.pose.bones]
    height = max(h.z for h in heads) - min(h.z for h in heads)
    centre = sum(heads, Vector()) / len(heads)
    centre.z = 0.5 * height
    distance = 3.2 * height
    yaw = math.radians(50)  # as exporters/preview_png.hpp's three-quarter view
    views = {"side": right, "34": (forward * math.cos(yaw) + right * math.sin(yaw)).normalized()}

    bpy.ops.mesh.primitive_plane_add(size=4 * height, location=(centre.x, centre.y, 0))
    bpy.ops.object.camera_add()
    cam = bpy.context.active_object
    cam.data.lens = 70
    scene.camera = cam
    scene.render.engine = 'BLENDER_WORKBENCH'
    scene.display.shading.light = 'STUDIO'
    scene.render.resolution_x, scene.render.resolution_y = 480, 640
    name = os.path.splitext(os.path.basename(path))[0]
    written = 0
    for frame in frames:
        scene.frame_set(frame)
        sticks = []
        if not meshes:
            # Sticks from each joint to its parent: bone heads are the joint
            # origins in any importer; tails depend on how it orients bones.
            ev = arm.evaluated_get(bpy.context.evaluated_depsgraph_get())
            radius = 0.015 * height / 1.75
            for pb in ev.pose.bones:
                head = ev.matrix_world @ pb.head
                if pb.name.endswith("Head"):
                    bpy.ops.mesh.primitive_uv_sphere_add(radius=4 * radius, location=head)
                    sticks.append(bpy.context.active_object)
                if pb.parent is None:
                    continue
                parent = ev.matrix_world @ pb.parent.head
                d = head - parent
                if d.length < 1e-4:
                    continue
                bpy.ops.mesh.primitive_cylinder_add(radius=radius, depth=d.length,
                                                    location=(head + parent) / 2)
                stick = bpy.context.active_object
                stick.rotation_mode = 'QUATERNION'
                stick.rotation_quaternion = Vector((0, 0, 1)).rotation_difference(d)
                sticks.append(stick)
        for view, direction in views.items():
            cam.location = centre + direction * distance + Vector((0, 0, 0.1 * height))
            cam.rotation_euler = (centre - cam.location).to_track_quat('-Z', 'Y').to_euler()
            scene.render.filepath = os.path.join(outdir, "%s-%s-f%03d.png" % (name, view, frame))
            bpy.ops.render.render(write_still=True)
            written += 1
        for stick in sticks:
            bpy.data.objects.remove(stick)
    print("render_clip: %s: frames %s, %d PNGs in %s" % (path, frames, written, outdir))


main()
