#!/bin/sh
# One task of a Slurm array: shard K of a `reachdb generate` or `reachdb sweep`
# (docs/cluster.md). Task K writes DIR/shard-K.db with --shard K/N; the
# other options are the command's own, the same in every task.
#
#   sbatch --array=0-$((N - 1)) scripts/slurm/shard.sbatch generate|sweep DIR N [options...]
#
# A task that fails or is killed resumes where it stopped when run again:
#   sbatch --array=K scripts/slurm/shard.sbatch ...   (the same arguments)
# Threads: --threads among the options, else the task's --cpus-per-task (default 1).
# $REACHDB names the binary (default: reachdb on PATH).
#SBATCH --job-name=reachdb-shard
#SBATCH --cpus-per-task=1
set -eu
[ $# -ge 3 ] || { echo "usage: sbatch --array=0-N-1 $0 generate|sweep DIR N [options...]" >&2; exit 2; }
command=$1 dir=$2 shards=$3
shift 3
k=${SLURM_ARRAY_TASK_ID:?not a Slurm array task: submit with sbatch --array=0-N-1}
# All cores of a shared node would oversubscribe it: the CPUs Slurm gave the task.
threads=--threads=${SLURM_CPUS_PER_TASK:-1}
for option in "$@"; do
  case $option in --threads | --threads=*) threads="" ;; esac
done
# $threads unquoted on purpose: no word when the options have their own.
# shellcheck disable=SC2086
exec "${REACHDB:-reachdb}" "$command" "$dir/shard-$k.db" --shard "$k/$shards" $threads --quiet "$@"
