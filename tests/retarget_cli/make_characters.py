# Blender 3.4 headless: builds the test characters of issue 18 and exports
# them as a user's tool would (docs/retarget.md, "Tests"):
#   mixamo.fbx / .glb / .dae a Mixamo-named rig ("mixamorig:" prefix), T-pose,
#                            1.80 m, three fingers per hand, a skinned mesh
#   ue5.fbx / ue5.glb        a UE5-mannequin-named rig, A-pose (arms 45 deg
#                            down), 1.64 m, longer forearms and shanks, twist
#                            bones on arms and thighs, a root and an IK prop
#                            bone, a skinned mesh
#   cmu.bvh                  a CMU-named 31-joint mocap skeleton, T-pose, 1.72 m
#   ue5_elbow.glb            ue5 with its right forearm named elbow_r, which no
#                            convention knows (refused without --mapping)
# Run: blender -b --factory-startup --python make_characters.py -- <folder>
import math
import os
import sys

import bpy
from mathutils import Matrix, Vector


def humanoid(height, arm_scale=1.0, leg_scale=1.0, arm_drop_deg=0.0):
    """Joint positions (reachdb's body fractions, docs/skeleton.md) in
    Blender's axes: Z up, facing -Y, the character's left +X."""
    h = height
    leg_shift = (leg_scale - 1.0) * (0.530 - 0.039) * h
    up = lambda y: y * h + leg_shift
    j = {
        'hips': (0, up(0.545), 0), 'spine': (0, up(0.590), 0), 'spine1': (0, up(0.650), 0),
        'spine2': (0, up(0.720), 0), 'neck': (0, up(0.830), 0), 'head': (0, up(0.890), 0),
        'head_top': (0, up(1.0), 0),
    }
    for side, s in (('l', 1), ('r', -1)):
        shoulder = Vector((s * 0.1195 * h, up(0.810), 0))
        drop = Matrix.Rotation(-s * math.radians(arm_drop_deg), 3, 'Z')  # about reachdb's +Z
        along = drop @ Vector((s, 0, 0))
        elbow = shoulder + along * 0.186 * h
        wrist = elbow + along * 0.146 * h * arm_scale
        j['clavicle_' + side] = (s * 0.020 * h, up(0.800), 0)
        j['arm_' + side] = tuple(shoulder)
        j['forearm_' + side] = tuple(elbow)
        j['hand_' + side] = tuple(wrist)
        j['knuckles_' + side] = tuple(wrist + along * 0.060 * h)
        j['fingertip_' + side] = tuple(wrist + along * 0.108 * h)
        j['thumb_' + side] = tuple(wrist + along * 0.02 * h + Vector((0, 0, 0.02 * h)))
        j['upleg_' + side] = (s * 0.051 * h, up(0.530), 0)
        j['knee_' + side] = (s * 0.051 * h, 0.039 * h + (0.285 - 0.039) * h * leg_scale, 0)
        j['ankle_' + side] = (s * 0.051 * h, 0.039 * h, 0)
        j['toe_' + side] = (s * 0.051 * h, 0.010 * h, 0.0836 * h)
        j['toe_tip_' + side] = (s * 0.051 * h, 0.010 * h, 0.114 * h)
    # reachdb (x, y, z) -> Blender (x, -z, y)
    return {k: Vector((v[0], -v[2], v[1])) for k, v in j.items()}


def lerp(a, b, t):
    return a + (b - a) * t


def build(name, bones, with_mesh):
    """bones: (name, parent or None, head, tail) in parent-first order."""
    bpy.ops.object.select_all(action='DESELECT')
    arm_data = bpy.data.armatures.new(name)
    arm = bpy.data.objects.new('Armature', arm_data)
    bpy.context.scene.collection.objects.link(arm)
    bpy.context.view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode='EDIT')
    for bone_name, parent, head, tail in bones:
        b = arm_data.edit_bones.new(bone_name)
        b.head, b.tail = head, tail
        if parent:
            b.parent = arm_data.edit_bones[parent]
    bpy.ops.object.mode_set(mode='OBJECT')
    if not with_mesh:
        return arm
    # One thin box per bone, skinned to it alone: a skin every exporter writes.
    verts, faces, groups = [], [], []
    for bone_name, _, head, tail in bones:
        axis = tail - head
        if axis.length < 1e-6:
            continue
        frame = axis.to_track_quat('Z', 'Y').to_matrix()
        r = 0.02
        base = len(verts)
        for z in (0.0, axis.length):
            for x, y in ((-r, -r), (r, -r), (r, r), (-r, r)):
                verts.append(head + frame @ Vector((x, y, z)))
        faces += [(base, base + 1, base + 2, base + 3), (base + 4, base + 7, base + 6, base + 5)]
        faces += [(base + i, base + 4 + i, base + 4 + (i + 1) % 4, base + (i + 1) % 4)
                  for i in range(4)]
        groups.append((bone_name, range(base, base + 8)))
    mesh = bpy.data.meshes.new('Body')
    mesh.from_pydata(verts, [], faces)
    body = bpy.data.objects.new('Body', mesh)
    bpy.context.scene.collection.objects.link(body)
    for bone_name, vs in groups:
        g = body.vertex_groups.new(name=bone_name)
        g.add(list(vs), 1.0, 'REPLACE')
    body.parent = arm
    body.modifiers.new('Armature', 'ARMATURE').object = arm
    return arm


