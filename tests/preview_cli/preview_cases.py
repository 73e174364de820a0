"""`reachdb preview` and `reachdb view` test cases, one per CTest test (tests/preview_cli/CMakeLists.txt).
   /usr/bin/python3 preview_cases.py CASE REACHDB PNG_COLOUR_COUNT WORK MOCAP_BVH [NODE CHROMIUM]
The setup case builds WORK/<svg onload=alert(2)>lib.db (a hostile file name: it is the
viewer page's title): 30 ground-truth reaches of `reachdb generate --hand
both` and one BVH file imported under a hostile name. The PNGs are read back
by cairo (png_colour_count) and must show the body's colours.
"""
import os
import re
import shutil
import subprocess
import sys

CASE, EXE, COUNT_TOOL, WORK, MOCAP = sys.argv[1:6]
NODE, CHROMIUM = (sys.argv[6:8] + [None, None])[:2]
LIB = os.path.join(WORK, "<svg onload=alert(2)>lib.db")
HOSTILE = "<img src=x onerror=alert(1)>.bvh"
GENERATED = 30
# exporters/preview_png.hpp defaults: 6 keyframe cells of 170 x 300 px under an 18 px label.
CELL_W, CELL_H, LABEL_H, COLS = 170, 300, 18, 6
# The capsule fill colours of exporters/preview_png.cpp and the goal cross.
BODY, REACH_ARM, GOAL, GAZE = "7399cc", "d97319", "d91a1a", "0d9933"
TOLERANCE = 6  # per channel, 0..255: cairo rounds 0.45 * 255 either way; antialiased edges differ more
MIN_BODY_PX = 2000  # one figure of 6 cells fills far more; a blank or broken drawing none
MIN_ARM_PX = 300
MIN_GAZE_PX = 6 * 20  # a 0.35 m line 2.5 px wide in each of the 6 cells is ~100 px long
MAX_SHEET_ROWS = 24  # cli/preview_command.cpp


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def run(args, expect=0):
    p = subprocess.run([EXE] + args, capture_output=True, text=True)
    if p.returncode != expect:
        fail("reachdb %s: exit %d, expected %d\n%s%s" % (" ".join(args), p.returncode, expect, p.stdout, p.stderr))
    return p


def colours(path, *rgb):
    out = subprocess.run([COUNT_TOOL, path, str(TOLERANCE)] + list(rgb), capture_output=True, text=True, check=True)
    return [int(v) for v in out.stdout.split()]


def out_path(name):
    path = os.path.join(WORK, name)
    if os.path.exists(path):
        os.remove(path)
    return path


def case_setup():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    run(["generate", LIB, "--count", str(GENERATED + 10), "--seed", "7", "--hand", "both", "--threads", "1", "--quiet"])
    hostile = os.path.join(WORK, HOSTILE)
    shutil.copy(MOCAP, hostile)
    run(["import", LIB, hostile])


def ground_truth_count():
    return len(run(["query", LIB, "--source", "ground-truth", "--ids"]).stdout.split())


def check_strip(path, rows, width):
    w, h, body, arm, goal = colours(path, BODY, REACH_ARM, GOAL)
    if (w, h) != (width, rows * (CELL_H + LABEL_H)):
        fail("%s is %d x %d px, expected %d x %d" % (path, w, h, width, rows * (CELL_H + LABEL_H)))
    if body < rows * MIN_BODY_PX or arm < rows * MIN_ARM_PX or goal == 0:
        fail("%s shows %d body, %d reaching-arm and %d goal pixels: expected at least %d, %d and 1"
             % (path, body, arm, goal, rows * MIN_BODY_PX, rows * MIN_ARM_PX))
    return body, arm


def case_strip():
    path = out_path("one.png")
    p = run(["preview", LIB, "--ids", "1", "-o", path])
    if not re.search(r"drew 1 motion to ", p.stdout):
        fail("unexpected output: " + p.stdout)
    check_strip(path, 1, COLS * CELL_W)
    side = out_path("side.png")
    run(["preview", LIB, "--ids", "1", "--view", "side", "-o", side])
    check_strip(side, 1, COLS * CELL_W)
    with open(path, "rb") as a, open(side, "rb") as b:
        if a.read() == b.read():
            fail("--view side drew the same picture as the three-quarter view")
    gaze = out_path("gaze.png")
    run(["preview", LIB, "--ids", "1", "--gaze", "-o", gaze])
    if colours(path, GAZE)[2] != 0 or colours(gaze, GAZE)[2] < MIN_GAZE_PX:
        fail("--gaze does not add the head's direction in green")


def case_plot():
    plain, plot = out_path("plain.png"), out_path("plot.png")
    run(["preview", LIB, "--ids", "2", "-o", plain])
    run(["preview", LIB, "--ids", "2", "--plot", "-o", plot])
    _, plain_arm = check_strip(plain, 1, COLS * CELL_W)
    # The plot panel is two cells wide; the palm path and speed curve are in the arm's colour.
    _, plot_arm = check_strip(plot, 1, (COLS + 2) * CELL_W)
    if plot_arm < plain_arm + 200:
        fail("--plot added %d pixels of the path colour: expected the palm path and speed curve" % (plot_arm - plain_arm))


