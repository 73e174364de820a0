"""Imported mocap of a skeleton that is not reachdb's, exported as FBX and glb.

Writes a CMU-style mocap BVH (the 31 joints of the CMU library's BVH
conversions, 6 channels on every joint, several rotation orders, position
channels that move below the root, 120 fps, 1 s), its own forward kinematics
computed here from the channel values (independently of reachdb's reader),
imports it with the real `reachdb` and exports it as FBX and glb at its own
rate and resampled to 30 fps. reference.json holds, for every exported file,
each joint's world position (metres, the file's Y-up axes) at every frame of
that file, in the form tests/interop_fbx/blender_check_import.py,
tests/interop_js/threejs_check.mjs and assimp_clip_check read.
    mocap_setup.py REACHDB WORKDIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

FPS = 120
FRAMES = 121  # 1 s
CM_PER_UNIT = 1.0  # the file is in centimetres (reachdb import's default)

# name, parent, offset (cm), rotation channel order. The CMU BVH hierarchy.
JOINTS = [
    ("Hips", None, (0, 95, 0), "ZYX"),
    ("LHipJoint", "Hips", (0, 0, 0), "ZYX"),
    ("LeftUpLeg", "LHipJoint", (8.5, -8, 2), "XYZ"),
    ("LeftLeg", "LeftUpLeg", (0, -42, 0), "XYZ"),
    ("LeftFoot", "LeftLeg", (0, -41, 0), "XYZ"),
    ("LeftToeBase", "LeftFoot", (0, -5, 13), "ZYX"),
    ("RHipJoint", "Hips", (0, 0, 0), "ZYX"),
    ("RightUpLeg", "RHipJoint", (-8.5, -8, 2), "XYZ"),
    ("RightLeg", "RightUpLeg", (0, -42, 0), "XYZ"),
    ("RightFoot", "RightLeg", (0, -41, 0), "XYZ"),
    ("RightToeBase", "RightFoot", (0, -5, 13), "ZYX"),
    ("LowerBack", "Hips", (0, 2, 0), "ZYX"),
    ("Spine", "LowerBack", (0, 12, 0), "ZYX"),
    ("Spine1", "Spine", (0, 12, 0), "ZYX"),
    ("Neck", "Spine1", (0, 14, 0), "ZYX"),
    ("Neck1", "Neck", (0, 5, 0), "ZYX"),
    ("Head", "Neck1", (0, 6, 1), "XYZ"),
    ("LeftShoulder", "Spine1", (2, 12, 0), "ZXY"),
    ("LeftArm", "LeftShoulder", (16, 0, 0), "ZXY"),
    ("LeftForeArm", "LeftArm", (28, 0, 0), "ZXY"),
    ("LeftHand", "LeftForeArm", (25, 0, 0), "ZXY"),
    ("LeftFingerBase", "LeftHand", (3, 0, 0), "ZXY"),
    ("LeftHandIndex1", "LeftFingerBase", (4, 0, 0), "ZXY"),
    ("LThumb", "LeftHand", (2, 0, 3), "ZXY"),
    ("RightShoulder", "Spine1", (-2, 12, 0), "ZXY"),
    ("RightArm", "RightShoulder", (-16, 0, 0), "ZXY"),
    ("RightForeArm", "RightArm", (-28, 0, 0), "ZXY"),
    ("RightHand", "RightForeArm", (-25, 0, 0), "ZXY"),
    ("RightFingerBase", "RightHand", (-3, 0, 0), "ZXY"),
    ("RightHandIndex1", "RightFingerBase", (-4, 0, 0), "ZXY"),
    ("RThumb", "RightHand", (-2, 0, 3), "ZXY"),
]
LEAVES = {"LeftToeBase", "RightToeBase", "Head", "LeftHandIndex1", "LThumb",
          "RightHandIndex1", "RThumb"}
# Joints whose position channels move off their OFFSET (a stretching spine, a
# shrugging shoulder): the exporters must carry them.
MOVING = {"LowerBack": (0, 1.5, 0), "Spine1": (0, 1, 0.5), "LeftShoulder": (0.5, 2, 0),
          "RightShoulder": (-0.5, 2, 0)}
# The Head lists its rotations before its positions, as some tools write them.
ROTATIONS_FIRST = {"Head"}


def channels(name, order):
    positions = ["Xposition", "Yposition", "Zposition"]
    rotations = [axis + "rotation" for axis in order]
    return rotations + positions if name in ROTATIONS_FIRST else positions + rotations


def values(j, frame):
    """{channel: value} of joint j at a frame: positions in cm, angles in degrees."""
    name, _, offset, order = JOINTS[j]
    t = frame / FPS
    out = {}
    if name == "Hips":
        position = (20 * t, offset[1] + 3 * math.sin(2 * math.pi * 2 * t), 60 * t)
    else:
        wobble = math.sin(2 * math.pi * 1.5 * t + j)
        delta = MOVING.get(name, (0, 0, 0))
        position = tuple(o + d * wobble for o, d in zip(offset, delta))
    for axis, v in zip("XYZ", position):
        out[axis + "position"] = v
    for k, axis in enumerate("XYZ"):
        # Up to 70 degrees, each joint and axis its own phase and rate.
        amplitude = 70 if name == "Hips" and axis == "Y" else 35
        out[axis + "rotation"] = amplitude * math.sin(2 * math.pi * (0.5 + 0.3 * k) * t + 0.7 * j + k)
    if name == "Hips":
        out["Yrotation"] += 200 * t  # turning past 180 degrees: Euler curves must be unwrapped
    return out


def write_bvh(path):
    lines = ["HIERARCHY"]
    children = {}
    for j, (name, parent, _, _) in enumerate(JOINTS):
        children.setdefault(parent, []).append(j)

    def joint(j, depth):
        name, parent, offset, order = JOINTS[j]
        pad = "\t" * depth
        lines.append("%s%s %s" % (pad, "ROOT" if parent is None else "JOINT", name))
        lines.append(pad + "{")
        lines.append(pad + "\tOFFSET %.6f %.6f %.6f" % offset)
        lines.append(pad + "\tCHANNELS 6 " + " ".join(channels(name, order)))
        for c in children.get(name, []):
            joint(c, depth + 1)
        if name in LEAVES:
            lines.extend([pad + "\tEnd Site", pad + "\t{", pad + "\t\tOFFSET 0.000000 3.000000 0.000000",
                          pad + "\t}"])
        lines.append(pad + "}")

    joint(0, 0)
    lines += ["MOTION", "Frames: %d" % FRAMES, "Frame Time: %.10g" % (1.0 / FPS)]
    for f in range(FRAMES):
        row = []
        for j, (name, _, _, order) in enumerate(JOINTS):
            v = values(j, f)
            row += ["%.6f" % v[c] for c in channels(name, order)]
        lines.append(" ".join(row))
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rotation(axis, degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    i, j = {"X": (1, 2), "Y": (2, 0), "Z": (0, 1)}[axis]
    m = [[1.0 if r == k else 0.0 for k in range(4)] for r in range(4)]
    m[i][i], m[i][j], m[j][i], m[j][j] = c, -s, s, c
    return m


def world_positions(frame):
    """Every joint's world position (metres) from the values as written (6 decimals)."""
    world = {}
    out = {}
    for j, (name, parent, _, order) in enumerate(JOINTS):
        v = {c: float("%.6f" % x) for c, x in values(j, frame).items()}
        # Position channels replace the OFFSET (Blender's and Assimp's reading);
        # rotations compose in file order (intrinsic).
        local = [[1.0 if r == k else 0.0 for k in range(4)] for r in range(4)]
        for k, axis in enumerate("XYZ"):
            local[k][3] = v[axis + "position"]
        for axis in order:
            local = matmul(local, rotation(axis, v[axis + "rotation"]))
        world[name] = local if parent is None else matmul(world[parent], local)
        out[name] = [world[name][k][3] * CM_PER_UNIT / 100 for k in range(3)]
    return out


