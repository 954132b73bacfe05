#!/usr/bin/env bash
# The library as a user meets it: install the build into a temporary prefix, build examples/
# against it out of tree with no flags of ours (no build type: the consumer keeps its own
# defaults, assertions on), build hello once more by pkg-config, and run each program.
#   bash scripts/test_examples.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/egompc_examples.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/egompc/egompcConfig.cmake"
test -f "$work/prefix/lib/pkgconfig/egompc-engine.pc"
test -f "$work/prefix/include/egompc/engine/egompc.hpp"
cmake -S "$src/examples" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/build" -j "$(nproc)" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
cd "$work"
./build/hello | tee hello.txt
grep -q '^goal_reached after' hello.txt
# The README says what hello prints: that line, to the letter.
said=$(grep -o 'It prints `[^`]*`' "$src/README.md" | head -1 | sed 's/^It prints `//; s/`$//')
test -n "$said" && grep -qxF "$said" hello.txt || { echo "the README says hello prints \"$said\"; it printed: $(cat hello.txt)"; exit 1; }
test -s hello_trace.jsonl
./build/bicycle_disks "$work/bicycle.mp4" | tee bicycle.txt
grep -q '^goal_reached after' bicycle.txt
test -s "$work/bicycle.mp4" && test -s bicycle_disks_trace.jsonl
./build/smooth_barrier "$src/scenes/fig8.json" "$work/barrier.png" | tee barrier.txt
test "$(grep -c 'goal_reached after' barrier.txt)" = 2
test -s "$work/barrier.png"
# Every example's README quotes what its program prints ("It prints `...`"): each quote is in
# the program's output, to the letter.
for ex in hello:hello.txt bicycle_disks:bicycle.txt smooth_barrier:barrier.txt; do
  python3 - "$src/examples/${ex%%:*}/README.md" "${ex#*:}" <<'PY' || exit 1
import re, sys
readme, out = open(sys.argv[1]).read(), open(sys.argv[2]).read()
said = re.search(r"It prints (.*?)(?:\band writes\b|$)", " ".join(readme.split("\n")), re.S)
quotes = re.findall(r"`([^`]*)`", said.group(1)) if said else []
missing = [q for q in quotes if " ".join(q.split()) not in " ".join(out.split())]
if not quotes or missing:
    sys.exit(f"{sys.argv[1]}: quotes {quotes}, not printed: {missing}; the program printed:\n{out}")
PY
done
# The installed egompc renders a user's trace it has no model for, from the trace alone.
"$work/prefix/bin/egompc" render bicycle_disks_trace.jsonl --step 2 --out "$work/frames" > /dev/null
test -s "$work/frames/frame_00000.png"
# The engine by pkg-config, with the compiler's defaults.
PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" g++ "$src/examples/hello/main.cpp" -o hello_pc \
  $(PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --cflags --libs egompc-engine)
./hello_pc | grep -q '^goal_reached after'
# A program that renders, by pkg-config egompc-render alone.
g++ "$src/examples/bicycle_disks/main.cpp" -o bicycle_pc \
  $(PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --cflags --libs egompc-render)
./bicycle_pc "$work/bicycle_pc.mp4" | grep -q '^goal_reached after'
# The spelling of 0.2 (<engine/...>, <render/...>) still compiles, for this release.
printf '#include <engine/egompc.hpp>\n#include <render/export.hpp>\nint main() { return 0; }\n' > old_spelling.cpp
g++ -fsyntax-only old_spelling.cpp $(PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --cflags egompc-render)
# The paper's figures from the installed egompc, run from an empty folder: the installed scenes.
mkdir empty && (cd empty && "$work/prefix/bin/egompc" figures fig3 --out "$work/fig" > ../figures.txt 2>&1) ||
  { cat figures.txt; exit 1; }
test -s "$work/fig/fig3.png"
# The installed sweep scripts, on the installed egompc.
for f in sweep_parallel.sh sweep_slurm.sh sweep.sbatch sweep_merge.sbatch sweep_results_equal.py; do
  test -x "$work/prefix/share/egompc/scripts/$f" || { echo "not installed: share/egompc/scripts/$f"; exit 1; }
done
sed "s#\"../../../scenes/#\"$work/prefix/share/egompc/scenes/#" "$src/tests/data/sweeps/tiny.json" > tiny.json
EGOMPC="$work/prefix/bin/egompc" bash "$work/prefix/share/egompc/scripts/sweep_parallel.sh" tiny.json tiny_out 2 2 > sweep.txt
grep -q '^merged           2 of 2 runs' sweep.txt
# The Python module from the prefix, where the build has it.
if [ -d "$work/prefix/lib/python3/dist-packages/egompc" ]; then
  PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
    "import egompc, numpy; r = egompc.ego_minimize(lambda x: float((x**2).sum()), [-1], [1]); assert r.y_best < 1e-3; print('python:', egompc.version())"
fi
echo "examples: installed, built against the package and by pkg-config, and run"
