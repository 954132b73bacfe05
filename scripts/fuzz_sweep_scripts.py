#!/usr/bin/env python3
"""Fuzzes the sweep scripts' file names: scripts/sweep_parallel.sh run on a two-run sweep whose
spec and output folder have random hostile names (spaces, quotes, '$(...)', backquotes, ';', '&',
'|', globs, '%', newlines, a leading '-'), from a seed. Each name must reach egompc as one
argument: the folder of exactly that name holds the merged results, and no command hidden in a
name has run (each would create a file named PWNED in the working folder).

    python3 scripts/fuzz_sweep_scripts.py BUILD_DIR [--names 8] [--seed 1]
"""
import argparse
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
PIECES = [" ", "'", '"', "$(touch PWNED)", "`touch PWNED`", "; touch PWNED", "&& touch PWNED", "| touch PWNED",
          "*", "?", "[a]", "{a,b}", "\\", "%", "%a", "#", "~", "!", "\t", "\n", "$HOME", "${IFS}", ">PWNED", "<x",
          "--help", "-x", "é", "..", "a"]


def hostile_name(r):
    name = "".join(r.choice(PIECES) for _ in range(r.randint(1, 5)))
    name = name.replace("/", "_")
    if r.random() < 0.4:
        name = "-" + name  # a leading dash: no flag of egompc's
    return name.strip("/") or "x"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--names", type=int, default=8)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    egompc = os.path.join(os.path.abspath(a.build), "app", "egompc")
    r = random.Random(a.seed)
    spec = json.load(open(os.path.join(SOURCE, "tests", "data", "sweeps", "tiny.json")))
    spec["scenes"] = [os.path.join(SOURCE, "scenes", "fig8.json")]
    work = tempfile.mkdtemp(prefix="egompc_fuzz_scripts_")
    passed = failed = 0
    try:
        for k in range(a.names):
            cwd = os.path.join(work, f"cwd{k}")
            os.mkdir(cwd)
            spec_name, out_name = hostile_name(r) + ".json", hostile_name(r)
            if out_name in (".", ".."):
                out_name += "x"
            with open(os.path.join(cwd, spec_name), "w") as f:
                json.dump(spec, f)
            p = subprocess.run(["bash", os.path.join(SOURCE, "scripts", "sweep_parallel.sh"), spec_name, out_name, "2", "2"],
                               cwd=cwd, capture_output=True, text=True, timeout=300, env=dict(os.environ, EGOMPC=egompc))
            problems = []
            if p.returncode != 0:
                problems.append(f"exit {p.returncode}: {p.stderr[-400:]}")
            if not os.path.isfile(os.path.join(cwd, out_name, "results.csv")):
                problems.append("no results.csv in the folder of that name")
            pwned = [f for f in os.listdir(cwd) if "PWNED" in f and f not in (spec_name, out_name)]
            if pwned or os.path.exists("PWNED"):
                problems.append(f"a command in the name ran: {pwned}")
            stray = sorted(set(os.listdir(cwd)) - {spec_name, out_name})
            if stray:
                problems.append(f"stray files {stray}")
            if problems:
                failed += 1
                print(f"FAIL name {k}: spec {spec_name!r}, out {out_name!r}: " + "; ".join(problems))
            else:
                passed += 1
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
