#!/usr/bin/env python3
"""Fuzzes the readers of the comparison study's files through the real command: mutated tuning
documents (`egompc tune --summary FILE`, `egompc tune --merge FILE --out ...` and
`egompc bench quality --tuned FILE`) and mutated rows (`egompc bench quality --from FILE`), from
a seed. Each run must either succeed (exit 0) or refuse the input with exit 2 and one line
`egompc: error: ...` on stderr; anything else (exit 1, a crash, a signal, a message of several
lines) is a failure, printed with the input that caused it.

    python3 scripts/fuzz_study_files.py BUILD_DIR [--cases 300] [--seed 1]
"""
import argparse
import copy
import json
import os
import random
import subprocess
import sys
import tempfile

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
ODD = [None, True, -1, 0, 2.5, 1e308, -0.0, "", "x" * 300, "a\x1b[2Jb\nc", [], {}, [1, 2], {"a": 1}, 2 ** 63, -(2 ** 63)]


def mutate_value(v, r):
    """One change somewhere inside v: a value replaced, a key or element dropped or added."""
    if isinstance(v, dict) and v and r.random() < 0.8:
        k = r.choice(sorted(v))
        choice = r.random()
        if choice < 0.2:
            del v[k]
        elif choice < 0.3:
            v[k + "_typo"] = r.choice(ODD)
        elif choice < 0.6 and isinstance(v[k], (dict, list)):
            v[k] = mutate_value(v[k], r)
        else:
            v[k] = r.choice(ODD)
        return v
    if isinstance(v, list) and v and r.random() < 0.8:
        i = r.randrange(len(v))
        choice = r.random()
        if choice < 0.2:
            del v[i]
        elif choice < 0.3:
            v.append(copy.deepcopy(v[i]))
        elif choice < 0.7 and isinstance(v[i], (dict, list)):
            v[i] = mutate_value(v[i], r)
        else:
            v[i] = r.choice(ODD)
        return v
    return r.choice(ODD)


def mutate_text(text, r):
    """Bytes: a cut, a stray token, a flipped character."""
    if not text:
        return "{"
    at = r.randrange(len(text))
    choice = r.random()
    if choice < 0.4:
        return text[:at]
    if choice < 0.7:
        return text[:at] + r.choice(["{", "]", ",", "\"", "NaN", "1e999", "\x00", "\xff"]) + text[at:]
    return text[:at] + chr(r.randrange(32, 127)) + text[at + 1:]


def run(binary, args):
    p = subprocess.run([binary] + args, capture_output=True, timeout=120)
    return p.returncode, p.stderr.decode("utf-8", "replace")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--cases", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    binary = os.path.join(a.build, "app", "egompc")
    r = random.Random(a.seed)
    tuning = json.load(open(os.path.join(SOURCE, "assets", "study", "tuning.json")))
    # A small tuning document and a small set of rows, so that each case is quick: fig8's entries at
    # B for three solvers, renamed to table1_1x500 (d = 1: its reference MPC takes a blink).
    tuning["entries"] = [dict(e, scene="table1_1x500") for e in tuning["entries"]
                         if e["scene"] == "fig8" and e["budget_factor"] == 1 and e["solver"] in ("mppi", "cem", "gradient")]
    tuning["pooled"] = tuning["pooled"][:2]
    rows = [x for x in json.load(open(os.path.join(SOURCE, "assets", "study", "rows.json"))) if x["scene"] in ("fig8", "zone_channel")
            and x["budget_factor"] == 1][:24]
    failures = 0
    with tempfile.TemporaryDirectory(prefix="egompc_fuzz_study.") as d:
        f = os.path.join(d, "input.json")
        for case in range(a.cases):
            kind = r.choice(["summary", "merge", "tuned", "from"])
            doc = copy.deepcopy(rows if kind == "from" else tuning)
            text = json.dumps(mutate_value(doc, r)) if r.random() < 0.7 else mutate_text(json.dumps(doc), r)
            with open(f, "w", encoding="utf-8", errors="surrogateescape") as out:
                out.write(text)
            if kind == "summary":
                args = ["tune", "--summary", f]
            elif kind == "merge":
                args = ["tune", "--merge", f, "--out", os.path.join(d, "merged.json")]
            elif kind == "tuned":
                # The first seed keeps clear of any tuning seeds; one seed and one step keep it quick.
                args = ["bench", "quality", "--scenes", os.path.join(SOURCE, "scenes"), "--only", "table1_1x500", "--solvers", "cem",
                        "--warm", "yes", "--seeds", "1", "--first-seed", "1", "--tuned", f, "--yardstick-horizon", "1",
                        "--yardstick-evaluations", "0", "--json"]
            else:
                args = ["bench", "quality", "--from", f, "--markdown"]
            code, err = run(binary, args)
            lines = [l for l in err.splitlines() if l.strip()]
            ok = code == 0 or (code == 2 and len(lines) == 1 and lines[0].startswith("egompc: error: "))
            if not ok:
                failures += 1
                print("FAIL case %d (%s): exit %d, stderr %r\ninput: %r" % (case, kind, code, err[:500], text[:400]))
    print("fuzz_study_files: %d cases, %d failures" % (a.cases, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
