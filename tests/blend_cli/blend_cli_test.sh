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
    ;;
  *) echo "unknown mode $mode"; exit 2 ;;
esac
