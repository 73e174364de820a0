#!/bin/sh
# bench/shard_timing.sh REACHDB WORKDIR [COUNT] [SHARDS]: wall time of the same
# requests made four ways, back to back (docs/cluster.md, figures in
# docs/RESULTS.md "On a cluster"): one process with 1 thread and with all
# cores, SHARDS shards with xargs -P (one process per core) + merge, and a
# SHARDS-task Slurm array + the dependent merge on scripts/slurm/local-cluster
# (one node of this machine's cores, tasks of 1 CPU; timed from submission to
# the merge's end). For `generate --count
# COUNT --seed 7` (default 2000) and a sweep grid of 3000 items on the
# shipped chain. Every sharded result is checked equal to the single run.
set -eu
exe=$1 work=$2 count=${3:-2000} shards=${4:-4}
repo=$(cd "$(dirname "$0")/.." && pwd)
export REACHDB="$exe"
rm -rf "$work"
mkdir -p "$work"
cd "$work"
# The commands' summary lines go to WORKDIR/log.txt.
exec 3>&2 2> log.txt
# shellcheck disable=SC2086
{
  gen="--count $count --seed 7"
  grid="--heights 1.5:2.0:0.1 --velocities 0.8,1.2,1.6,2.0 --goal-x=-0.4:-0.2:0.05 --goal-y 0.9:1.3:0.1 --goal-z 0.3:0.5:0.05"
  now() { date +%s.%N; }
  since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
  parts() { k=0; while [ $k -lt "$shards" ]; do echo "$1-shards/shard-$k.db"; k=$((k + 1)); done; }
  for command in generate sweep; do
    [ $command = generate ] && options=$gen || options=$grid
    t=$(now); "$exe" $command one-1.db $options --threads 1 --quiet; one_1=$(since "$t")
    t=$(now); "$exe" $command one-all.db $options --threads 0 --quiet; one_all=$(since "$t")
    mkdir -p xargs-shards
    t=$(now)
    seq 0 $((shards - 1)) | xargs -P "$(nproc)" -I{} \
      "$exe" $command xargs-shards/shard-{}.db --shard {}/$shards $options --threads 1 --quiet
    xargs_s=$(since "$t")
    t=$(now)
    # shellcheck disable=SC2046
    "$exe" merge xargs.db $(parts xargs)
    merge_s=$(since "$t")
    # Timed inside the cluster: submission to the merge's end, not the daemons' start and stop.
    # shellcheck disable=SC2016
    "$repo/scripts/slurm/local-cluster" sh -c 't=$(date +%s.%N); "$@" && date +%s.%N > slurm.end && echo "$t" > slurm.start' \
      sh "$repo/scripts/slurm/submit" --wait $command slurm.db "$shards" $options > slurm.txt 2>&1 \
      || { cat slurm.txt >&3; exit 1; }
    slurm_s=$(awk -v a="$(cat slurm.start)" -v b="$(cat slurm.end)" 'BEGIN { printf "%.1f", b - a }')
    for db in xargs.db slurm.db; do
      sh "$repo/tests/generate_cli/compare_libraries.sh" sqlite3 one-1.db $db > /dev/null \
        || { echo "$command: $db differs from one run" >&3; exit 1; }
    done
    echo "$command $options: 1 process, 1 thread $one_1 s; 1 process, all cores $one_all s;" \
      "$shards shards by xargs -P $(nproc) $xargs_s s + merge $merge_s s;" \
      "$shards-task Slurm array + merge $slurm_s s"
    rm -rf ./*.db* ./*-shards slurm.*
  done
}
