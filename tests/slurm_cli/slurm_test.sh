#!/bin/sh
# slurm_test.sh REACHDB SQLITE3 REPO WORKDIR, run by scripts/slurm/local-cluster
# (a real single-node Slurm of Debian's slurm-wlm, started for the test and
# stopped after): scripts/slurm/submit runs a tiny generate and a tiny sweep
# as 4-task arrays with the merge as a dependent job; each merged library
# equals a single-machine run row for row, and a failing array cancels its
# merge. Never skips: without a cluster it fails, saying why.
# Options in variables split into words on purpose:
# shellcheck disable=SC2086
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
gen="--count 40 --seed 7"
grid="--heights 1.6,1.8 --velocities 1.0:1.4:0.4 --goal-x=-0.3,-0.2 --goal-y 1.1 --goal-z 0.35,0.45"
# Three submissions at once, each waiting for its merge; --count 0 fails in
# every task, so its merge must be cancelled, not run on partial shards.
submit() { "$repo/scripts/slurm/submit" --wait "$@"; }
submit generate gen.db 4 $gen > gen.txt 2>&1 &
gen_pid=$!
submit sweep sweep.db 4 $grid --name grid > sweep.txt 2>&1 &
sweep_pid=$!
submit generate bad.db 4 --count 0 > bad.txt 2>&1 &
bad_pid=$!
# The single-machine runs, meanwhile.
"$exe" generate ref-gen.db $gen --threads 1 --quiet
"$exe" sweep ref-sweep.db $grid --name grid --threads 1 --quiet
while kill -0 $gen_pid 2>/dev/null || kill -0 $sweep_pid 2>/dev/null || kill -0 $bad_pid 2>/dev/null; do
  [ "$(elapsed_s)" -lt $deadline_s ] || fail "the jobs are not done after $deadline_s s: $(squeue 2>&1)"
  sleep 0.2
done
wait $gen_pid || fail "generate: $(cat gen.txt)"
wait $sweep_pid || fail "sweep: $(cat sweep.txt)"
if wait $bad_pid; then fail "the merge after a failed array ran: $(cat bad.txt)"; fi
grep -q "^merge job [0-9]* CANCELLED$" bad.txt || fail "the merge after a failed array: $(cat bad.txt)"
[ ! -e bad.db ] || fail "a merge wrote bad.db after a failed array"
echo "arrays and merges done in $(elapsed_s) s"

for k in 0 1 2 3; do
  [ "$("$sqlite3" gen-shards/shard-$k.db "SELECT count(*) FROM jobs WHERE key LIKE '% shard $k/4'")" = 1 ] \
    || fail "gen-shards/shard-$k.db is not shard $k/4"
done
sh "$repo/tests/generate_cli/compare_libraries.sh" "$sqlite3" ref-gen.db gen.db || fail "merged generate differs"
sh "$repo/tests/generate_cli/compare_libraries.sh" "$sqlite3" ref-sweep.db sweep.db || fail "merged sweep differs"
"$exe" generate gen.db $gen 2>&1 | grep -q "job already complete" || fail "gen.db is not the finished job"
echo "done in $(elapsed_s) s"
