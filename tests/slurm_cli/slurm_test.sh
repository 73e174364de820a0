#!/bin/sh
# slurm_test.sh REACHDB SQLITE3 REPO: a single-node Slurm cluster (slurmctld and
# slurmd of Debian's slurm-wlm, on 127.0.0.1, auth/none, no cgroups) from a
# slurm.conf generated in a temporary folder, started here and stopped on
# every exit. scripts/slurm/submit runs a tiny generate and a tiny sweep as
# 4-task arrays with the merge as a dependent job; each merged library equals
# a single-machine run row for row. A failing array cancels its merge.
# If the daemons cannot run here the test fails, saying why: it never skips.
set -eu
exe=$1 sqlite3=$2 repo=$3
# Under the CTest TIMEOUT (120 s), so that the cleanup below always runs.
deadline_s=90
tmp=$(mktemp -d "${TMPDIR:-/tmp}/reachdb-slurm.XXXXXX")
export SLURM_CONF="$tmp/slurm.conf" REACHDB="$exe"
ctld_pid="" slurmd_pid=""
start=$(date +%s)
fail() {
  echo "FAIL: $*"
  for log in "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/*-shards/*.out; do
    [ -f "$log" ] && { echo "--- $log"; tail -n 15 "$log"; }
  done
  exit 1
}
# Jobs cancelled, then the daemons stopped (killed when they do not stop), then the folder removed.
cleanup() {
  rc=$?
  trap - EXIT INT TERM
  if [ -n "$ctld_pid" ] && kill -0 "$ctld_pid" 2>/dev/null; then
    jobs=$(squeue -h -o %A 2>/dev/null || true)
    # shellcheck disable=SC2086
    [ -z "$jobs" ] || scancel $jobs 2>/dev/null || true
    i=0
    while [ $i -lt 50 ] && [ -n "$(squeue -h -o %A 2>/dev/null || true)" ]; do sleep 0.1; i=$((i + 1)); done
  fi
  for pid in $slurmd_pid $ctld_pid; do
    kill "$pid" 2>/dev/null || continue
    i=0
    while [ $i -lt 50 ] && kill -0 "$pid" 2>/dev/null; do sleep 0.1; i=$((i + 1)); done
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM
elapsed_s() { echo $(($(date +%s) - start)); }

# Two free TCP ports on 127.0.0.1 for the daemons (another run may hold the usual 6817/6818).
ports=$(python3 -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
set -- $ports
ctld_port=$1 slurmd_port=$2
mkdir -p "$tmp/state" "$tmp/spool"
cpus=$(nproc)
# proctrack/linuxproc and task/none: no cgroups, which containers often lack.
cat > "$SLURM_CONF" <<CONF
ClusterName=reachdb-test
SlurmctldHost=$(uname -n | cut -d. -f1)(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/none
CredType=cred/none
SlurmUser=$(id -un)
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
ReturnToService=2
NodeName=reachdb-node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=reachdb Nodes=reachdb-node Default=YES MaxTime=INFINITE State=UP
CONF
command -v slurmctld >/dev/null || PATH=$PATH:/usr/sbin
command -v slurmctld >/dev/null && command -v slurmd >/dev/null \
  || fail "slurmctld or slurmd is not installed (scripts/bootstrap installs slurmctld, slurmd)"
slurmctld -D -f "$SLURM_CONF" > "$tmp/slurmctld.out" 2>&1 &
ctld_pid=$!
slurmd -D -N reachdb-node -f "$SLURM_CONF" > "$tmp/slurmd.out" 2>&1 &
slurmd_pid=$!
# The node idle: both daemons up and registered.
until [ "$(sinfo -h -N -o %T 2>/dev/null || true)" = idle ]; do
  kill -0 $ctld_pid 2>/dev/null || fail "slurmctld exited: $(cat "$tmp/slurmctld.out")"
  kill -0 $slurmd_pid 2>/dev/null || fail "slurmd exited: $(cat "$tmp/slurmd.out")"
  [ "$(elapsed_s)" -lt 30 ] || fail "the node is not idle after 30 s: $(sinfo -N 2>&1 || true)"
  sleep 0.2
done
echo "cluster up in $(elapsed_s) s: $cpus CPUs, ports $ctld_port $slurmd_port"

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
cd "$tmp"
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
