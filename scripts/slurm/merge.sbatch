#!/bin/sh
# The job after a shard array (docs/cluster.md): DIR/shard-0.db .. shard-(N-1).db
# merged into OUT, which then equals a single-machine run row for row.
#
#   sbatch --dependency=afterok:ARRAY_JOB --kill-on-invalid-dep=yes scripts/slurm/merge.sbatch OUT DIR N
#SBATCH --job-name=reachdb-merge
#SBATCH --cpus-per-task=1
set -eu
[ $# -eq 3 ] || { echo "usage: sbatch $0 OUT DIR N" >&2; exit 2; }
out=$1 dir=$2 shards=$3
set --
k=0
while [ "$k" -lt "$shards" ]; do
  set -- "$@" "$dir/shard-$k.db"
  k=$((k + 1))
done
exec "${REACHDB:-reachdb}" merge "$out" "$@"
