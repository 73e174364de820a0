"""`reachdb export` test cases, one per CTest test (tests/export_cli/CMakeLists.txt).
   /usr/bin/python3 export_cases.py CASE REACHDB TEST_LIBRARY_TOOL WORK SCHEMA MOCAP_BVH COMPARE_SCRIPT [BLENDER [FK_REFERENCE]]
The setup case builds WORK/library.db: export_test_library's synthetic
humanoid motions (a 2 x 3 sweep grid + 2 loose ones) plus two imported BVH
files: `reachdb skeleton --demo-motion` (our humanoid) and a 6-joint mocap arm.
"""
import json
import os
import re
import shutil
import sqlite3
import stat
import subprocess
import sys

import jsonschema  # Debian python3-jsonschema (scripts/bootstrap)

CASE, EXE, TOOL, WORK, SCHEMA, MOCAP, COMPARE = sys.argv[1:8]
BLENDER = sys.argv[8] if len(sys.argv) > 8 else None
FK_REFERENCE = sys.argv[9] if len(sys.argv) > 9 else None
HERE = os.path.dirname(os.path.abspath(__file__))
LIB = os.path.join(WORK, "library.db")
DEMO = os.path.join(WORK, "demo.bvh")
GRID_COUNT, LOOSE_COUNT = 6, 2
NAME_RE = re.compile(r"^reach_[0-9]{6}_h[0-9]\.[0-9]{2}_v[0-9]\.[0-9]{2}_g[+-][0-9]\.[0-9]{2}[+-][0-9]\.[0-9]{2}[+-][0-9]\.[0-9]{2}\.(bvh|fbx|glb)$")


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def run(args, expect=0, stdin=None, env=None):
    p = subprocess.run([EXE] + args, input=stdin, capture_output=True, text=True,
                       env=dict(os.environ, **(env or {})))
    if p.returncode != expect:
        fail("reachdb %s: exit %d, expected %d\n%s%s" % (" ".join(args), p.returncode, expect, p.stdout, p.stderr))
    return p


def fresh(name):
    path = os.path.join(WORK, name)
    shutil.rmtree(path, ignore_errors=True)
    return path


def manifest(out):
    with open(os.path.join(out, "manifest.json")) as f:
        m = json.load(f)
    with open(SCHEMA) as f:
        jsonschema.validate(m, json.load(f))
    listed = sorted([c["file"] for c in m["clips"]] + [c["import_settings"] for c in m["clips"] if c["import_settings"]]
                    + ["manifest.json"])
    present = sorted(os.listdir(out))
    if listed != present:
        fail("%s holds %s, the manifest lists %s" % (out, present, listed))
    return m


def case_setup():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    subprocess.run([TOOL, LIB], check=True)
    run(["skeleton", "--demo-motion", "--height", "1.7", "-o", DEMO])
    run(["import", LIB, DEMO, MOCAP, "--tag", "mocap"])


def case_formats():
    for fmt in ("bvh", "fbx", "glb"):
        out = fresh("formats-" + fmt)
        p = run(["export", LIB, "--format", fmt, "--out", out, "--source", "ground-truth"])
        m = manifest(out)
        if len(m["clips"]) != GRID_COUNT + LOOSE_COUNT or m["clip_format"] != fmt:
            fail("%s: %d clips\n%s" % (fmt, len(m["clips"]), p.stdout))
        for c in m["clips"]:
            if not NAME_RE.match(c["file"]):
                fail("file name %s does not say its parameters" % c["file"])
            if c["frame_count"] != 7 or c["fps"] != 30:
                fail("%s: %d frames at %g fps" % (c["file"], c["frame_count"], c["fps"]))
        first = m["clips"][0]
        if first["units"] != ("m" if fmt == "glb" else "cm") or first["source"] != "ground-truth":
            fail("%s: units %s" % (fmt, first["units"]))
        if len(m["sweeps"]) != 1 or m["sweeps"][0]["config"]["height_m"] != [1.6, 1.8]:
            fail("sweeps: %s" % m["sweeps"])
        with open(os.path.join(out, first["file"]), "rb") as f:
            head = f.read(20)
        magic = {"bvh": b"HIERARCHY", "fbx": b"Kaydara FBX Binary", "glb": b"glTF"}[fmt]
        if not head.startswith(magic):
            fail("%s does not start with %r" % (first["file"], magic))
        print("ok %s: %d clips, manifest valid" % (fmt, len(m["clips"])))


