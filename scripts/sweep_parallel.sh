#!/usr/bin/env bash
# A sweep as N shards under GNU parallel on this machine (Debian package `parallel`), J at once,
# into one results folder, then merged. A killed or failed shard is simply run again: each
# shard skips the runs it has finished.
#   bash scripts/sweep_parallel.sh SPEC.json OUT N [J]
# EGOMPC names the egompc binary (default: egompc on PATH).
set -euo pipefail
if [ $# -lt 3 ] || [ $# -gt 4 ]; then
  echo "usage: bash scripts/sweep_parallel.sh SPEC.json OUT SHARDS [JOBS]" >&2
  exit 2
fi
spec=$1 out=$2 shards=$3 jobs=${4:-$(nproc)}
egompc=${EGOMPC:-egompc}
command -v parallel > /dev/null || { echo "sweep_parallel: GNU parallel is not installed (apt-get install parallel)" >&2; exit 2; }
case "$shards$jobs" in *[!0-9]*) echo "sweep_parallel: SHARDS and JOBS must be whole numbers, got '$shards' and '$jobs'" >&2; exit 2 ;; esac
# --halt now,fail=1: a shard that fails stops the others (its message is the one to read).
parallel --will-cite --halt now,fail=1 -j "$jobs" \
  "$egompc" sweep "$spec" --out "$out" --shard {}/"$shards" --no-merge --quiet ::: $(seq 1 "$shards")
"$egompc" sweep merge "$out"
