#!/usr/bin/env bash
# A sweep as N shards under GNU parallel on this machine (Debian package `parallel`), J at once,
# into one results folder, then merged. A killed or failed shard is simply run again: each
# shard skips the runs it has finished.
#   bash scripts/sweep_parallel.sh SPEC.json OUT N [J]
# EGOMPC names the egompc binary (default: egompc on PATH). Any file name works for SPEC and OUT
# (spaces, quotes, '$(...)', a leading '-'): they reach egompc as arguments, never through a shell.
set -euo pipefail
if [ $# -lt 3 ] || [ $# -gt 4 ]; then
  echo "usage: bash scripts/sweep_parallel.sh SPEC.json OUT SHARDS [JOBS]" >&2
  exit 2
fi
shards=$3 jobs=${4:-$(nproc)}
case "$shards" in '' | *[!0-9]*) echo "sweep_parallel: SHARDS must be a whole number, got '$shards'" >&2; exit 2 ;; esac
case "$jobs" in '' | *[!0-9]*) echo "sweep_parallel: JOBS must be a whole number, got '$jobs'" >&2; exit 2 ;; esac
# Absolute paths: a name that starts with '-' is then no flag of egompc's.
spec=$(realpath -m -- "$1") out=$(realpath -m -- "$2")
egompc=${EGOMPC:-egompc}
command -v parallel > /dev/null || { echo "sweep_parallel: GNU parallel is not installed (apt-get install parallel)" >&2; exit 2; }
# -q: parallel quotes every word of the command, so the shell it starts reads each as one
# argument. --halt now,fail=1: a shard that fails stops the others (its message is the one to read).
parallel --will-cite -q --halt now,fail=1 -j "$jobs" \
  "$egompc" sweep "$spec" --out "$out" --shard "{}/$shards" --no-merge --quiet ::: $(seq 1 "$shards")
"$egompc" sweep merge "$out"
