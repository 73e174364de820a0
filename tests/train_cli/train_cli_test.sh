#!/bin/sh
# train_cli_test.sh MODE REACHDB SQLITE3 PYTHON3 WORKDIR: `reachdb train` and
# `reachdb eval`, the real binary on a real library made by `reachdb
# generate` (400 indices, seed 3: 384 motions, 43 held out).
set -eu
mode=$1 exe=$2 sqlite3=$3 python3=$4 work=$5
mkdir -p "$work"
rm -f "$work"/*
lib="$work/lib.db"
"$exe" generate "$lib" --count 400 --seed 3 --quiet
net="--hidden 64,64 --optimizer adam --threads 1 --quiet"
small="$net --epochs 20"
quick="$net --epochs 6"
case $mode in
  train)
    # shellcheck disable=SC2086
    "$exe" train "$lib" -o "$work/a.rdbn" $quick > "$work/summary.txt"
    grep -q "registered as model 1" "$work/summary.txt"
    [ ! -e "$work/a.rdbn.ckpt" ] || { echo "checkpoint left behind"; exit 1; }
    sha=$(sha256sum "$work/a.rdbn" | cut -d' ' -f1)
    row=$("$sqlite3" "$lib" "SELECT name || ' ' || file_sha256 FROM models")
    [ "$row" = "a $sha" ] || { echo "models row '$row', file $sha"; exit 1; }
    # Stopped after 9 epochs (network 1 done, network 2 part-way), then resumed: the same bytes.
    # shellcheck disable=SC2086
    "$exe" train "$lib" -o "$work/b.rdbn" $quick --stop-after-epochs 9 2> "$work/stop.txt"
    grep -q "stopped after 9 epochs (--stop-after-epochs) at network [0-9]*/10: checkpoint saved to '$work/b.rdbn.ckpt'; re-run the same command to resume" "$work/stop.txt"
    [ ! -e "$work/b.rdbn" ] && [ -e "$work/b.rdbn.ckpt" ]
    # Another configuration refuses the checkpoint and writes nothing.
    # shellcheck disable=SC2086
    if "$exe" train "$lib" -o "$work/b.rdbn" $net --epochs 7 2> "$work/other.txt"; then exit 1; fi
    grep -q "^reachdb: checkpoint '$work/b.rdbn.ckpt' was made with another configuration (epochs 6 vs 7): re-run with the same options, or delete it to start afresh$" "$work/other.txt"
    [ ! -e "$work/b.rdbn" ]
    # shellcheck disable=SC2086
    "$exe" train "$lib" -o "$work/b.rdbn" $quick > /dev/null 2> "$work/resume.txt"
    grep -q "resuming from '$work/b.rdbn.ckpt' at network" "$work/resume.txt"
    cmp "$work/a.rdbn" "$work/b.rdbn"
    [ ! -e "$work/b.rdbn.ckpt" ]
    # float16 weights: the same training stored in about half the bytes, and
    # its eval is what eval of the float32 model with rounded weights gives.
    # shellcheck disable=SC2086
    "$exe" train "$lib" -o "$work/h.rdbn" $quick --weights float16 --name h > /dev/null
    full=$(stat -c %s "$work/a.rdbn") half=$(stat -c %s "$work/h.rdbn")
    [ $((half * 10)) -lt $((full * 6)) ] || { echo "float16 file $half bytes, float32 $full"; exit 1; }
    "$exe" eval "$lib" --model "$work/h.rdbn" --json --no-ik > "$work/h.json"
    "$exe" eval "$lib" --model "$work/a.rdbn" --json --no-ik --weights float16 > "$work/a16.json" 2> "$work/a16.txt"
    grep -q "not stored: the weights were rounded to float16, not the file's" "$work/a16.txt"
    "$python3" - "$work/h.json" "$work/a16.json" <<'PY'
