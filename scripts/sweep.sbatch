#!/usr/bin/env bash
# One shard of a sweep per task of a Slurm job array: task K runs shard K of N. N is the sweep's
# shard count, given once (not the array's size), so a failed task can be run again alone:
#   sbatch --array=1-N scripts/sweep.sbatch SPEC.json OUT N      # the whole sweep
#   sbatch --array=7 scripts/sweep.sbatch SPEC.json OUT N        # shard 7 again
# Submitted so by scripts/sweep_slurm.sh. EGOMPC names the egompc binary (default: egompc on
# PATH); sbatch passes the environment on.
#SBATCH --job-name=egompc-sweep
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: sbatch --array=1-N sweep.sbatch SPEC.json OUT N" >&2
  exit 2
fi
spec=$1 out=$2 n=$3
# A relative name that starts with '-' is a file, not a flag of egompc's.
case "$spec" in -*) spec=./$spec ;; esac
case "$out" in -*) out=./$out ;; esac
: "${SLURM_ARRAY_TASK_ID:?run this script as a job array: sbatch --array=1-N sweep.sbatch SPEC OUT N}"
k=$SLURM_ARRAY_TASK_ID
case "$n$k" in *[!0-9]*) echo "sweep.sbatch: N and the task id must be whole numbers, got '$n' and '$k'" >&2; exit 2 ;; esac
if [ "$k" -lt 1 ] || [ "$k" -gt "$n" ]; then
  echo "sweep.sbatch: task $k is not a shard of $n (submit --array with ids from 1 to $n)" >&2
  exit 2
fi
exec "${EGOMPC:-egompc}" sweep "$spec" --out "$out" --shard "$k/$n" --no-merge --quiet