def mixamo_bones():
    j = humanoid(1.80)
    p = 'mixamorig:'
    b = [(p + 'Hips', None, j['hips'], j['spine']),
         (p + 'Spine', p + 'Hips', j['spine'], j['spine1']),
         (p + 'Spine1', p + 'Spine', j['spine1'], j['spine2']),
         (p + 'Spine2', p + 'Spine1', j['spine2'], j['neck']),
         (p + 'Neck', p + 'Spine2', j['neck'], j['head']),
         (p + 'Head', p + 'Neck', j['head'], j['head_top'])]
    for s, side in (('l', 'Left'), ('r', 'Right')):
        b += [(p + side + 'Shoulder', p + 'Spine2', j['clavicle_' + s], j['arm_' + s]),
              (p + side + 'Arm', p + side + 'Shoulder', j['arm_' + s], j['forearm_' + s]),
              (p + side + 'ForeArm', p + side + 'Arm', j['forearm_' + s], j['hand_' + s]),
              (p + side + 'Hand', p + side + 'ForeArm', j['hand_' + s], j['knuckles_' + s])]
        for finger, start in (('Thumb', j['thumb_' + s]), ('Index', None), ('Middle', None)):
            k0 = j['knuckles_' + s] if start is None else start
            if finger == 'Index':
                k0 = k0 + Vector((0, 0, 0.012))
            tip = k0 + (j['fingertip_' + s] - j['knuckles_' + s])
            parent = p + side + 'Hand'
            for n in range(1, 4):
                a, c = lerp(k0, tip, (n - 1) / 3), lerp(k0, tip, n / 3)
                b.append((p + side + 'Hand' + finger + str(n), parent, a, c))
                parent = p + side + 'Hand' + finger + str(n)
        b += [(p + side + 'UpLeg', p + 'Hips', j['upleg_' + s], j['knee_' + s]),
              (p + side + 'Leg', p + side + 'UpLeg', j['knee_' + s], j['ankle_' + s]),
              (p + side + 'Foot', p + side + 'Leg', j['ankle_' + s], j['toe_' + s]),
              (p + side + 'ToeBase', p + side + 'Foot', j['toe_' + s], j['toe_tip_' + s])]
    return b


def ue5_bones():
    j = humanoid(1.64, arm_scale=1.12, leg_scale=1.08, arm_drop_deg=45)
    b = [('root', None, Vector((0, 0, 0)), Vector((0, 0.2, 0))),
         ('pelvis', 'root', j['hips'], j['spine'])]
    spine = [j['spine'], lerp(j['spine'], j['spine1'], 0.5), j['spine1'],
             lerp(j['spine1'], j['spine2'], 0.5), j['spine2'], j['neck']]
    parent = 'pelvis'
    for n in range(5):
        b.append(('spine_0%d' % (n + 1), parent, spine[n], spine[n + 1]))
        parent = 'spine_0%d' % (n + 1)
    b += [('neck_01', 'spine_05', j['neck'], lerp(j['neck'], j['head'], 0.5)),
          ('neck_02', 'neck_01', lerp(j['neck'], j['head'], 0.5), j['head']),
          ('head', 'neck_02', j['head'], j['head_top'])]
    for s in ('l', 'r'):
        arm, fore, hand = j['arm_' + s], j['forearm_' + s], j['hand_' + s]
        b += [('clavicle_' + s, 'spine_05', j['clavicle_' + s], arm),
              ('upperarm_' + s, 'clavicle_' + s, arm, fore),
              ('upperarm_twist_01_' + s, 'upperarm_' + s, lerp(arm, fore, 0.5), fore),
              ('lowerarm_' + s, 'upperarm_' + s, fore, hand),
              ('lowerarm_twist_01_' + s, 'lowerarm_' + s, lerp(fore, hand, 0.5), hand),
              ('hand_' + s, 'lowerarm_' + s, hand, j['knuckles_' + s])]
        k, tip = j['knuckles_' + s], j['fingertip_' + s]
        b += [('middle_01_' + s, 'hand_' + s, k, lerp(k, tip, 0.5)),
              ('middle_02_' + s, 'middle_01_' + s, lerp(k, tip, 0.5), tip),
              ('thumb_01_' + s, 'hand_' + s, j['thumb_' + s], j['thumb_' + s] + (tip - k) * 0.5)]
        b += [('thigh_' + s, 'pelvis', j['upleg_' + s], j['knee_' + s]),
              ('thigh_twist_01_' + s, 'thigh_' + s, lerp(j['upleg_' + s], j['knee_' + s], 0.5),
               j['knee_' + s]),
              ('calf_' + s, 'thigh_' + s, j['knee_' + s], j['ankle_' + s]),
              ('foot_' + s, 'calf_' + s, j['ankle_' + s], j['toe_' + s]),
              ('ball_' + s, 'foot_' + s, j['toe_' + s], j['toe_tip_' + s])]
    b.append(('ik_foot_root', 'root', Vector((0, 0, 0)), Vector((0, 0.1, 0))))
    return b


