#!/bin/sh
# json_and_progress_test.sh REACHDB PYTHON3 WORKDIR CHARACTERS: every command with --json
# prints one JSON object on stdout holding its results (checked by key), and
# the long commands draw progress with a rate and an ETA on a terminal (a
# pseudo-terminal from script(1)), none with --quiet.
set -eu
exe=$1 python3=$2 work=$3 characters=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work"
# keys FILE KEY...: FILE is one JSON object with every KEY.
keys() {
  "$python3" - "$@" <<'PY'
import json, sys
path, keys = sys.argv[1], sys.argv[2:]
with open(path) as f:
    j = json.load(f)
missing = [k for k in keys if k not in j]
if not isinstance(j, dict) or missing:
    sys.exit(f"{path}: not an object with {missing}: {j}")
PY
}
"$exe" generate a.db --count 40 --seed 3 --threads 1 --json > generate.json
keys generate.json library accepted rejected indices
"$exe" generate s0.db --count 40 --seed 3 --threads 1 --shard 0/2 --quiet --json > /dev/null
"$exe" generate s1.db --count 40 --seed 3 --threads 1 --shard 1/2 --quiet --json > /dev/null
"$exe" merge m.db s0.db s1.db --json > merge.json
keys merge.json library motions parts
"$exe" train a.db -o tiny.rdbn --epochs 1 --threads 1 --quiet --json > train.json
keys train.json model model_id epochs_this_run networks
"$exe" dataset a.db -o data --json > dataset.json
keys dataset.json folder motions train_options
"$exe" eval a.db --model tiny.rdbn --quiet --json > eval.json
keys eval.json mse synthesis
"$exe" synth tiny.rdbn --goal=-0.3,1.1,0.4 -o clip.bvh --json > synth.json
keys synth.json clip frames before_ik after_ik
# With --character the joint table goes to stderr; stdout stays one object.
"$exe" synth tiny.rdbn --character "$characters/ue5.fbx" --goal=-0.3,1.1,0.4 -o hero.glb --json \
  > character.json
keys character.json clip character
"$exe" blend a.db --method knn --goal=-0.3,1.1,0.4 -o blend.bvh --json > blend.json
keys blend.json clip method examples
"$exe" sweep a.db --model tiny.rdbn --heights 1.75 --velocities 1.2 --goal-x=-0.3 --goal-y 1.1 \
  --goal-z 0.35,0.45 --name s --threads 1 --quiet --json > sweep.json
keys sweep.json sweep items stored
"$exe" query a.db --sweep s --json > query.json
"$python3" -c "import json,sys; assert len(json.load(open('query.json'))) == 2"
"$exe" info a.db --json > info.json
keys info.json
"$exe" export a.db --sweep s --format glb --out clips --quiet --json > export.json
keys export.json out manifest clips
"$exe" preview a.db --sweep s -o s.png --json > preview.json
keys preview.json png motions
"$exe" view a.db --sweep s -o s.html --json > view.json
keys view.json html clips
"$exe" skeleton -o rest.bvh --json > skeleton.json
keys skeleton.json bvh frames
"$exe" import a.db rest.bvh --json > import.json
keys import.json imported skipped
"$exe" export-model tiny.rdbn -o tiny.onnx --json > export-model.json
keys export-model.json onnx bytes opset
"$exe" check a.db --json > check.json
keys check.json ok problems motions_checked

# Progress on a terminal: redrawn with rate and ETA; nothing with --quiet.
script -qec "'$exe' generate t.db --count 30 --seed 4 --threads 1" /dev/null > tty.txt
grep -q "indices/s  ETA" tty.txt || { cat tty.txt; exit 1; }
script -qec "'$exe' export a.db --sweep s --format bvh --out tty_clips" /dev/null > export_tty.txt
grep -q "clips/s  ETA" export_tty.txt || { cat export_tty.txt; exit 1; }
script -qec "'$exe' generate q.db --count 30 --seed 4 --threads 1 --quiet" /dev/null > quiet.txt
if grep -q "ETA" quiet.txt; then cat quiet.txt; exit 1; fi
echo ok
