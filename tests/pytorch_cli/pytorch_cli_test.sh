#!/bin/sh
# pytorch_cli_test.sh MODE REACHDB SQLITE3 PYTHON3 TORCHRUN PYTHON_DIR WORKDIR:
# `reachdb dataset` and python/'s PyTorch trainer on a real library made by
# `reachdb generate` (400 indices, seed 3: 283 motions, 31 held out).
set -eu
mode=$1 exe=$2 sqlite3=$3 python3=$4 torchrun=$5 py=$6 work=$7
lib="$work/lib.db" data="$work/data"
# Tiny networks, one thread each: the suite's budget, not the paper's scale.
tiny="--hidden 32,32 --epochs 3 --optimizer adam"
case $mode in
  library)
    rm -rf "$work"
    mkdir -p "$work"
    "$exe" generate "$lib" --count 400 --seed 3 --quiet
    "$exe" dataset "$lib" -o "$data" > "$work/dataset.txt"
    grep -q "^wrote [0-9]* motions ([0-9]* training, [0-9]* held out by the library) to $data/dataset.json; the matching train options: --inputs chained --outputs pose --goal-input world$" "$work/dataset.txt"
    ;;
  dataset)
    # Published whole: no staging folder left; a second run is refused
    # without --force and leaves the folder as it was.
    [ -z "$(find "$data" -name '.reachdb-*')" ] || { echo "staging litter in $data"; exit 1; }
    before=$(sha256sum "$data"/* | sha256sum)
    if "$exe" dataset "$lib" -o "$data" --inputs ground-truth 2> "$work/again.txt"; then exit 1; fi
    grep -q "^reachdb: '$data/dataset.json' exists: write into another folder or pass --force to replace it$" "$work/again.txt"
    [ "$(sha256sum "$data"/* | sha256sum)" = "$before" ]
    "$exe" dataset "$lib" -o "$work/gt" --inputs ground-truth --outputs change --height 1.7: > /dev/null
    # The PyTorch trainer has no forward kinematics: a palm-goal dataset is refused.
    "$exe" dataset "$lib" -o "$work/palm" --goal-input palm > /dev/null
    if "$python3" "$py/train_chain.py" "$work/palm" -o "$work/palm.rdbn" 2> "$work/palm.txt"; then exit 1; fi
    grep -q "^train_chain: goal input 'palm' needs the palm by forward kinematics" "$work/palm.txt"
    [ ! -e "$work/palm.rdbn" ]
    "$sqlite3" -separator ' ' "$lib" "SELECT id, is_validation, height_m FROM motions WHERE source = 'ground-truth' ORDER BY id" > "$work/rows.txt"
    "$python3" - "$data" "$work/gt" "$work/rows.txt" "$py" <<'PY'
import hashlib, json, sys
import numpy as np
data, gt, rows_file, py = sys.argv[1:5]
sys.path.insert(0, py)
from reachdb_torch import chain
from reachdb_torch.dataset import ChainData
rows = [line.split() for line in open(rows_file)]
ids = np.array([int(r[0]) for r in rows])
held = np.array([int(r[1]) for r in rows])
d = ChainData(data)
h = d.header
assert h["motions"] == len(ids) > 200, h["motions"]
assert (np.load(f"{data}/motion_ids.npy") == ids).all(), "motion ids"
assert (d.validation_rows.numpy() == np.flatnonzero(held == 1)).all(), "the library's split"
assert (d.training_rows.numpy() == np.flatnonzero(held == 0)).all()
assert h["train_options"] == ["--inputs", "chained", "--outputs", "pose", "--goal-input", "world"]
assert json.loads(h["label"]) == {"library": h["library"], "source": "ground-truth", "split": "library"}
for key in ("keyframes", "conditions"):
    assert hashlib.sha256(np.load(f"{data}/{key}.npy").tobytes()).hexdigest() == h["data_sha256"][key]
# Quaternions of the stored keyframes are unit; heights in the conditions.
q = d.keyframes.numpy()[:, :, 3:].reshape(-1, 22, 4)
assert abs(np.linalg.norm(q, axis=2) - 1).max() < 1e-5
assert len(h["input_columns"]) == 100 and h["input_columns"][91] == "height_m"
# Chained inputs: network 1's input and every target normaliser are fixed by
# the data, networks 2-10's inputs are not (NaN); each fixed one is what the
# documented rule gives on the training rows.
tr = d.training_rows.numpy()
kf, cond = d.keyframes.numpy(), d.conditions.numpy()
tolerance = 1e-6  # float32 of the same float64 statistics, summed in another order
def close(a, b):
    assert np.allclose(a, b, rtol=tolerance, atol=tolerance), abs(a - b).max()
m, s = chain.fit_normaliser(np.concatenate([kf[tr, 0], cond[tr]], axis=1))
close(d.input_mean[0], m); close(d.input_scale[0], s)
assert np.isnan(d.input_mean[1:]).all() and np.isnan(d.input_scale[1:]).all()
for i in range(10):
    m, s = chain.fit_normaliser(kf[tr, i + 1])
    close(d.target_mean[i], m); close(d.target_scale[i], s)
assert d.input_scale.min() >= 0.01 or np.isnan(d.input_scale).any()
# Ground-truth inputs with change outputs and a height filter: every
# normaliser fixed; targets are the change from the input keyframe.
g = ChainData(gt)
assert g.header["train_options"] == ["--inputs", "ground-truth", "--outputs", "change", "--goal-input", "world", "--height", "1.7:"]
heights = np.array([float(r[2]) for r in rows])
assert g.header["motions"] == (heights >= 1.7).sum() < len(ids)
gk, gc, gtr = g.keyframes.numpy(), g.conditions.numpy(), g.training_rows.numpy()
for i in range(10):
    m, s = chain.fit_normaliser(np.concatenate([gk[gtr, i], gc[gtr]], axis=1))
    close(g.input_mean[i], m); close(g.input_scale[i], s)
    m, s = chain.fit_normaliser(gk[gtr, i + 1] - gk[gtr, i])
    close(g.target_mean[i], m); close(g.target_scale[i], s)
PY
    ;;
  reachdb-model)
    # A chain trained by reachdb: read into PyTorch and written back, the
    # same bytes (float32 and float16 weights); its dataset identity is the
    # one dataset.json gives.
    # shellcheck disable=SC2086
    "$exe" train "$lib" -o "$work/r.rdbn" --hidden 16,16 --epochs 1 --threads 1 --quiet > /dev/null
    "$python3" "$py/rdbn_copy.py" "$work/r.rdbn" "$work/r-copy.rdbn"
    cmp "$work/r.rdbn" "$work/r-copy.rdbn"
    "$exe" train "$lib" -o "$work/h.rdbn" --hidden 16,16 --epochs 1 --threads 1 --quiet --weights float16 > /dev/null
    "$python3" "$py/rdbn_copy.py" "$work/h.rdbn" "$work/h-copy.rdbn"
    cmp "$work/h.rdbn" "$work/h-copy.rdbn"
    # The float32 chain copied as float16 is the file training with float16 writes.
    "$python3" "$py/rdbn_copy.py" "$work/r.rdbn" "$work/r-half.rdbn" --weights float16
    cmp "$work/h.rdbn" "$work/r-half.rdbn"
    if "$python3" "$py/rdbn_copy.py" "$work/r.rdbn" "$work/x.rdbn" --weights half 2> "$work/half.txt"; then exit 1; fi
    grep -q "^rdbn_copy: --weights 'half' is invalid: valid is float32 or float16$" "$work/half.txt"
    test ! -e "$work/x.rdbn"
    "$python3" - "$work/r.rdbn" "$data" "$py" <<'PY'
import sys
sys.path.insert(0, sys.argv[3])
from reachdb_torch import model_file
from reachdb_torch.dataset import ChainData
m = model_file.load(sys.argv[1])
assert m["dataset"] == ChainData(sys.argv[2]).identity(), (m["dataset"]["hash"], "dataset identity")
PY
    # A damaged file is refused with its reason.
    cp "$work/r.rdbn" "$work/bad.rdbn"
    printf 'x' | dd of="$work/bad.rdbn" bs=1 seek=200 conv=notrunc 2> /dev/null
    if "$python3" "$py/rdbn_copy.py" "$work/bad.rdbn" "$work/bad-copy.rdbn" 2> "$work/bad.txt"; then exit 1; fi
    grep -q "^rdbn_copy: .*bad.rdbn: is corrupt (checksum mismatch)$" "$work/bad.txt"
    [ ! -e "$work/bad-copy.rdbn" ]
    ;;
  ddp)
    # 2 processes, gloo: the model loads in reachdb, eval's MSE on the
    # held-out motions is the one the trainer printed, both ranks ended
    # with the same weights, and synth makes a clip with it.
    # shellcheck disable=SC2086
    # --redirects 2 --tee 2: Debian's torchrun (torch 1.13 on Python 3.11)
    # fails on its own defaults, 0 (docs/pytorch.md). A free port, not
    # --standalone's fixed 29400, which another torchrun may hold.
    port=$("$python3" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
    "$torchrun" --redirects 2 --tee 2 --nproc_per_node 2 --master_port "$port" "$py/train_chain.py" "$data" -o "$work/t.rdbn" \
      $tiny --threads 1 --quiet --report "$work/report.json" > "$work/ddp.txt"
    held=$("$python3" -c 'import json, sys; print(json.load(open(sys.argv[1]))["validation_motions"])' "$data/dataset.json")
    grep -q "^validation MSE on $held held-out motions (as reachdb eval): chained raw " "$work/ddp.txt"
    "$exe" eval "$lib" --model "$work/t.rdbn" --json --no-ik > "$work/eval.json"
    "$python3" - "$work/report.json" "$work/eval.json" "$held" <<'PY'
import json, sys
report, ev = (json.load(open(p)) for p in sys.argv[1:3])
held = int(sys.argv[3])
assert report["processes"] == 2
digests = report["rank_weights_sha256"]
assert len(digests) == 2 and digests[0] == digests[1], digests
assert ev["held_out_motions"] == held and ev["split"] == "model-validation", ev["split"]
# Float32 products in another order (torch's GEMM, reachdb's affine_rows)
# through ten chained networks; the MSEs are sums of many such errors.
tolerance = 1e-6
for way in ("chained", "teacher_forced"):
    for unit in ("raw", "normalized"):
        ours, theirs = report["mse"][f"{way}_{unit}"], ev["mse"][way][unit]
        assert abs(ours - theirs) <= tolerance * theirs, (way, unit, ours, theirs)
        for a, b in zip(report["mse"][f"per_network_{way}_{unit}"], ev["mse"][way][f"per_network_{unit}"]):
            assert abs(a - b) <= tolerance * b, (way, unit, a, b)
PY
    "$exe" synth "$work/t.rdbn" --height 1.8 --velocity 1.2 --goal=-0.35,1.1,0.45 -o "$work/clip.bvh" > /dev/null
    grep -q "^HIERARCHY" "$work/clip.bvh"
    ;;
esac
