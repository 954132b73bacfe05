#!/usr/bin/env python3
"""Whether two sweeps' results.csv hold the same results, wall-clock columns aside.

    python3 scripts/sweep_results_equal.py A/results.csv B/results.csv

The wall-clock columns (times per step, a run's wall time) are the only ones that differ between
two runs of one sweep on one build; every other cell must match exactly, row by row.
"""
import csv
import sys

WALL_CLOCK = {"step_ms_median", "step_ms_max", "modelled_step_ms_median", "wall_s"}


def rows(path):
    with open(path, newline="") as f:
        table = list(csv.DictReader(f))
    if not table:
        sys.exit(f"{path}: no rows")
    return [{k: v for k, v in r.items() if k not in WALL_CLOCK} for r in table]


a, b = rows(sys.argv[1]), rows(sys.argv[2])
if len(a) != len(b):
    sys.exit(f"{len(a)} rows in {sys.argv[1]}, {len(b)} in {sys.argv[2]}")
for i, (x, y) in enumerate(zip(a, b)):
    if x != y:
        diff = {k: (x.get(k), y.get(k)) for k in set(x) | set(y) if x.get(k) != y.get(k)}
        sys.exit(f"row {i + 1} differs: {diff}")
print(f"the same {len(a)} results, wall-clock columns aside")
