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
# Hostile names reach egompc as one argument each, never through a shell: a space, quotes,
# '$(...)' and a leading '-' in both the spec's and the folder's name, run from inside $work.
mkdir "$work/cwd"
sed "s#\"../../../scenes/#\"$src/scenes/#" "$spec" > "$work/cwd/-spec 'q' \"d\".json"  # the scene by its absolute path
hostile='-o $(touch PWNED) `touch PWNED2` Bob'"'"'s results'
(cd "$work/cwd" && bash "$src/scripts/sweep_parallel.sh" "-spec 'q' \"d\".json" "$hostile" 2 2) > "$work/hostile.txt"
grep -q '^merged           40 of 40 runs' "$work/hostile.txt"
test ! -e "$work/cwd/PWNED" && test ! -e "$work/cwd/PWNED2" && test ! -e PWNED
test "$(ls "$work/cwd/$hostile/runs" | grep -c '\.json$')" = 40
python3 "$src/scripts/sweep_results_equal.py" "$work/one/results.csv" "$work/cwd/$hostile/results.csv"
echo "GNU parallel: 4 shards merged to the unsharded results; hostile file names stay names"