def ue5_elbow_bones():
    rename = lambda n: 'elbow_r' if n == 'lowerarm_r' else n
    return [(rename(n), rename(p) if p else None, h, t) for n, p, h, t in ue5_bones()]


def cmu_bones():
    j = humanoid(1.72)
    b = [('Hips', None, j['hips'], j['spine'])]
    for s, side, short in (('l', 'Left', 'L'), ('r', 'Right', 'R')):
        b += [(short + 'HipJoint', 'Hips', j['hips'], j['upleg_' + s]),
              (side + 'UpLeg', short + 'HipJoint', j['upleg_' + s], j['knee_' + s]),
              (side + 'Leg', side + 'UpLeg', j['knee_' + s], j['ankle_' + s]),
              (side + 'Foot', side + 'Leg', j['ankle_' + s], j['toe_' + s]),
              (side + 'ToeBase', side + 'Foot', j['toe_' + s], j['toe_tip_' + s])]
    b += [('LowerBack', 'Hips', j['spine'], j['spine1']),
          ('Spine', 'LowerBack', j['spine1'], j['spine2']),
          ('Spine1', 'Spine', j['spine2'], j['neck']),
          ('Neck', 'Spine1', j['neck'], lerp(j['neck'], j['head'], 0.5)),
          ('Neck1', 'Neck', lerp(j['neck'], j['head'], 0.5), j['head']),
          ('Head', 'Neck1', j['head'], j['head_top'])]
    for s, side, short in (('l', 'Left', 'L'), ('r', 'Right', 'R')):
        k, tip = j['knuckles_' + s], j['fingertip_' + s]
        b += [(side + 'Shoulder', 'Spine1', j['clavicle_' + s], j['arm_' + s]),
              (side + 'Arm', side + 'Shoulder', j['arm_' + s], j['forearm_' + s]),
              (side + 'ForeArm', side + 'Arm', j['forearm_' + s], j['hand_' + s]),
              (side + 'Hand', side + 'ForeArm', j['hand_' + s], k),
              (side + 'FingerBase', side + 'Hand', k, lerp(k, tip, 0.5)),
              (side + 'HandIndex1', side + 'FingerBase', lerp(k, tip, 0.5), tip),
              (short + 'Thumb', side + 'Hand', j['thumb_' + s], j['thumb_' + s] + (tip - k) * 0.5)]
    return b


def clear():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def export(arm, folder, stem, formats):
    bpy.ops.object.select_all(action='SELECT')
    bpy.context.view_layer.objects.active = arm
    if 'fbx' in formats:
        bpy.ops.export_scene.fbx(filepath=os.path.join(folder, stem + '.fbx'),
                                 use_selection=False, add_leaf_bones=False, bake_anim=False)
    if 'glb' in formats:
        bpy.ops.export_scene.gltf(filepath=os.path.join(folder, stem + '.glb'),
                                  export_format='GLB', export_animations=False)
    if 'dae' in formats:
        bpy.ops.wm.collada_export(filepath=os.path.join(folder, stem + '.dae'))
    if 'bvh' in formats:
        scene = bpy.context.scene
        scene.frame_start = scene.frame_end = 1
        bpy.ops.export_anim.bvh(filepath=os.path.join(folder, stem + '.bvh'), frame_start=1,
                                frame_end=1, global_scale=1.0, root_transform_only=False)


def main():
    folder = sys.argv[sys.argv.index('--') + 1]
    os.makedirs(folder, exist_ok=True)
    for stem, bones, mesh, formats in (('mixamo', mixamo_bones, True, ('fbx', 'glb', 'dae')),
                                       ('ue5', ue5_bones, True, ('fbx', 'glb')),
                                       ('ue5_elbow', ue5_elbow_bones, False, ('glb',)),
                                       ('cmu', cmu_bones, False, ('bvh',))):
        clear()
        arm = build(stem, bones(), mesh)
        export(arm, folder, stem, formats)
        print(f"make_characters: {stem}: {len(arm.data.bones)} bones, {', '.join(formats)}")
    print("make_characters: done")


try:
    main()
except SystemExit:
    raise
except BaseException:
    import traceback
    traceback.print_exc()
    sys.exit(1)
