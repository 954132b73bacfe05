#!/usr/bin/env bash
# Set up a fresh Debian 12 machine (as root), build egompc in Release, then run either the
# main job on the default scene (`run`) or every test (`test`: a sanitizer smoke run of the
# engine's tests and the fuzzer, then the whole suite through CTest).
#   bash scripts/setup.sh run     # install what is missing, build, run the main job
#   bash scripts/setup.sh test    # install what is missing, build, run every test
# Idempotent: packages already installed are skipped, and the build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-}
case "$mode" in
  run | test) ;;
  *) echo "usage: bash scripts/setup.sh run|test" >&2; exit 2 ;;
esac

# Everything the build, the tests and the main job need, all from Debian 12.
packages=(g++ cmake ninja-build pkg-config
          libeigen3-dev nlohmann-json3-dev libnlopt-dev libgtest-dev libgmock-dev libbenchmark-dev
          libimgui-dev libstb-dev libgl-dev libosmesa6-dev libegl-dev libgl1-mesa-dri libglfw3-dev libcairo2-dev libpng-dev fonts-dejavu-core ffmpeg
          pybind11-dev python3-dev python3-numpy python3-matplotlib)

# The tests also open the interactive window under a virtual X server, and shard sweeps under GNU
# parallel and on a single-node Slurm cluster they start by hand.
# `pip install .` is tested with Debian's pip, setuptools and wheel, the notebook tutorial with
# Jupyter's nbconvert and the Python kernel.
[ "$mode" = test ] && packages+=(xvfb xauth xdotool python3-pytest parallel slurmctld slurmd slurm-client munge
                                 python3-pip python3-setuptools python3-wheel jupyter-nbconvert python3-ipykernel python3-nbformat)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: these packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} packages already installed"
fi

jobs=$(nproc)
cmake --preset release
cmake --build --preset release -j "$jobs"

if [ "$mode" = run ]; then
  # The default scene: guidance to the goal around a forbidden zone (paper Fig. 8).
  ./build/release/app/egompc run scenes/fig8.json --out out/fig8
else
  # Sanitizer smoke run first (AddressSanitizer + UBSan): the engine's tests and the readers'
  # fuzzer; then the whole suite in Release, whose CTest summary closes the run.
  cmake --preset asan > /dev/null
  cmake --build --preset asan -j "$jobs" --target egompc_engine_tests egompc_fuzz
  export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # The engine's tests in two halves side by side, a filter each: the closed loops of
  # Simulate.* but one, and the rest with that one (GoogleTest's own sharding dealt the heavy
  # loops mostly to one shard: 135 s and 279 s). Each half's summary is printed, and a failure
  # in either fails the run. Three closed-loop tests are left to the Release suite: they fly the
  # reference solver (tens of thousands of evaluations a step) through the same model, cost and
  # zone code that lighter tests run here, and took 344 s of the sanitized run's 765 s of CPU
  # (measured with only the kernels at -O2).
  asan_skip='Simulate.TheMyopicUTrapCatchesTheReference*:Simulate.TheTurningRadiusRuleLetsNearOptimalPlans*'
  asan_skip+=':Simulate.EveryFig2ConfigurationReachesTheGoal'
  moved='Simulate.WithTheGeodesicDistanceEgoGoesRoundTheUTrap*'
  first=$(./build/asan/tests/egompc_engine_tests --gtest_list_tests --gtest_filter="Simulate.*-$asan_skip:$moved" |
    awk '/^[^ ]/ { suite = $1 } /^  / { printf "%s%s%s", sep, suite, $1; sep = ":" }')
  halves=("$first" "-$first:$asan_skip")
  half_fail=0
  for i in 0 1; do
    ./build/asan/tests/egompc_engine_tests --gtest_brief=1 --gtest_filter="${halves[i]}" \
      > "build/asan/engine_tests.half$i.log" 2>&1 &
    half_pids[i]=$!
  done
  for i in 0 1; do
    wait "${half_pids[i]}" || half_fail=1
    echo "asan engine tests, half $((i + 1)) of 2:"
    cat "build/asan/engine_tests.half$i.log"
  done
  [ "$half_fail" = 0 ] || { echo "setup: the sanitizer run of the engine's tests failed" >&2; exit 1; }
  ./build/asan/tests/egompc_fuzz --iterations 5000 --seed "${EGOMPC_FUZZ_SEED:-1}" --save build/asan \
    scenes/*.json scenes/sweeps/*.json tests/data/traces/*.json tests/data/traces/*.jsonl tests/fuzz/corpus/*.json
  unset LSAN_OPTIONS UBSAN_OPTIONS
  ctest --preset release -j "$jobs"
fi
