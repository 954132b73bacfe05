#!/usr/bin/env bash
# A sweep in 4 shards under GNU parallel gives the table of the same sweep run unsharded.
#   bash scripts/test_sweep_parallel.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/egompc_sweep_parallel.XXXXXX")
trap 'rm -rf "$work"' EXIT
export EGOMPC="$build/app/egompc"
spec="$src/tests/data/sweeps/small.json"
"$EGOMPC" sweep "$spec" --out "$work/one" --quiet --no-figures
bash "$src/scripts/sweep_parallel.sh" "$spec" "$work/four" 4 2 | tee "$work/merge.txt"
grep -q '^merged           40 of 40 runs' "$work/merge.txt"
test -s "$work/four/figures/cost.png"
test "$(ls "$work/four/runs" | grep -c '\.json$')" = 40
python3 "$src/scripts/sweep_results_equal.py" "$work/one/results.csv" "$work/four/results.csv"
echo "GNU parallel: 4 shards merged to the unsharded results"
