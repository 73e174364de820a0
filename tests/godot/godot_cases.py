"""Godot 3.2.3 reads `reachdb export --preset godot` (tests/godot/CMakeLists.txt).
   /usr/bin/python3 godot_cases.py CASE REACHDB TEST_LIBRARY_TOOL REFERENCE_TOOL WORK GODOT XVFB_RUN
setup: export_test_library's 2 x 3 height x goal.y grid exported three times
into a Godot project, clips/ as glb with --preset godot --blend-space
height,goal.y --normalize-time (so with .import sidecars), clips-fbx/ the
same as FBX, and plain/ as glb without a preset (no sidecars: Godot's
defaults), then one editor import. Godot 3.2.3 crashes at
the end of an import when the project holds a .gd file during its first
scan and never exits on a script error: it runs under a timeout and the
scripts are copied in after the import.
To measure other clips (docs/RESULTS.md, "Export"), REACHDB_GODOT_LIBRARY names
a library to use instead and REACHDB_GODOT_SELECT the export filters that pick
a height x goal.y set from it (default: --sweep grid-h-gy).
"""
import json
import os
import shutil
import subprocess
import sys

CASE, EXE, TOOL, REFERENCE, WORK, GODOT, XVFB_RUN = sys.argv[1:8]
HERE = os.path.dirname(os.path.abspath(__file__))
TOOL_SCRIPT = os.path.join(HERE, "..", "..", "scripts", "godot", "reachdb_blend_tree.gd")
PROJECT = os.path.join(WORK, "project")
LIB = os.environ.get("REACHDB_GODOT_LIBRARY", os.path.join(WORK, "library.db"))
SELECT = os.environ.get("REACHDB_GODOT_SELECT", "--sweep grid-h-gy").split()
FOLDERS = ("clips", "clips-fbx", "plain")
kToleranceM = 1e-3  # the interop tolerance
kGodotTimeoutS = 120  # an import of 12 clips takes ~20 s alone, 40 s on a busy machine


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def run(args, **kw):
    p = subprocess.run(args, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        fail("%s: exit %d\n%s%s" % (" ".join(args), p.returncode, p.stdout[-3000:], p.stderr[-3000:]))
    return p


def godot(*args):
    """godot3 under Xvfb and a timeout; a script error leaves it running, the timeout ends it."""
    try:
        return run([XVFB_RUN, "-a", GODOT, "--no-window", "--audio-driver", "Dummy", "--path", PROJECT] + list(args),
                   timeout=kGodotTimeoutS)
    except subprocess.TimeoutExpired:
        fail("godot3 %s did not exit within %d s (a script error?)" % (" ".join(args), kGodotTimeoutS))


def manifest(folder):
    with open(os.path.join(PROJECT, folder, "manifest.json")) as f:
        return json.load(f)


def bone_key(name):
    """Godot 3.2's glTF importer renames bones to snake case (LeftForeArm: left_fore_arm)."""
    return name.replace("_", "").lower()


def distance(a, b):
    return sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5


def case_setup():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(PROJECT)
    if "REACHDB_GODOT_LIBRARY" not in os.environ:
        run([TOOL, LIB])
    run([EXE, "export", LIB] + SELECT + ["--format", "glb", "--preset", "godot", "--out",
                                         os.path.join(PROJECT, "clips"), "--blend-space", "height,goal.y",
                                         "--normalize-time"])
    run([EXE, "export", LIB] + SELECT + ["--format", "fbx", "--preset", "godot", "--out",
                                         os.path.join(PROJECT, "clips-fbx")])
    run([EXE, "export", LIB] + SELECT + ["--format", "glb", "--out", os.path.join(PROJECT, "plain")])
    with open(os.path.join(PROJECT, "project.godot"), "w") as f:
        f.write('config_version=4\n\n[application]\n\nconfig/name="reachdb godot check"\n')
    godot("--editor", "--quit")
    for folder in FOLDERS:
        for c in manifest(folder)["clips"]:
            if not os.path.exists(os.path.join(PROJECT, folder, c["file"] + ".import")):
                fail("Godot did not import %s/%s" % (folder, c["file"]))
    with open(os.path.join(PROJECT, "clips", manifest("clips")["clips"][0]["file"] + ".import")) as f:
        settings = f.read()
    if "animation/fps=30" not in settings or "animation/optimizer/enabled=false" not in settings:
        fail("Godot did not keep the sidecar's settings:\n" + settings)
    for script in (TOOL_SCRIPT, os.path.join(HERE, "sample_clips.gd"), os.path.join(HERE, "check_blend_tree.gd"),
                   os.path.join(HERE, "check_util.gd")):
        shutil.copy(script, PROJECT)
    print("ok: imported %d clips" % sum(len(manifest(folder)["clips"]) for folder in FOLDERS))


def worst_errors():
    """Every bone at every frame of every clip, Godot against our FK, sampled
    in one Godot run: {folder: (worst m, where)}."""
    request, references = {}, {}
    for folder in FOLDERS:
        path = os.path.join(WORK, folder + "-reference.json")
        run([REFERENCE, LIB, os.path.join(PROJECT, folder, "manifest.json"), path])
        with open(path) as f:
            references[folder] = json.load(f)
        for c in manifest(folder)["clips"]:
            request["res://%s/%s" % (folder, c["file"])] = {"fps": c["fps"], "frames": list(range(c["frame_count"]))}
    with open(os.path.join(WORK, "request.json"), "w") as f:
        json.dump(request, f)
    out = os.path.join(WORK, "godot.json")
    godot("-s", "res://sample_clips.gd", "--", os.path.join(WORK, "request.json"), out)
    with open(out) as f:
        sampled = json.load(f)
    result = {}
    for folder in FOLDERS:
        worst, where = 0.0, ""
        for file, frames in references[folder].items():
            got = sampled["res://%s/%s" % (folder, file)]
            for frame, joints in enumerate(frames):
                bones = {bone_key(name): p for name, p in got[str(frame)].items()}
                for name, want in joints.items():
                    if bone_key(name) not in bones:
                        fail("Godot has no bone %s in %s/%s: %s" % (name, folder, file, sorted(bones)))
                    d = distance(bones[bone_key(name)], want)
                    if d > worst:
                        worst, where = d, "%s frame %d of %s" % (name, frame, file)
        result[folder] = (worst, where)
    return result


def case_clips_match_fk():
    errors = worst_errors()
    for folder, label in (("clips", "glb with the sidecars"), ("clips-fbx", "FBX with the sidecars"),
                          ("plain", "glb with Godot's defaults (15 fps, optimizer)")):
        print("%s: worst bone %.4f mm (%s)" % (label, errors[folder][0] * 1e3, errors[folder][1]))
    for folder in ("clips", "clips-fbx"):
        if errors[folder][0] > kToleranceM:
            fail("%s: a bone is %.3f mm from our forward kinematics: %s"
                 % (folder, errors[folder][0] * 1e3, errors[folder][1]))
    # The sidecar is what makes the difference: without it the same clips are off.
    if errors["plain"][0] <= kToleranceM:
        fail("without the sidecars the clips match too (%.4f mm): the check cannot tell" % (errors["plain"][0] * 1e3))
    print("OK: every bone of every frame within %g mm" % (kToleranceM * 1e3))


def case_blend_tree():
    godot("-s", "res://reachdb_blend_tree.gd", "--", "res://clips/manifest.json", "res://blend.tscn")
    out = os.path.join(WORK, "blend-check.json")
    p = godot("-s", "res://check_blend_tree.gd", "--", "res://clips/manifest.json", "res://blend.tscn", out)
    with open(out) as f:
        result = json.load(f)
    print("\n".join(l for l in p.stdout.splitlines() if l.startswith("check:")))
    m = manifest("clips")
    space = m["blend_space"]["spaces"][0]
    if result["points"] != len(space["clips"]):
        fail("checked %d points of %d" % (result["points"], len(space["clips"])))
    if result["point_worst_m"] > kToleranceM:
        fail("a clip at its own point is %.3f mm from the clip alone: %s"
             % (result["point_worst_m"] * 1e3, result["point_worst_at"]))
    if result["blends"] < len(space["triangles"]) or result["blend_worst_rad"] > result["blend_tolerance_rad"]:
        fail("blends off the path between their clips: %s" % result)
    print("OK: %d clips at their points within %.4f mm, %d blends on the path between their clips"
          % (result["points"], result["point_worst_m"] * 1e3, result["blends"]))


globals()["case_" + CASE.replace("-", "_")]()
