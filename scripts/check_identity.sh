#!/usr/bin/env bash
# The same trace, bit for bit, on every x86-64 machine: build the source a second time with
# -march=native (the widest instruction set of this CPU, for every file), then run three
# scenes (paper mode with a zone, ml mode, two inputs) with
#   - the portable build (the kernel copy chosen for this CPU),
#   - the portable build as on an old CPU: the baseline kernels, and the C library's
#     mathematical functions without FMA and AVX (GLIBC_TUNABLES),
#   - the native build,
# and compare the traces (all but their `software` record, which names the build and the kernel
# copy) and the steps.csv files byte for byte but for their step_ms column (the wall time).
#   bash scripts/check_identity.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/egompc_identity.XXXXXX")
trap 'rm -rf "$work"' EXIT
portable="$build/app/egompc"
cmake -S "$src" -B "$work/native" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-march=native \
  -DEGOMPC_BUILD_PYTHON=OFF -DEGOMPC_BUILD_TESTS=OFF > "$work/configure.log"
cmake --build "$work/native" -j "$(nproc)" --target egompc > "$work/build.log" || { cat "$work/build.log"; exit 1; }
native="$work/native/app/egompc"
old_cpu=(env EGOMPC_KERNELS=baseline GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX512F,-AVX2,-FMA,-AVX)

without_time() { awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "step_ms") c = i } { $c = ""; print }' OFS=, "$1"; }
compare() {  # compare DIR_A DIR_B
  cmp <(without_time "$1/steps.csv") <(without_time "$2/steps.csv")
  /usr/bin/python3 - "$1/trace.jsonl" "$2/trace.jsonl" <<'PY'
import json, sys
def load(path):
    text = open(path).read()
    try:
        docs = [json.loads(text)]
    except json.JSONDecodeError:
        docs = [json.loads(line) for line in text.splitlines() if line.strip()]
    for d in docs:
        d.pop("software", None)
    return docs
a, b = load(sys.argv[1]), load(sys.argv[2])
if a != b:
    sys.exit("traces differ: %s and %s" % (sys.argv[1], sys.argv[2]))
PY
}


for case in "fig8:$src/scenes/fig8.json:" "ml:$src/scenes/table1_3x500.json:--solver ego-ml" \
            "two_inputs:$src/scenes/teach_variable_speed.json:"; do
  IFS=: read -r name scene flags <<< "$case"
  # shellcheck disable=SC2086
  "$portable" run "$scene" $flags --out "$work/$name.portable" > /dev/null
  # shellcheck disable=SC2086
  "${old_cpu[@]}" "$portable" run "$scene" $flags --out "$work/$name.old_cpu" > /dev/null
  # shellcheck disable=SC2086
  "$native" run "$scene" $flags --out "$work/$name.native" > /dev/null
  compare "$work/$name.portable" "$work/$name.old_cpu"
  compare "$work/$name.portable" "$work/$name.native"
  steps=$(($(wc -l < "$work/$name.portable/steps.csv") - 1))
  echo "$name: $steps steps, the same trace from the portable build, as on an old CPU, and from -march=native"
done
