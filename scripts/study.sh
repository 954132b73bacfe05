#!/usr/bin/env bash
# The solver comparison of docs/comparison.md, regenerated from nothing: for each scene, every
# solver tuned on the tuning seeds (egompc tune), then flown on the evaluation seeds with its
# tuned options against the scene's yardstick (egompc bench quality --tuned), scenes side by
# side on JOBS cores; then the scenes' documents joined into OUT:
#   OUT/tuning.json      every solver's chosen options per scene and budget (egompc tune --merge)
#   OUT/rows.json        bench quality's rows, the scenes in the order below
#   OUT/yardsticks.json  each scene's yardstick and its whole control sequence
# Each scene's commands are exactly these (a scene's results do not depend on the others'):
#   egompc tune --only SCENE --solvers $SOLVERS --budgets $BUDGETS --warm yes --out T
#   egompc bench quality --only SCENE --solvers $SOLVERS --budgets $BUDGETS --warm yes --seeds 20 \
#       --tuned T --evaluation-ms $EVAL_MS --yardsticks Y --json > R
# With TUNING (a tuning.json this script wrote before, by the same build's tune), the tuning is
# read from it instead of made again: the evaluation alone is re-run.
#   bash scripts/study.sh OUT [JOBS] [EGOMPC] [TUNING]
set -euo pipefail
out=${1:?usage: bash scripts/study.sh OUT [JOBS] [EGOMPC] [TUNING]}
jobs=${2:-$(nproc)}
egompc=${3:-$(cd "$(dirname "$0")/.." && pwd)/build/release/app/egompc}
reuse=${4:-}
[ -z "$reuse" ] || reuse=$(cd "$(dirname "$reuse")" && pwd)/$(basename "$reuse")
src=$(cd "$(dirname "$0")/.." && pwd)
SCENES=(teach_variable_speed zone_far_goal fig8 zone_wall_gap zone_disk_on_line zone_slalom zone_channel zone_notch smooth_open)
ORDER=(fig8 zone_wall_gap zone_disk_on_line zone_slalom zone_channel zone_notch zone_far_goal smooth_open teach_variable_speed)
SOLVERS=ego-paper,ego-ml,random,mppi,cem,gradient,subplex,bobyqa
BUDGETS=0.25,0.5,1,2
EVAL_MS=0,0.001,0.01,0.1,1,10,100
mkdir -p "$out"
work=$(mktemp -d "$out/.tmp.study.XXXXXX")
trap 'rm -rf "$work"' EXIT
export egompc src work reuse SOLVERS BUDGETS EVAL_MS
one_scene() {
  local s=$1 tuning=$work/$1.tuning.json
  if [ -n "$reuse" ]; then
    tuning=$reuse
  else
    "$egompc" tune --scenes "$src/scenes" --only "$s" --solvers "$SOLVERS" --budgets "$BUDGETS" --warm yes \
      --out "$tuning" > "$work/$s.tune.log" 2>&1
  fi
  "$egompc" bench quality --scenes "$src/scenes" --only "$s" --solvers "$SOLVERS" --budgets "$BUDGETS" --warm yes \
    --seeds 20 --tuned "$tuning" --evaluation-ms "$EVAL_MS" --yardsticks "$work/$s.yardstick.json" \
    --json > "$work/$s.rows.json" 2> "$work/$s.quality.log" || { cat "$work/$s.quality.log" >&2; exit 1; }
  echo "study: $s done"
}
export -f one_scene
printf '%s\n' "${SCENES[@]}" | xargs -P "$jobs" -I{} bash -c 'one_scene "$@"' _ {}
if [ -z "$reuse" ]; then
  tunings=()
  for s in "${ORDER[@]}"; do tunings+=("$work/$s.tuning.json"); done
  "$egompc" tune --merge "$(IFS=,; echo "${tunings[*]}")" --out "$out/tuning.json"
elif [ "$reuse" != "$(cd "$out" && pwd)/tuning.json" ]; then
  cp "$reuse" "$out/tuning.json"
fi
/usr/bin/python3 - "$work" "$out" "${ORDER[@]}" <<'PY'
import json, os, sys
work, out, scenes = sys.argv[1], sys.argv[2], sys.argv[3:]
rows, yard = [], []
for s in scenes:
    rows += json.load(open(os.path.join(work, s + ".rows.json")))
    yard += json.load(open(os.path.join(work, s + ".yardstick.json")))["scenes"]
# A row (a scene's yardstick) a line: a diff shows which changed.
texts = {"rows.json": "[\n" + ",\n".join(json.dumps(r, sort_keys=True) for r in rows) + "\n]\n",
         "yardsticks.json": '{"format": "egompc yardsticks 1", "scenes": [\n' +
                            ",\n".join(json.dumps(y, sort_keys=True) for y in yard) + "\n]}\n"}
for name, text in texts.items():
    tmp = os.path.join(work, name)
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, os.path.join(out, name))
PY
echo "study: wrote $out/tuning.json, $out/rows.json and $out/yardsticks.json"