def case_sheet():
    path = out_path("sheet.png")
    run(["preview", LIB, "--source", "ground-truth", "--limit", "3", "-o", path])
    check_strip(path, 3, COLS * CELL_W)


def case_sheet_cap():
    rows = ground_truth_count()
    if rows <= MAX_SHEET_ROWS:
        fail("the setup library has %d ground-truth motions: the cap needs more than %d" % (rows, MAX_SHEET_ROWS))
    path = out_path("capped.png")
    p = run(["preview", LIB, "--source", "ground-truth", "-o", path])
    check_strip(path, MAX_SHEET_ROWS, COLS * CELL_W)
    if not re.search(r"^reachdb: %d motions selected: the sheet shows the first %d \(" % (rows, MAX_SHEET_ROWS), p.stderr):
        fail("no message for the capped sheet: " + p.stderr)


def imported_id():
    return run(["query", LIB, "--source", "imported", "--ids"]).stdout.split()[0]


def case_bad_arguments():
    path = os.path.join(WORK, "never.png")
    for args, expect, pattern in [
        (["--ids", "0"], 2, r"^reachdb: --ids: '0' is not a motion id"),
        (["--ids", "999"], 2, r"^reachdb: --ids: motion 999 is not in the library"),
        (["--ids", "1", "--view", "top"], 2, r"^reachdb: --view 'top' is not a view: valid are three-quarter and side"),
        (["--height", "2.5:"], 2, r"^reachdb: no motions match the filters: nothing to draw"),
        (["--ids", imported_id()], 2, r"^reachdb: motion \d+ is an imported clip \(.*<img src=x onerror=alert\(1\)>\.bvh\): preview draws"),
    ]:
        p = run(["preview", LIB, "-o", path] + args, expect)
        if not re.search(pattern, p.stderr) or len(p.stderr.splitlines()) != 1:
            fail("preview %s: %r does not match %r" % (" ".join(args), p.stderr, pattern))
        if os.path.exists(path):
            fail("preview %s failed but wrote %s" % (" ".join(args), path))
    p = run(["preview", LIB, "--ids", "1", "-o", os.path.join(WORK, "no-such-folder", "x.png")], 2)
    if not re.search(r'^reachdb: output folder ".*no-such-folder" does not exist$', p.stderr):
        fail("preview into a missing folder: " + p.stderr)
    p = run(["view", LIB, "--ids", "999", "-o", path], 2)
    p = run(["view", LIB, "--source", "imported", "-o", path], 2)
    if not re.search(r"^reachdb: no clip to play: every selected motion \(1\) is an imported clip", p.stderr):
        fail("view of imported clips only: " + p.stderr)
    if os.path.exists(path):
        fail("a failed view wrote " + path)


def case_view_page():
    path = out_path("viewer.html")
    p = run(["view", LIB, "-o", path])
    clips = ground_truth_count()
    if not re.search(r"wrote %d clips to " % clips, p.stdout):
        fail("unexpected output: " + p.stdout)
    with open(path, encoding="utf-8") as f:
        page = f.read()
    # The hostile names are in the page only escaped: as \u003c in the JSON, set as text.
    for raw in ("<img src=x", "<svg onload"):
        if raw in page:
            fail("the page holds %r unescaped" % raw)
    if "\\u003cimg src=x onerror=alert(1)\\u003e.bvh" not in page or "\\u003csvg onload=alert(2)\\u003elib.db" not in page:
        fail("the page lacks the escaped imported file name or library name")
    if len(re.findall(r"<script\b", page)) != 4:  # data, three.js, OrbitControls, the viewer
        fail("the page has %d script elements, expected 4" % len(re.findall(r"<script\b", page)))
    # three.js inlined (0.85 MB) plus the clips: about 14 KB a clip, 30 KB at most.
    if len(page) > 900_000 + 30_000 * clips:
        fail("the page is %d bytes for %d clips" % (len(page), clips))


def case_chromium():
    path = out_path("chromium.html")
    run(["view", LIB, "-o", path])
    check = os.path.join(os.path.dirname(os.path.abspath(__file__)), "viewer_check.mjs")
    p = subprocess.run([NODE, "--experimental-websocket", "--no-warnings", check, CHROMIUM, path,
                        str(ground_truth_count()), COUNT_TOOL, os.path.join(WORK, "chromium")],
                       capture_output=True, text=True)
    print(p.stdout + p.stderr)
    if p.returncode != 0 or "OK: " not in p.stdout:
        fail("viewer_check.mjs exit %d" % p.returncode)


CASES = {name[5:]: fn for name, fn in globals().items() if name.startswith("case_")}
CASES[CASE.replace("-", "_")]() if CASE.replace("-", "_") in CASES else fail("unknown case " + CASE)
print("OK: " + CASE)
