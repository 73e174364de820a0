# `reachdb export --character` end to end: a library motion (stored by
# `reachdb synth --library`) exported as FBX, glb and BVH on the Blender-made
# UE5 character; the manifest valid against the schema, naming the character
# by its SHA-256 and its joint table, with the metrics measured on the
# character; each clip read back by Assimp with the hand's end on the goal.
#   python3 export_character.py <reachdb> <assimp_check_retarget> <schema> <characters> <work>
import hashlib
import json
import os
import shutil
import subprocess
import sys

import jsonschema  # Debian python3-jsonschema (scripts/bootstrap)

reachdb, checker, schema_path, chars, work = sys.argv[1:6]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
library = os.path.join(work, 'library.db')


def run(*args):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        print(f"FAILED: {' '.join(args)}: exit {r.returncode}\n{r.stdout}{r.stderr}")
        sys.exit(1)
    return r.stdout, r.stderr


_ = run(reachdb, 'synth', '--goal=-0.25,1.05,0.40', '--height', '1.75', '-o',
    os.path.join(work, 'stored.bvh'), '--library', library)
character = os.path.join(chars, 'ue5.fbx')
with open(character, 'rb') as f:
    sha = hashlib.sha256(f.read()).hexdigest()
with open(schema_path) as f:
    schema = json.load(f)
for fmt in ('fbx', 'glb', 'bvh'):
    out = os.path.join(work, fmt)
    _, printed = run(reachdb, 'export', library, '--ids', '1', '--format', fmt, '--out', out,
                  '--character', character, '--reach-point', 'hand-end')
    if 'RightForeArm   ->  lowerarm_r' not in printed:
        print(f"FAILED: {fmt}: no mapping table on stderr in\n{printed}")
        sys.exit(1)
    with open(os.path.join(out, 'manifest.json')) as f:
        manifest = json.load(f)
    jsonschema.validate(manifest, schema)
    c = manifest['character']
    assert c['sha256'] == sha and c['file'] == character, c
    assert c['joints']['RightForeArm'] == 'lowerarm_r' and c['reach_point'] == 'hand-end', c
    (clip,) = manifest['clips']
    assert clip['skeleton'] == {'joint_count': 39, 'joint_names': 'character'}, clip['skeleton']
    # Measured on the character: the 1 mm and planted feet.
    assert clip['metrics']['hand_position_error_m'] < 1e-3, clip['metrics']
    assert clip['metrics']['max_foot_slide_m'] < 1e-3, clip['metrics']
    print(run(checker, os.path.join(out, clip['file']), 'hand_r', '-0.25,1.05,0.40',
              'foot_l,foot_r')[0].strip())
print("OK: export --character: fbx, glb, bvh")
