#!/usr/bin/env bash
# A sweep as a Slurm job array of N shards (scripts/sweep.sbatch), then a merge job that starts
# when every shard has ended (afterany: a failed shard leaves its runs missing, and the merge
# says which). OUT must be on a file system that the nodes share. Prints the two job ids.
#   bash scripts/sweep_slurm.sh SPEC.json OUT N [sbatch options, e.g. --partition=short --time=2:00:00]
# EGOMPC names the egompc binary (default: egompc on PATH); give an absolute path the nodes see.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: bash scripts/sweep_slurm.sh SPEC.json OUT SHARDS [sbatch options...]" >&2
  exit 2
fi
spec=$(realpath "$1") out=$(realpath -m "$2") shards=$3
shift 3
case "$shards" in '' | *[!0-9]*) echo "sweep_slurm: SHARDS must be a whole number, got '$shards'" >&2; exit 2 ;; esac
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out/slurm"
array=$(sbatch --parsable "$@" --array="1-$shards" --output="$out/slurm/shard-%a.out" \
  "$here/sweep.sbatch" "$spec" "$out")
array=${array%%;*}
merge=$(sbatch --parsable "$@" --job-name=egompc-merge --dependency="afterany:$array" \
  --output="$out/slurm/merge.out" --wrap "'${EGOMPC:-egompc}' sweep merge '$out'")
echo "submitted shards as job $array, the merge as job $merge; results in $out"