def case_ids_stdin():
    ids = run(["query", LIB, "--tag", "grid", "--height", "1.7:", "--ids"]).stdout
    out = fresh("ids")
    run(["export", LIB, "--ids", "-", "--format", "glb", "--out", out], stdin=ids)
    m = manifest(out)
    got = [c["motion_id"] for c in m["clips"]]
    if got != [int(i) for i in ids.split()] or len(got) != 3:
        fail("exported %s for ids %s" % (got, ids.split()))
    out = fresh("ids-list")
    run(["export", LIB, "--ids", "1,2", "3", "--format", "bvh", "--out", out])
    if [c["motion_id"] for c in manifest(out)["clips"]] != [1, 2, 3]:
        fail("--ids 1,2 3")
    print("ok: ids from stdin and arguments")


def case_blend_space():
    out = fresh("blend")
    run(["export", LIB, "--sweep", "grid-h-gy", "--format", "fbx", "--out", out, "--blend-space", "height,goal.y",
         "--preset", "unity"])
    m = manifest(out)
    b = m["blend_space"]
    if m["version"] != 3 or b["axes"] != ["height", "goal.y"] or b["split_by"] != [] or len(b["spaces"]) != 1:
        fail("one blend space of the whole grid: %s" % b)
    space = b["spaces"][0]
    axes = {a["name"]: a for a in space["axes"]}
    if not space["on_grid"] or axes["height"]["values"] != [1.6, 1.8] or axes["height"]["grid_divisions"] != 1:
        fail("height axis: %s" % space)
    if axes["goal.y"]["values"] != [1.0, 1.2, 1.4] or axes["goal.y"]["grid_divisions"] != 2:
        fail("goal.y axis: %s" % axes["goal.y"])
    for c in m["clips"]:
        if c["blend_coordinates"] != [c["height_m"], c["goal"]["position_m"][1]] or c["blend_space"] != "all":
            fail("coordinates of %s: %s" % (c["file"], c["blend_coordinates"]))
    if space["clips"] != [c["file"] for c in m["clips"]] or space["coordinates"] != [c["blend_coordinates"] for c in m["clips"]]:
        fail("the space's clips: %s" % space["clips"])
    # Two triangles per cell of the 2 x 3 grid, each with positive area.
    if len(space["triangles"]) != 4:
        fail("triangles: %s" % space["triangles"])
    for t in space["triangles"]:
        (ax, ay), (bx, by), (cx, cy) = (space["coordinates"][i] for i in t)
        if abs((bx - ax) * (cy - ay) - (cx - ax) * (by - ay)) < 1e-9:
            fail("triangle %s has no area" % t)
    notes = b["engines"]
    if ("2D Freeform Cartesian" not in notes["unity"] or "normalised time" not in notes["unity"]
            or "Sync Groups" not in notes["unreal"] or "auto_triangles off" not in notes["godot"]
            or "max_space set before min_space" not in notes["godot"] or "--normalize-time" not in notes["godot"]):
        fail("engine notes: %s" % notes)
    # A grid with a hole (motion 3 left out): one triangle for the cell missing a corner.
    out = fresh("blend-hole")
    run(["export", LIB, "--ids", "1,2,4,5,6", "--format", "glb", "--out", out, "--blend-space", "height,goal.y"])
    space = manifest(out)["blend_space"]["spaces"][0]
    if space["on_grid"] or space["axes"][0]["grid_divisions"] is not None or len(space["triangles"]) != 3:
        fail("grid with a hole: %s" % space)
    # One axis over a grid of two: one blend space per value of the other (goal.y).
    out = fresh("blend-split")
    run(["export", LIB, "--sweep", "grid-h-gy", "--format", "glb", "--out", out, "--blend-space", "height"])
    b = manifest(out)["blend_space"]
    names = [s["name"] for s in b["spaces"]]
    if b["split_by"] != ["goal.y"] or names != ["goal.y=1", "goal.y=1.2", "goal.y=1.4"]:
        fail("split by goal.y: %s" % names)
    for space in b["spaces"]:
        a = space["axes"][0]
        if (len(space["clips"]) != 2 or a["values"] != [1.6, 1.8] or a["grid_divisions"] != 1
                or space["triangles"] is not None or list(space["fixed"]) != ["goal.y"]):
            fail("space %s" % space)
    # Time-normalised: every clip of a space on the space's mean duration.
    out = fresh("blend-normalized")
    run(["export", LIB, "--sweep", "grid-h-gy", "--format", "bvh", "--out", out, "--blend-space", "height",
         "--normalize-time", "--fps", "60"])
    m = manifest(out)
    for space in m["blend_space"]["spaces"]:
        clips = [c for c in m["clips"] if c["file"] in space["clips"]]
        mean = sum(c["duration_s"] for c in clips) / len(clips)
        if abs(space["duration_s"] - mean) > 1e-9 or any(c["frame_count"] != round(mean * 60) + 1 for c in clips):
            fail("normalised %s: %s, %s" % (space["name"], space["duration_s"], [c["frame_count"] for c in clips]))
    if not m["blend_space"]["time_normalized"]:
        fail("time_normalized is false")
    # Imported clips have no parameters: skipped with a reason.
    out = fresh("blend-imported")
    run(["export", LIB, "--ids", "1,4,9,10", "--format", "glb", "--out", out, "--blend-space", "height"])
    m = manifest(out)
    if len(m["skipped"]) != 2 or "blend space" not in m["skipped"][0]["reason"] or len(m["clips"]) != 2:
        fail("imported clips in a blend space: %s" % m["skipped"])
    print("ok: blend spaces: a grid %s with triangles, split by goal.y, time-normalised"
          % [a["distinct_values"] for a in axes.values()])


