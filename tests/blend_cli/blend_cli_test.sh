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
  *) echo "unknown mode $mode"; exit 2 ;;
esac