import json, sys
h, a = (json.load(open(p)) for p in sys.argv[1:3])
assert h["weights"] == a["weights"] == "float16", (h["weights"], a["weights"])
assert h["mse"] == a["mse"], "float16 file and rounded float32 model differ"
assert h["synthesis"]["before_ik"] == a["synthesis"]["before_ik"]
PY
    if "$exe" eval "$lib" --model "$work/h.rdbn" --weights float32 2> "$work/up.txt"; then exit 1; fi
    grep -q "^reachdb: --weights float32: $work/h.rdbn stores float16 weights; their float32 values are gone$" "$work/up.txt"
    ;;
  signal)
    # SIGINT after the first checkpoint: stops after that epoch with the
    # checkpoint saved, exit 2 and how to resume; the resumed run equals an
    # uninterrupted one.
    long="--hidden 64,64 --epochs 8 --patience 0 --optimizer adam --threads 1"
    # shellcheck disable=SC2086
    "$exe" train "$lib" -o "$work/ref.rdbn" $long --quiet > /dev/null
    # shellcheck disable=SC2086
    "$exe" train "$lib" -o "$work/int.rdbn" $long 2> "$work/int.txt" > /dev/null &
    pid=$!
    while [ ! -e "$work/int.rdbn.ckpt" ]; do
      kill -0 $pid 2>/dev/null || break
      sleep 0.02
    done
    kill -INT $pid 2>/dev/null || { echo "finished before the signal"; exit 1; }
    rc=0
    wait $pid || rc=$?
    [ "$rc" -eq 2 ] || { echo "exit code $rc after SIGINT, expected 2"; cat "$work/int.txt"; exit 1; }
    grep -q "^reachdb: interrupted by signal 2 at network .*: checkpoint saved to '$work/int.rdbn.ckpt'; re-run the same command to resume$" "$work/int.txt"
    [ ! -e "$work/int.rdbn" ]
    # shellcheck disable=SC2086
    "$exe" train "$lib" -o "$work/int.rdbn" $long --quiet > /dev/null
    cmp "$work/ref.rdbn" "$work/int.rdbn"
    ;;
  eval)
    # Batch 16: 20 epochs of 341 training motions make 440 updates, enough to learn.
    # shellcheck disable=SC2086
    "$exe" train "$lib" -o "$work/m.rdbn" $small --batch 16 > /dev/null
    "$exe" eval "$lib" --model "$work/m.rdbn" > "$work/table.txt"
    grep -q "^model .*m.rdbn on [0-9]* held-out motions of .*lib.db (the model's validation split of its training library, and motions added since)$" "$work/table.txt"
    grep -q "^  chained (as synthesized) " "$work/table.txt"
    grep -q "^  final hand position error, mm " "$work/table.txt"
    grep -q "^  free arm hanging or counter-moving .*%" "$work/table.txt"
    "$exe" eval "$lib" --model "$work/m.rdbn" --json --limit 30 > "$work/eval.json"
    "$sqlite3" "$lib" "SELECT validation_metrics FROM models" > "$work/stored.json"
    "$python3" - "$work/eval.json" "$work/stored.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
stored = json.load(open(sys.argv[2]))
assert e["held_out_motions"] == 30, e["held_out_motions"]
assert e["split"] == "model-validation", e["split"]
mse = e["mse"]
# The chain must beat predicting the mean motion, chained as in synthesis.
for unit in ("raw", "normalized"):
    ch, base = mse["chained"][unit], mse["mean_baseline"][unit]
    print(f"chained {unit} {ch:.4g} vs mean baseline {base:.4g}")
    assert ch < 0.85 * base, (unit, ch, base)  # measured: 0.71 raw, 0.75 normalised
    # Trained on chained inputs (the default), a network fed the true pose
    # is not necessarily better than fed its predecessors' output; both beat the mean.
    assert mse["teacher_forced"][unit] < base, unit