def case_imported():
    out = fresh("imported-bvh")
    run(["export", LIB, "--source", "imported", "--format", "bvh", "--out", out])
    m = manifest(out)
    originals = [DEMO, MOCAP]
    if len(m["clips"]) != 2:
        fail("imported clips: %s" % m["clips"])
    for c, original in zip(m["clips"], originals):
        with open(os.path.join(out, c["file"]), "rb") as a, open(original, "rb") as b:
            if a.read() != b.read():
                fail("%s is not byte for byte %s" % (c["file"], original))
        if c["height_m"] is not None or c["axes"] is not None:
            fail("imported clip parameters: %s" % c)
    out = fresh("imported-fbx")
    p = run(["export", LIB, "--source", "imported", "--format", "fbx", "--out", out])
    m = manifest(out)
    files = [c["file"] for c in m["clips"]]
    if len(files) != 2 or not files[0].startswith("imported_000009_demo") or \
            not files[1].startswith("imported_000010_mocap_arm") or m["skipped"] or "skipped" in p.stderr:
        fail("the demo humanoid and the mocap arm are written to FBX: %s, skipped %s" % (files, m["skipped"]))
    # The mocap arm on its own skeleton, in the file's own axes (tests/mocap_cli reads such clips back).
    if m["clips"][1]["axes"] is not None or m["clips"][0]["axes"] is None:
        fail("imported clips' axes: %s" % [c["axes"] for c in m["clips"]])
    skeletons = [c["skeleton"] for c in m["clips"]]
    if skeletons != [{"joint_count": 22, "joint_names": "reachdb-humanoid"},
                     {"joint_count": 6, "joint_names": "imported-file"}]:
        fail("imported clips' skeletons: %s" % skeletons)
    print("ok: imported BVH byte for byte; humanoid and non-humanoid written to FBX: %s" % files)


def case_presets():
    expected = {"unreal": ("fbx", "cm", 30), "unity": ("fbx", "m", 30), "godot": ("glb", "m", 30),
                "blender": ("bvh", "m", 24)}
    for preset, (fmt, units, fps) in expected.items():
        out = fresh("preset-" + preset)
        run(["export", LIB, "--ids", "1", "--format", fmt, "--preset", preset, "--out", out])
        m = manifest(out)
        c = m["clips"][0]
        if m["preset"] != preset or c["units"] != units or c["fps"] != fps:
            fail("%s: %s %s %g fps" % (preset, fmt, c["units"], c["fps"]))
        # Godot's import settings beside the clip: its rate, the keyframe optimizer off.
        if preset == "godot":
            if c["import_settings"] != c["file"] + ".import":
                fail("godot: import_settings %s" % c["import_settings"])
            with open(os.path.join(out, c["import_settings"])) as f:
                text = f.read()
            if "animation/fps=30\n" not in text or "animation/optimizer/enabled=false\n" not in text:
                fail("godot sidecar:\n" + text)
        elif c["import_settings"] is not None:
            fail("%s: a Godot sidecar %s" % (preset, c["import_settings"]))
        # 7 frames at 30 fps span 0.2 s: 24 fps gives round(0.2 * 24) + 1 = 6 frames.
        if c["frame_count"] != round(0.2 * fps) + 1:
            fail("%s: %d frames" % (preset, c["frame_count"]))
    print("ok: presets")


