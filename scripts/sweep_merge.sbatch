#!/usr/bin/env bash
# The merge job of a Slurm sweep (scripts/sweep_slurm.sh submits it after the shards):
#   sbatch --dependency=afterany:ARRAY_JOB scripts/sweep_merge.sbatch OUT
# EGOMPC names the egompc binary (default: egompc on PATH).
#SBATCH --job-name=egompc-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "usage: sbatch sweep_merge.sbatch OUT" >&2
  exit 2
fi
out=$1
case "$out" in -*) out=./$out ;; esac  # a file, not a flag
exec "${EGOMPC:-egompc}" sweep merge "$out"
