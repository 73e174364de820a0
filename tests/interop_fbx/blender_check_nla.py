# Checks the .blend that scripts/blender/reachdb_nla.py wrote from an export
# (tests/export_cli/export_cases.py, case blender-nla): one NLA track per
# clip of the blend space with the manifest's coordinates on its action, and
# each track played alone (the others muted) puts every joint within 1 mm of
# reachdb's forward kinematics at every frame.
#   blender -b OUT.blend --python-exit-code 1 --python blender_check_nla.py -- MANIFEST.json REFERENCE.json
import json
import os
import sys

import bpy

TOLERANCE_M = 1e-3  # the interop tolerance


def fail(message):
    print("FAIL: " + message)
    sys.stdout.flush()
    os._exit(1)


manifest_path, reference_path = sys.argv[sys.argv.index("--") + 1:]
with open(manifest_path) as f:
    space = json.load(f)["blend_space"]["spaces"][0]
with open(reference_path) as f:
    reference = json.load(f)
character = bpy.data.objects["reachdb_character"]
tracks = character.animation_data.nla_tracks
if [t.name for t in tracks] != [os.path.splitext(c)[0] for c in space["clips"]]:
    fail("tracks %s for clips %s" % ([t.name for t in tracks], space["clips"]))
worst = 0.0
for track, file, coordinates in zip(tracks, space["clips"], space["coordinates"]):
    action = track.strips[0].action
    if list(action["reachdb_blend_coordinates"]) != coordinates or action["reachdb_blend_space"] != space["name"]:
        fail("%s: coordinates %s, want %s" % (track.name, list(action["reachdb_blend_coordinates"]), coordinates))
    for other in tracks:
        other.mute = other != track
    start = int(track.strips[0].frame_start)
    for frame, joints in enumerate(reference[file]):
        bpy.context.scene.frame_set(start + frame)
        for name, want in joints.items():
            h = character.matrix_world @ character.pose.bones[name].head
            # Blender is Z up: its (x, y, z) is reachdb's (x, -z, y).
            d = sum((a - b) ** 2 for a, b in zip((h.x, h.z, -h.y), want)) ** 0.5
            worst = max(worst, d)
            if d > TOLERANCE_M:
                fail("%s frame %d: %s is %.3f mm from our forward kinematics" % (track.name, frame, name, d * 1e3))
print("OK: %d NLA tracks, each alone within %.4f mm of our forward kinematics (tolerance %g mm)"
      % (len(tracks), worst * 1e3, TOLERANCE_M * 1e3))
