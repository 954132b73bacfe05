#!/usr/bin/env bash
# The kernel copies built with -march=x86-64-v3/v4 must share no code with the rest of the
# library (engine/gp/kernels.hpp): they use no library templates (no Eigen, no standard
# containers), so the only weak or global symbols they may define are their tables.
# Usage: check_kernel_symbols.sh libegompc_engine.a
set -euo pipefail
lib=$1
members=$(ar t "$lib" | grep -E '^kernels_v[34]\.cpp\.o$' || true)
[ -z "$members" ] && { echo "no x86-64-v3/v4 kernel copies in $lib (not an x86-64 build): nothing to check"; exit 0; }
bad=$(nm -C --defined-only -A "$lib" 2>/dev/null | grep -E 'kernels_v[34]\.cpp\.o:' \
      | awk '$2 ~ /^[TWVDRBu]$/' | grep -v -E 'kernels::v[34]::table|DW\.ref\.__gxx_personality_v0|__odr_asan' || true)
if [ -n "$bad" ]; then
  echo "kernel copies define symbols that other files could share:"; echo "$bad"; exit 1
fi
echo "kernel copies: $(echo $members | wc -w) objects, no shared symbols"