def case_bad_arguments():
    a_file = os.path.join(WORK, "a-file")
    open(a_file, "w").close()
    cases = [
        (["--format", "obj", "--out", fresh("bad")], r"^reachdb: unknown format 'obj': valid are bvh, fbx, glb\n$"),
        (["--format", "fbx", "--out", a_file], r"^reachdb: --out '.*a-file' is a file: valid is a folder"),
        (["--format", "fbx", "--out", fresh("bad"), "--height", "2.5:"], r"^reachdb: no motions match the filters"),
        (["--format", "fbx", "--out", fresh("bad"), "--blend-space", "height,colour"],
         r"^reachdb: --blend-space: unknown axis 'colour': valid are height, velocity, goal.x"),
        (["--format", "fbx", "--out", fresh("bad"), "--blend-space", "height,goal.x,goal.y,velocity"],
         r"^reachdb: --blend-space 'height,goal.x,goal.y,velocity' has 4 axes: valid are 1 to 3\n$"),
        (["--format", "fbx", "--out", fresh("bad"), "--blend-space", "height"],
         r"^reachdb: --blend-space: motions 7 and 8 sit on the same point \(height 1.7\) with the same other "
         r"parameters: an engine blend space takes one clip per point"),
        (["--format", "fbx", "--out", fresh("bad"), "--sweep", "grid-h-gy", "--blend-space", "velocity"],
         r"^reachdb: --blend-space: axis 'velocity' has the single value 1.2 m/s in blend space 'height=1.6 goal.y=1' "
         r"\(1 clip\): an engine axis needs two values or more"),
        (["--format", "fbx", "--out", fresh("bad"), "--normalize-time"],
         r"^reachdb: --normalize-time needs --blend-space"),
        (["--format", "fbx", "--out", fresh("bad"), "--ids", "7,x"], r"^reachdb: --ids: 'x' is not a motion id"),
        (["--format", "fbx", "--out", fresh("bad"), "--ids", "999"], r"^reachdb: --ids: motion 999 is not in the library"),
        (["--format", "fbx", "--out", fresh("bad"), "--preset", "maya"], r"^reachdb: unknown preset 'maya': valid are"),
        (["--format", "fbx", "--out", fresh("bad"), "--range", "colour=1:2"], r"^reachdb: unknown query field 'colour'"),
    ]
    for args, regex in cases:
        p = run(["export", LIB] + args, expect=2)
        text = p.stdout + p.stderr
        if not re.search(regex, text) or text.count("\n") != 1:
            fail("export %s: %r does not match %r" % (" ".join(args), text, regex))
        if os.path.exists(os.path.join(WORK, "bad")):
            fail("a failed export created its --out folder")
    print("ok: %d bad arguments, one line each, exit 2" % len(cases))


def damaged_library(name, motion_id):
    """A copy of the library whose motion's frame BLOB is cut short: reading
    that motion fails for real, after the clips before it were written."""
    path = os.path.join(WORK, name)
    shutil.copyfile(LIB, path)
    con = sqlite3.connect(path)
    con.execute("UPDATE motion_frames SET frames = substr(frames, 1, 20) WHERE motion_id = ?", (motion_id,))
    con.commit()
    con.close()
    return path


def case_atomic():
    # Motion 3 unreadable: the export fails after two clips and removes the new --out folder.
    damaged = damaged_library("damaged.db", 3)
    out = fresh("atomic-new")
    p = run(["export", damaged, "--format", "fbx", "--out", out], expect=2)
    if "motion 3" not in p.stderr or p.stderr.count("\n") != 1 or os.path.exists(out):
        fail("failed export left %s: %s" % (out, p.stderr))
    # Into an existing folder with a file of its own: the file stays, nothing else appears.
    out = fresh("atomic-existing")
    os.makedirs(out)
    with open(os.path.join(out, "keep.txt"), "w") as f:
        f.write("mine")
    run(["export", damaged, "--format", "glb", "--out", out], expect=2)
    if os.listdir(out) != ["keep.txt"]:
        fail("after a failed export %s holds %s" % (out, os.listdir(out)))
    # An --out below a file: the environment refuses (exit 3), nothing is created.
    p = run(["export", LIB, "--format", "glb", "--out", os.path.join(out, "keep.txt", "clips")], expect=3)
    if "cannot be created" not in p.stderr or os.listdir(out) != ["keep.txt"]:
        fail("--out below a file: %s, %s" % (p.stderr, os.listdir(out)))
    # A folder that cannot be written (not as root: root writes anyway).
    if os.geteuid() != 0:
        os.chmod(out, stat.S_IRUSR | stat.S_IXUSR)
        try:
            run(["export", LIB, "--format", "glb", "--out", out], expect=3)
        finally:
            os.chmod(out, stat.S_IRWXU)
        if os.listdir(out) != ["keep.txt"]:
            fail("read-only folder changed: %s" % os.listdir(out))
    print("ok: failed exports leave nothing")


