#!/bin/sh
# slurm_test.sh REACHDB SQLITE3 REPO WORKDIR, run by scripts/slurm/local-cluster
# (a real single-node Slurm of Debian's slurm-wlm, started for the test and
# stopped after): scripts/slurm/submit runs a tiny generate and a tiny sweep
# as 4-task arrays with the merge as a dependent job; each merged library
# equals a single-machine run row for row, and a failing array cancels its
# merge. Never skips: without a cluster it fails, saying why.
set -eu
exe=$1 sqlite3=$2 repo=$3 work=$4
# Under the CTest TIMEOUT, so that local-cluster's cleanup always runs.
deadline_s=90
[ -n "${SLURM_CONF:-}" ] || { echo "FAIL: no SLURM_CONF: run me under scripts/slurm/local-cluster"; exit 1; }
export REACHDB="$exe"
rm -rf "$work"
mkdir -p "$work"
cd "$work"
start=$(date +%s)
elapsed_s() { echo $(($(date +%s) - start)); }
fail() {
  echo "FAIL: $*"
  for log in "$work"/*-shards/*.out; do [ -f "$log" ] && { echo "--- $log"; tail -n 5 "$log"; }; done
  exit 1
}
# wait_job ID: $state becomes the job's end state (COMPLETED, FAILED, CANCELLED, ...).
wait_job() {
  while :; do
    state=$(scontrol show job -o "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
    case $state in PENDING | RUNNING | CONFIGURING | COMPLETING | '') ;; *) return ;; esac
    [ "$(elapsed_s)" -lt $deadline_s ] || fail "job $1 still $state after $deadline_s s"
    sleep 0.2
  done
}

gen="--count 40 --seed 7"
grid="--heights 1.6,1.8 --velocities 1.0:1.4:0.4 --goal-x=-0.3,-0.2 --goal-y 1.1 --goal-z 0.35,0.45"
set -- $("$repo/scripts/slurm/submit" generate gen.db 4 $gen)
gen_array=$1 gen_merge=$2
set -- $("$repo/scripts/slurm/submit" sweep sweep.db 4 $grid --name grid)
sweep_array=$1 sweep_merge=$2
# --count 0 fails in every task: the merge must be cancelled, not run on partial shards.
set -- $("$repo/scripts/slurm/submit" generate bad.db 4 --count 0)
bad_merge=$2
echo "submitted: generate $gen_array + merge $gen_merge, sweep $sweep_array + merge $sweep_merge"
# The single-machine runs, meanwhile.
"$exe" generate ref-gen.db $gen --threads 1 --quiet
"$exe" sweep ref-sweep.db $grid --name grid --threads 1 --quiet
for job in $gen_merge $sweep_merge; do
  wait_job $job
  [ "$state" = COMPLETED ] || fail "merge job $job ended $state"
done
wait_job $bad_merge
[ "$state" = CANCELLED ] || fail "the merge after a failed array ended $state, not CANCELLED"
[ ! -e bad.db ] || fail "a merge ran after a failed array"
echo "arrays and merges done in $(elapsed_s) s"

for k in 0 1 2 3; do
  [ "$("$sqlite3" gen-shards/shard-$k.db "SELECT count(*) FROM jobs WHERE key LIKE '% shard $k/4'")" = 1 ] \
    || fail "gen-shards/shard-$k.db is not shard $k/4"
done
sh "$repo/tests/generate_cli/compare_libraries.sh" "$sqlite3" ref-gen.db gen.db || fail "merged generate differs"
sh "$repo/tests/generate_cli/compare_libraries.sh" "$sqlite3" ref-sweep.db sweep.db || fail "merged sweep differs"
"$exe" generate gen.db $gen 2>&1 | grep -q "job already complete" || fail "gen.db is not the finished job"
echo "done in $(elapsed_s) s"