def run(reachdb, *args):
    p = subprocess.run([reachdb, *args], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("reachdb %s failed (%d): %s" % (" ".join(args), p.returncode, p.stderr))
    return p


def main():
    reachdb, work = sys.argv[1:3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    bvh = os.path.join(work, "cmu_mocap.bvh")
    write_bvh(bvh)
    library = os.path.join(work, "mocap.db")
    run(reachdb, "import", library, bvh)
    fk = [world_positions(f) for f in range(FRAMES)]
    reference = {}
    for fmt, fps, preset in [("fbx", None, None), ("glb", None, None), ("fbx", 30, None),
                             ("glb", 30, None), ("fbx", 30, "unreal")]:
        out = os.path.join(work, "%s_%s_%s" % (fmt, fps or "own", preset or "default"))
        args = ["export", library, "--format", fmt, "--out", out]
        if fps:
            args += ["--fps", str(fps)]
        if preset:
            args += ["--preset", preset]
        run(reachdb, *args)
        with open(os.path.join(out, "manifest.json")) as f:
            manifest = json.load(f)
        if manifest["skipped"] or len(manifest["clips"]) != 1:
            sys.exit("%s: the mocap clip is not written: %s" % (out, manifest["skipped"]))
        clip = manifest["clips"][0]
        skeleton = {"joint_count": len(JOINTS) + (preset == "unreal"), "joint_names": "imported-file"}
        if clip["skeleton"] != skeleton or clip["axes"] is not None:
            sys.exit("%s: skeleton %s, axes %s" % (out, clip["skeleton"], clip["axes"]))
        step = FPS // (fps or FPS)
        if clip["fps"] != (fps or FPS) or clip["frame_count"] != (FRAMES - 1) // step + 1:
            sys.exit("%s: %s fps, %s frames" % (out, clip["fps"], clip["frame_count"]))
        name = "%s_%s_%s.%s" % ("cmu", fps or FPS, preset or "default", fmt)
        shutil.copy(os.path.join(out, clip["file"]), os.path.join(work, name))
        # A resampled file's frame k is the source frame k * step (30 divides 120).
        reference[name] = {
            "fps": clip["fps"], "frame_count": clip["frame_count"], "mesh": False,
            "root_joint": preset == "unreal",
            "frames": {str(k): fk[k * step] for k in range(clip["frame_count"])},
        }
    with open(os.path.join(work, "reference.json"), "w") as f:
        json.dump(reference, f)
    print("OK: %s imported and exported as %s" % (os.path.basename(bvh), ", ".join(sorted(reference))))


main()
