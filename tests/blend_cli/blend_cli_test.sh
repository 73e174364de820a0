#!/bin/sh
# blend_cli_test.sh MODE REACHDB PYTHON3 SRCDIR WORKDIR: the blending methods
# through the real binary on a library made by `reachdb generate` (300
# indices, seed 5, one thread).
set -eu
mode=$1 exe=$2 python3=$3 src=$4 work=$5
mkdir -p "$work"
rm -rf "${work:?}"/*
lib="$work/lib.db"
"$exe" generate "$lib" --count 300 --seed 5 --threads 1 --quiet
case $mode in
  blend)
    for method in knn rbf barycentric; do
      "$exe" blend "$lib" --method $method --height 1.75 --velocity 1.2 --goal=-0.3,1.1,0.4 \
        -o "$work/$method.glb" > "$work/$method.txt"
      [ -s "$work/$method.glb" ] || { echo "$method: no clip"; exit 1; }
      grep -q "after IK" "$work/$method.txt"
      grep -q "example motions by $method" "$work/$method.txt"
    done
    "$exe" blend "$lib" --method rbf --goal=-0.3,1.1,0.4 --no-ik -o "$work/raw.bvh" > "$work/raw.txt"
    grep -q "no IK post-processing" "$work/raw.txt"
    head -c 9 "$work/raw.bvh" | grep -q HIERARCHY
    ;;
  eval)
    "$exe" eval "$lib" --methods generator,knn,rbf,barycentric --n 12 --threads 1 --json \
      > "$work/eval.json"
    "$python3" "$src/check_eval.py" "$work/eval.json"
    "$exe" eval "$lib" --methods knn --n 4 --threads 1 --no-ik > "$work/eval.md"
    grep -q "^| knn | raw |" "$work/eval.md"
    ;;
  sweep)
    # The generator fills a library like the chain does: ground-truth rows, no model.
    out="$work/swept.db"
    "$exe" sweep "$out" --method generator --heights 1.75 --velocities 1.2 --goal-x=-0.3 \
      --goal-y 1.0,1.2 --goal-z 0.35,0.45 --threads 1 --quiet 2> "$work/sweep.txt"
    grep -q "4 motions stored of 4 items" "$work/sweep.txt"
    "$exe" query "$out" --source ground-truth --ids > "$work/ids.txt"
    [ "$(wc -l < "$work/ids.txt")" -eq 4 ] || { cat "$work/ids.txt"; exit 1; }
    # Re-run: the job is complete, nothing added.
    "$exe" sweep "$out" --method generator --heights 1.75 --velocities 1.2 --goal-x=-0.3 \
      --goal-y 1.0,1.2 --goal-z 0.35,0.45 --threads 1 --quiet 2> "$work/again.txt"
    grep -q "job already complete" "$work/again.txt"
    # Each blending method fills the examples' own library with its source's
    # rows; its examples stay the ground truth (blended rows never join them).
    grid="--heights 1.75 --velocities 1.2 --goal-x=-0.3 --goal-y 1.0,1.2 --goal-z 0.35,0.45"
    truth=$(sqlite3 "$lib" "SELECT count(*) FROM motions WHERE source = 'ground-truth'")
    for method in knn rbf barycentric; do
      # shellcheck disable=SC2086
      "$exe" sweep "$lib" --method $method $grid --threads 1 --quiet 2> "$work/$method.txt"
      grep -q "4 motions stored of 4 items" "$work/$method.txt"
      [ "$("$exe" query "$lib" --source $method --ids | wc -l)" -eq 4 ]
      count=$(sqlite3 "$lib" "SELECT json_extract(config, '\$.examples.count') FROM sweeps
                              WHERE json_extract(config, '\$.method') = '$method'")
      [ "$count" = "$truth" ] || { echo "$method: $count examples, $truth ground truth"; exit 1; }
    done
    # info counts each blending method's rows under its source.
    "$exe" info "$lib" > "$work/info.txt"
    for method in knn rbf barycentric; do grep -q "^  $method: 4$" "$work/info.txt"; done
    # --examples names another library: the same rows as blending in place.
    # shellcheck disable=SC2086
    "$exe" sweep "$work/elsewhere.db" --method rbf --examples "$lib" $grid --threads 1 --quiet
    for db in "$lib" "$work/elsewhere.db"; do
      sqlite3 "$db" "SELECT height_m, velocity_mps, goal_x, goal_y, goal_z, duration_s,
                     hand_position_error_m, jerk_mps3, hex(f.frames) FROM motions m
                     JOIN motion_frames f ON f.motion_id = m.id WHERE source = 'rbf'
                     ORDER BY gen_index"
    done > "$work/both.txt"
    half=$(($(wc -l < "$work/both.txt") / 2))
    [ "$half" -eq 4 ]
    head -n $half "$work/both.txt" > "$work/in_place.txt"
    tail -n $half "$work/both.txt" > "$work/elsewhere.txt"
    cmp "$work/in_place.txt" "$work/elsewhere.txt"
    ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