syn = e["synthesis"]
before, after = syn["before_ik"], syn["after_ik"]
assert before["motions"] + before["failed"] == 30
print("hand error before", before["hand_position_m"]["mean"], "after", after["hand_position_m"]["mean"])
# The IK correction meets the goal (generator acceptance: 1 mm) and plants the feet.
assert after["hand_position_m"]["p95"] < 0.001, after["hand_position_m"]
assert after["hand_position_m"]["mean"] < before["hand_position_m"]["mean"]
assert after["foot_slide_m"]["max"] < 0.001, after["foot_slide_m"]
assert syn["ground_truth"]["collision_rate"] == 0
# Naturalness (issue 13): synthesized clips end at rest on the goal after
# the IK, their knees do not dip in the first frame, and the shares are shares.
assert after["end_hand_speed_mps"]["max"] < 0.03, after["end_hand_speed_mps"]
assert after["end_drift_m"]["p95"] < 0.001, after["end_drift_m"]
assert after["knee_first_step_rad"]["max"] < 0.001, after["knee_first_step_rad"]
for k in ("gaze_leads_rate", "free_arm_natural_rate"):
    assert 0 <= after[k] <= 1, (k, after[k])
assert syn["ground_truth"]["head_goal_angle_rad"]["mean"] < 0.5, syn["ground_truth"]["head_goal_angle_rad"]
assert stored["eval"] == e, "eval summary not stored in the models row"
assert len(stored["networks"]) == 10
PY
    # A frame rate no motion may have is refused before anything runs, and the
    # stored metrics stay as they were (it used to run, fail every synthesis
    # and store the empty result).
    if "$exe" eval "$lib" --model "$work/m.rdbn" --fps 1001 2> "$work/fps.txt"; then exit 1; fi
    grep -qx "reachdb: --fps 1001 is out of range: valid is above 0 to 1000 frames/s" "$work/fps.txt"
    "$sqlite3" "$lib" "SELECT validation_metrics FROM models" | cmp - "$work/stored.json"
    # A library the model never saw is held out whole; the result is printed, not
    # stored, in either library.
    "$exe" generate "$work/other.db" --count 300 --seed 4 --quiet
    "$exe" eval "$work/other.db" --model "$work/m.rdbn" --json --no-ik > "$work/other.json" 2> "$work/other.txt"
    grep -q "not stored: the model was not trained on .*other.db$" "$work/other.txt"
    others=$("$sqlite3" "$work/other.db" "SELECT count(*) FROM motions WHERE source = 'ground-truth' AND hand = 'right'")
    "$python3" - "$work/other.json" "$others" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
assert e["split"] == "whole-library", e["split"]
assert e["held_out_motions"] == int(sys.argv[2]), (e["held_out_motions"], sys.argv[2])
PY
    [ "$("$sqlite3" "$work/other.db" "SELECT count(*) FROM models")" -eq 0 ]
    "$sqlite3" "$lib" "SELECT validation_metrics FROM models" | cmp - "$work/stored.json"
    ;;
  bad-data)
    # No ground-truth motions, then a single one (no split possible): one line, exit 2, nothing written.
    "$sqlite3" "$lib" "DELETE FROM motion_frames WHERE motion_id > (SELECT min(id) FROM motions); DELETE FROM motions WHERE id > (SELECT min(id) FROM motions);"
    if "$exe" train "$lib" -o "$work/x.rdbn" 2> "$work/one.txt"; then exit 1; fi
    grep -q "^reachdb: .*lib.db: 1 ground-truth motions: the library's split: split of 1 motions with [01] held out: valid is at least one motion for training and one for validation$" "$work/one.txt"
    "$sqlite3" "$lib" "DELETE FROM motion_frames; DELETE FROM motions;"
    if "$exe" train "$lib" -o "$work/x.rdbn" 2> "$work/none.txt"; then exit 1; fi
    grep -q "^reachdb: .*lib.db has no ground-truth motions: generate some with \`reachdb generate\`$" "$work/none.txt"
    [ "$(wc -l < "$work/none.txt")" -eq 1 ]
    [ ! -e "$work/x.rdbn" ] && [ ! -e "$work/x.rdbn.ckpt" ]
    ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
