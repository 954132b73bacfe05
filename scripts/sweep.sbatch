#!/usr/bin/env bash
# One shard of a sweep per task of a Slurm job array: task K of the array runs shard K of N,
# whatever the array's first index. Submitted by scripts/sweep_slurm.sh, or by hand:
#   sbatch --array=1-N scripts/sweep.sbatch SPEC.json OUT
# EGOMPC names the egompc binary (default: egompc on PATH); sbatch passes the environment on.
#SBATCH --job-name=egompc-sweep
#SBATCH --cpus-per-task=1
set -euo pipefail
spec=$1 out=$2
: "${SLURM_ARRAY_TASK_ID:?run this script as a job array: sbatch --array=1-N}"
n=$SLURM_ARRAY_TASK_COUNT
k=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1))
exec "${EGOMPC:-egompc}" sweep "$spec" --out "$out" --shard "$k/$n" --no-merge --quiet