def case_existing_files():
    out = fresh("existing")
    run(["export", LIB, "--ids", "1,2", "--format", "bvh", "--out", out])
    before = {f: os.path.getmtime(os.path.join(out, f)) for f in os.listdir(out)}
    p = run(["export", LIB, "--ids", "2,3", "--format", "bvh", "--out", out], expect=2)
    if "exists: export into an empty folder or pass --force" not in p.stderr:
        fail("clash: %s" % p.stderr)
    if {f: os.path.getmtime(os.path.join(out, f)) for f in os.listdir(out)} != before:
        fail("a refused export changed %s" % out)
    run(["export", LIB, "--ids", "2,3", "--format", "bvh", "--out", out, "--force"])
    if len(os.listdir(out)) != 4:  # clips 1, 2, 3 and the new manifest
        fail("--force: %s" % os.listdir(out))
    print("ok: existing files refused without --force")


def case_blender():
    ids = "1,6,7"
    files = {}
    for fmt in ("bvh", "fbx", "glb"):
        out = fresh("blender-" + fmt)
        run(["export", LIB, "--ids", ids, "--format", fmt, "--out", out])
        files[fmt] = [os.path.join(out, c["file"]) for c in manifest(out)["clips"]]
    for i in range(len(files["bvh"])):
        p = subprocess.run([BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "--python", COMPARE,
                            "--", "7", "30", files["fbx"][i], files["bvh"][i], files["glb"][i]],
                           capture_output=True, text=True)
        lines = [l for l in p.stdout.splitlines() if l.startswith(("same:", "OK", "FAIL"))]
        print("\n".join(lines))
        if p.returncode != 0 or "OK: formats agree" not in p.stdout:
            fail("Blender: %s\n%s" % (p.stdout[-3000:], p.stderr[-2000:]))
    # The imported demo humanoid (motion 9): the original BVH against its FBX and glb exports.
    converted = []
    for fmt in ("fbx", "glb"):
        out = fresh("blender-imported-" + fmt)
        run(["export", LIB, "--ids", "9", "--format", fmt, "--out", out])
        c = manifest(out)["clips"][0]
        if c["fps"] != 30:
            fail("imported demo fps %r" % c["fps"])
        converted.append(os.path.join(out, c["file"]))
    p = subprocess.run([BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "--python", COMPARE,
                        "--", str(c["frame_count"]), "30", DEMO] + converted, capture_output=True, text=True)
    print("\n".join(l for l in p.stdout.splitlines() if l.startswith(("same:", "OK", "FAIL"))))
    if p.returncode != 0 or "OK: formats agree" not in p.stdout:
        fail("Blender, imported: %s\n%s" % (p.stdout[-3000:], p.stderr[-2000:]))


def case_blender_nla():
    # Over goal.y, so one space per height: an armature has one body height
    # (the clips animate joint rotations and the Hips only).
    out = fresh("blender-nla")
    run(["export", LIB, "--sweep", "grid-h-gy", "--format", "glb", "--out", out, "--blend-space", "goal.y"])
    manifest(out)
    reference = os.path.join(WORK, "blender-nla-reference.json")
    subprocess.run([FK_REFERENCE, LIB, os.path.join(out, "manifest.json"), reference], check=True)
    saved = os.path.join(WORK, "blender-nla.blend")
    nla = os.path.join(HERE, "..", "..", "scripts", "blender", "reachdb_nla.py")
    p = subprocess.run([BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "--python", nla, "--",
                        os.path.join(out, "manifest.json"), saved], capture_output=True, text=True)
    if p.returncode != 0 or "reachdb_nla: 3 NLA tracks" not in p.stdout:
        fail("reachdb_nla.py: %s\n%s" % (p.stdout[-3000:], p.stderr[-2000:]))
    check = os.path.join(HERE, "..", "interop_fbx", "blender_check_nla.py")
    p = subprocess.run([BLENDER, "-b", saved, "--python-exit-code", "1", "--python", check, "--",
                        os.path.join(out, "manifest.json"), reference], capture_output=True, text=True)
    print("\n".join(l for l in p.stdout.splitlines() if l.startswith(("OK", "FAIL"))))
    if p.returncode != 0 or "OK: " not in p.stdout:
        fail("NLA check: %s\n%s" % (p.stdout[-3000:], p.stderr[-2000:]))


globals()["case_" + CASE.replace("-", "_")]()
