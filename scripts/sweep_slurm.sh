#!/usr/bin/env bash
# A sweep as a Slurm job array of N shards (scripts/sweep.sbatch), then a merge job
# (scripts/sweep_merge.sbatch) that starts when every shard has ended (afterany: a failed shard
# leaves its runs missing, and the merge says which). OUT must be on a file system that the
# nodes share. Prints the two job ids.
#   bash scripts/sweep_slurm.sh SPEC.json OUT N [sbatch options, e.g. --partition=short --time=2:00:00]
# EGOMPC names the egompc binary (default: egompc on PATH); give an absolute path the nodes see.
# Any file name works for SPEC and OUT: each reaches egompc as one argument, never through a shell.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: bash scripts/sweep_slurm.sh SPEC.json OUT SHARDS [sbatch options...]" >&2
  exit 2
fi
spec=$(realpath -- "$1") out=$(realpath -m -- "$2") shards=$3
shift 3
case "$shards" in '' | *[!0-9]*) echo "sweep_slurm: SHARDS must be a whole number, got '$shards'" >&2; exit 2 ;; esac
[ "$shards" -ge 1 ] || { echo "sweep_slurm: SHARDS must be at least 1, got $shards" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p -- "$out/slurm"
# Slurm reads '%' in --output as a pattern ('%a' the task): a literal one is written '%%'.
logs=${out//%/%%}/slurm
# The shard count goes to each task as an argument, fixed now: a task run again alone
# (sbatch --array=7 ... sweep.sbatch SPEC OUT N) still runs shard 7 of N.
array=$(sbatch --parsable "$@" --array="1-$shards" --output="$logs/shard-%a.out" \
  "$here/sweep.sbatch" "$spec" "$out" "$shards")
array=${array%%;*}
merge=$(sbatch --parsable "$@" --job-name=egompc-merge --dependency="afterany:$array" \
  --output="$logs/merge.out" "$here/sweep_merge.sbatch" "$out")
echo "submitted shards as job $array, the merge as job $merge; results in $out"
