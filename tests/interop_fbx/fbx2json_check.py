# Parse an FBX file written by reachdb with Blender's own fbx2json.py (the
# io_scene_fbx add-on's reference parser, which checks every node's end
# offset and every null record) and check the document's content: no output
# but the "Writing" line, Y up, the unit, the frame rate and time span, one
# animation stack, a LimbNode per joint, a key at every frame, and Euler
# curves without jumps (unwrapped).
#   /usr/bin/python3 fbx2json_check.py <fbx2json.py> <file.fbx> <reference.json>
import contextlib
import importlib.util
import io
import json
import os
import sys

KTIME = 46186158000  # FBX ticks per second
# Largest change of an Euler angle between neighbouring frames of the test
# clip; a wrap from +180 to -180 degrees would be a 360 degree step.
MAX_STEP_DEG = 45.0


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def props70(node):
    for child in node[3]:
        if child[0] == "Properties70":
            return {p[1][0]: p[1][4:] for p in child[3]}
    return {}


def children(node, name):
    return [c for c in node[3] if c[0] == name]


def main():
    fbx2json_path, path, reference_path = sys.argv[1:4]
    spec = importlib.util.spec_from_file_location("fbx2json", fbx2json_path)
    fbx2json = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fbx2json)
    captured_out, captured_err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(captured_out), contextlib.redirect_stderr(captured_err):
        fbx2json.fbx2json(path)
    lines = [l for l in (captured_out.getvalue() + captured_err.getvalue()).splitlines() if l.strip()]
    if len(lines) != 1 or not lines[0].startswith("Writing:") or "(Version 7400)" not in lines[0]:
        fail("fbx2json printed %r: expected only the Writing line for version 7400" % lines)
    json_path = os.path.splitext(path)[0] + ".json"
    with open(json_path) as f:
        doc = json.load(f)
    os.remove(json_path)
    with open(reference_path) as f:
        reference = json.load(f)[os.path.basename(path)]
    fps, frame_count = reference["fps"], reference["frame_count"]
    top = {node[0]: node for node in doc}
    for name in ("FBXHeaderExtension", "FileId", "CreationTime", "Creator", "GlobalSettings", "Documents",
                 "References", "Definitions", "Objects", "Connections", "Takes"):
        if name not in top:
            fail("top-level node %s missing" % name)

    settings = props70(top["GlobalSettings"])
    expect = {"UpAxis": 1, "UpAxisSign": 1, "FrontAxis": 2, "FrontAxisSign": 1, "CoordAxis": 0,
              "CoordAxisSign": 1, "TimeSpanStart": 0,
              "TimeSpanStop": round((frame_count - 1) * KTIME / fps)}
    for key, value in expect.items():
        if settings[key][0] != value:
            fail("GlobalSettings %s = %r: expected %r" % (key, settings[key][0], value))
    unit = settings["UnitScaleFactor"][0]
    if unit not in (1.0, 100.0):
        fail("UnitScaleFactor %r: expected 1 (cm) or 100 (m)" % unit)
    if abs(settings["CustomFrameRate"][0] - fps) > 1e-9 * fps:
        fail("CustomFrameRate %r: expected %r" % (settings["CustomFrameRate"][0], fps))

    objects = top["Objects"][3]
    stacks = [o for o in objects if o[0] == "AnimationStack"]
    if len(stacks) != 1:
        fail("%d animation stacks: expected 1" % len(stacks))
    stack = props70(stacks[0])
    if stack["LocalStop"][0] != expect["TimeSpanStop"]:
        fail("AnimationStack LocalStop %r: expected %r" % (stack["LocalStop"][0], expect["TimeSpanStop"]))
    limbs = [o for o in objects if o[0] == "Model" and o[1][2] == "LimbNode"]
    joint_count = 22 + (1 if reference["root_joint"] else 0)
    if len(limbs) != joint_count:
        fail("%d LimbNode models: expected %d" % (len(limbs), joint_count))
    attributes = [o for o in objects if o[0] == "NodeAttribute" and o[1][2] == "LimbNode"]
    if len(attributes) != joint_count:
        fail("%d LimbNode attributes: expected %d" % (len(attributes), joint_count))

    # Curves: a key at every frame, times at exact frame ticks, no Euler jumps.
    curve_target = {}
    for c in children(top["Connections"], "C"):
        if c[1][0] == "OP":
            curve_target[c[1][1]] = (c[1][2], c[1][3])
    node_kind = {o[1][0]: o[1][1].split("::")[0] for o in objects if o[0] == "AnimationCurveNode"}
    curves = [o for o in objects if o[0] == "AnimationCurve"]
    rotation_curves = 0
    expected_times = [round(i * KTIME / fps) for i in range(frame_count)]
    for curve in curves:
        fields = {c[0]: c[1][0] for c in curve[3]}
        if fields["KeyTime"] != expected_times:
            fail("curve %d key times %r...: expected one key per frame" % (curve[1][0], fields["KeyTime"][:3]))
        values = fields["KeyValueFloat"]
        if len(values) != frame_count:
            fail("curve %d has %d values: expected %d" % (curve[1][0], len(values), frame_count))
        if fields["KeyAttrRefCount"] != [frame_count]:
            fail("curve %d KeyAttrRefCount %r" % (curve[1][0], fields["KeyAttrRefCount"]))
        node_id = curve_target[curve[1][0]][0]
        if node_kind[node_id] == "R":
            rotation_curves += 1
            steps = [abs(b - a) for a, b in zip(values, values[1:])]
            if steps and max(steps) > MAX_STEP_DEG:
                fail("rotation curve %d jumps %.1f degrees: Euler angles not unwrapped" % (curve[1][0], max(steps)))
    if rotation_curves != 3 * joint_count:
        fail("%d rotation curves: expected %d" % (rotation_curves, 3 * joint_count))
    print("OK: %s parses with fbx2json, %d LimbNodes, %d curves of %d keys"
          % (os.path.basename(path), len(limbs), len(curves), frame_count))


main()
