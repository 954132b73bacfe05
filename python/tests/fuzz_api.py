"""A fuzzer of the Python module: every public function and method called with mutated arguments,
models, costs and options, in child interpreters, so that a crash (a segfault, an abort, an
interpreter that never returns) is caught and reported with the case that caused it.

    python3 python/tests/fuzz_api.py --cases 400 --seed 1 [--scenes DIR] [--timeout 60]

A case passes when the call returns, or raises egompc.InputError (bad input, named), TypeError
(pybind11's: no signature takes those argument types) or Boom, the exception the fuzzer's own
callbacks raise, unchanged. Anything else (another exception, a dead or hung child) is a failure,
printed with its seed so that `--only K` replays it alone. Exit 0 when every case passed.
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", ".."))


class Boom(Exception):
    """Raised by the fuzzer's own callbacks: it must reach the caller as it is."""


# ------------------------------------------------------------------ hostile values

def hostile_number(r):
    return r.choice([0, -1, 1, 2, 3, 1e-308, -1e308, 1e308, float("nan"), float("inf"), -float("inf"),
                     2 ** 63, 2 ** 80, -(2 ** 70), 0.5, 1e9, 31, 32, 33, 1000, True, None, "7", [1], {}])


def hostile_vector(r, n):
    kind = r.randrange(9)
    if kind == 0:
        return [r.uniform(-2, 2) for _ in range(n)]
    if kind == 1:
        return [0.0] * r.choice([0, 1, n - 1 if n > 1 else 2, n + 1, 33, 40, 400, 5000])
    if kind == 2:
        return [hostile_number(r) for _ in range(n)]
    if kind == 3:
        import numpy as np
        return np.zeros((n, 2)) if r.random() < 0.5 else np.array([[1.0]])
    if kind == 4:
        import numpy as np
        return np.arange(n, dtype=r.choice(["int8", "float32", "complex128", "bool"]))
    if kind == 5:
        return "a" * n
    if kind == 6:
        a = []
        a.append(a)
        return a
    if kind == 7:
        return None
    return [[0.0] * n]


def nested(r, depth):
    v = []
    cur = v
    for _ in range(depth):
        n = [] if r.random() < 0.5 else {}
        if isinstance(cur, list):
            cur.append(n)
        else:
            cur["k"] = n
        cur = n
    return v


def hostile_value(r):
    kind = r.randrange(8)
    if kind == 0:
        return hostile_number(r)
    if kind == 1:
        return hostile_vector(r, r.randrange(1, 5))
    if kind == 2:
        return nested(r, r.choice([3, 300, 5000]))
    if kind == 3:
        d = {}
        d["self"] = d
        return d
    if kind == 4:
        return {r.choice(["iterations", "initial_points", "type", "mode", "ars", "kriging", "x"]): hostile_number(r)}
    if kind == 5:
        return "\x1b[31m\n" * r.randrange(3)
    if kind == 6:
        return object()
    return {1: 2}


# A few valid option sets to mutate: small budgets, so that a valid case stays fast.
EGO_OPTIONS = [{"initial_points": 6, "iterations": 2}, {"iterations": 1, "ars": {"evaluations": 50}},
               {"initial_points": 5, "iterations": 3, "kriging": {"length_scale_mode": "ml"}}]


def mutate_dict(r, d):
    d = json.loads(json.dumps(d))
    for _ in range(r.randrange(1, 3)):
        target = d
        keys = list(d.keys())
        if keys and r.random() < 0.7:
            k = r.choice(keys)
            if isinstance(target[k], dict) and r.random() < 0.5:
                target = target[k]
                k = r.choice(list(target.keys())) if target else "x"
            target[k] = hostile_value(r)
        else:
            d[r.choice(["horizn", "ego", "zz", "solver", "stop"])] = hostile_value(r)
    return d


# ------------------------------------------------------------------ callbacks with wrong answers

def wrong_answer(r, n):
    """A callback's return: right most of the time, then something wrong."""
    kind = r.randrange(10)
    if kind < 5:
        return lambda: [0.1] * n
    options = [lambda: [0.0] * (n + 1), lambda: [0.0] * 40, lambda: [], lambda: "abc", lambda: None,
               lambda: float("nan"), lambda: [float("nan")] * n, lambda: {"a": 1}, lambda: [[0.0] * n],
               lambda: (_ for _ in ()).throw(Boom("from the model"))]
    bad = r.choice(options)
    after = r.choice([0, 1, 5, 50])
    calls = [0]

    def f():
        calls[0] += 1
        return bad() if calls[0] > after else [0.1] * n

    return f


class FuzzModel:
    def __init__(self, r):
        self.n = r.choice([2, 3, 4, 4, 4, 33, 1000])
        self.m = r.choice([1, 1, 2, 33])
        self.answer = wrong_answer(r, self.n)
        self.names = r.choice([None, None, None, [1] * self.n, ["a"], "abc", [("x", "m", "extra")] * self.n])
        self.planar_value = r.choice([(0, 1, -1), (0, 1, -1), (0, 0, -1), (5, 9, 2), (0, 1), "xy", None])
        if r.random() < 0.3:
            self.step = lambda x, u, dt: self.answer()

    def name(self):
        return "fuzz_model"

    def states(self):
        return self.names if self.names is not None else [f"s{i}" for i in range(self.n)]

    def controls(self):
        return [f"u{i}" for i in range(self.m)]

    def planar(self):
        return self.planar_value

    def derivative(self, x, u):
        return self.answer()


class FuzzCost:
    def __init__(self, r):
        self.terms = r.choice([["a"], ["a", "b"], [], "ab", [1, 2], ["t"] * 100])
        k = len(self.terms) if isinstance(self.terms, list) else 1
        self.answer = wrong_answer(r, max(k, 1))

    def name(self):
        return "fuzz_cost"

    def term_names(self):
        return self.terms

    def evaluate(self, p):
        return self.answer()


def objective(r):
    answer = wrong_answer(r, 1)

    def f(x):
        v = answer()
        return v[0] if isinstance(v, list) and len(v) == 1 else v

    return f


# ------------------------------------------------------------------ the cases

def case(r, egompc, scenes, tmp):
    """One call of one public name with mutated arguments."""
    what = r.randrange(12)
    d = r.choice([1, 2, 3])
    lo, hi = [-1.0] * d, [1.0] * d
    if r.random() < 0.3:
        lo = hostile_vector(r, d)
    if r.random() < 0.3:
        hi = hostile_vector(r, d)
    opts = r.choice(EGO_OPTIONS) if r.random() < 0.6 else mutate_dict(r, r.choice(EGO_OPTIONS))
    if what == 0:
        return lambda: egompc.ego_minimize(objective(r), lo, hi, options=opts, seed=r.choice([0, 1, 2 ** 63]),
                                           mode=r.choice(["paper", "ml", "nope"]))
    if what == 1:
        def batched(X):
            v = objective(r)(X[0])
            return [v] * (len(X) + r.choice([0, 0, 1, -1]))
        return lambda: egompc.ego_minimize(batched, lo, hi, options=opts, batched=True)
    if what == 2:
        import numpy as np
        n = r.choice([1, 2, 5, 12])
        X = np.random.default_rng(r.randrange(100)).uniform(-1, 1, (n, d))
        y = (X ** 2).sum(axis=1)
        if r.random() < 0.3:
            y = hostile_vector(r, n)
        if r.random() < 0.2:
            X = hostile_vector(r, n)
        kw = {}
        if r.random() < 0.3:
            kw["options"] = mutate_dict(r, {"length_scale_mode": "ml", "nugget": 1e-6})
        if r.random() < 0.3:
            kw["length_scales"] = hostile_vector(r, d)

        def call():
            m = egompc.fit_kriging(X, y, lo, hi, **kw)
            q = np.zeros((r.choice([0, 1, 7]), r.choice([d, d + 1])))
            m.predict(q)
            m.expected_improvement(q, y_min=r.choice([None, 0.0, float("nan")]))
        return call
    if what == 3:
        return lambda: egompc.scene_from_dict(mutate_dict(r, egompc.load_scene(os.path.join(scenes, "fig8.json")).to_dict()))
    if what == 4:
        name = r.choice(["fig8.json", "nope.json", "/dev/zero", tmp, os.path.join(tmp, "fifo"), "\x00bad"])
        return lambda: egompc.load_scene(name if name.startswith("/") or "\x00" in name else os.path.join(scenes, name))
    if what == 5:
        scene = egompc.load_scene(os.path.join(scenes, "fig8.json"))
        solver = {"type": "random"} if r.random() < 0.5 else mutate_dict(r, {"type": "mppi", "mppi": {"samples": 8}})
        return lambda: egompc.run(scene, seed=r.choice([None, 1, 2 ** 70]), solver=solver)
    if what in (6, 7):
        model = FuzzModel(r) if r.random() < 0.8 else r.choice(["unicycle", "nope", 3])
        cost = FuzzCost(r) if r.random() < 0.5 else None
        n = model.n if isinstance(model, FuzzModel) else 3
        m = model.m if isinstance(model, FuzzModel) else 1
        start = [0.0] * n if r.random() < 0.7 else hostile_vector(r, n)
        lower, upper = [-1.0] * m, [1.0] * m
        if r.random() < 0.2:
            lower = hostile_vector(r, m)
        zones = None if r.random() < 0.7 else [r.choice([{"type": "disk", "center": [8, 8], "radius": 1},
                                                           hostile_value(r)])]
        return lambda: egompc.simulate(model, cost, lower=lower, upper=upper, start=start, h=r.choice([1, 2, 0, 99]),
                                       delta=r.choice([0.5, 0.0, -1.0, float("nan")]), goal=r.choice([[15, 25], None, [1]]),
                                       zones=zones, max_steps=r.choice([2, 3]), solver={"type": "random"})
    if what in (8, 9, 10):
        t = egompc.load_trace(os.path.join(SOURCE, "tests", "data", "traces", "fig8_two_steps_v3.jsonl"))
        step = r.choice([0, 1, 2, -1, 999, 2 ** 40])
        if what == 8:
            return lambda: t.slice(step=step, iteration=r.choice([-1, 0, 99]), dims=r.choice([(0, 1), (1, 0), (0, 0), (5, 9)]),
                                   resolution=r.choice([2, 16, 1, 0, 30000]), zoom=r.random() < 0.5)
        if what == 9:
            return lambda: t.model_at(step, r.choice([-1, 0, 99]))
        target = r.choice([os.path.join(tmp, "f.png"), os.path.join(tmp, "fifo"), os.path.join(tmp, "dev"), tmp,
                           os.path.join(tmp, "no", "f.png")])
        layout = r.choice(["dashboard", "map", "nope", os.path.join(tmp, "fifo")])
        size = r.choice([(320, 240), (63, 64), (9000, 64)])
        return lambda: t.render_png(target, step=step, layout=layout, width=size[0], height=size[1], resolution=r.choice([8, 0, 600]))
    t = egompc.load_trace(os.path.join(SOURCE, "tests", "data", "traces", "fig8_two_steps_v3.jsonl"))
    target = r.choice([os.path.join(tmp, "t.jsonl"), os.path.join(tmp, "fifo"), os.path.join(tmp, "dev"), tmp])
    return lambda: (t.save(target), egompc.load_trace(target))


def worker(first, count, seed, scenes):
    """Runs cases first..first+count-1, printing each one's index before it starts."""
    import tempfile
    import stat
    import egompc
    tmp = tempfile.mkdtemp(prefix="egompc_fuzz_api_")
    os.mkfifo(os.path.join(tmp, "fifo"))
    try:
        os.mknod(os.path.join(tmp, "dev"), 0o666 | stat.S_IFCHR, os.makedev(1, 7))  # our own /dev/full twin
    except PermissionError:
        pass
    for k in range(first, first + count):
        print(f"case {k}", flush=True)
        r = random.Random(seed * 1_000_003 + k)
        try:
            case(r, egompc, scenes, tmp)()
            print("outcome returned", flush=True)
        except (egompc.InputError, TypeError, Boom) as e:
            print(f"outcome {type(e).__name__}", flush=True)
        except Exception as e:  # noqa: BLE001: anything else is what the fuzzer looks for
            import traceback
            where = [f"{os.path.basename(fr.filename)}:{fr.lineno}" for fr in traceback.extract_tb(e.__traceback__)]
            print(f"FAIL case {k}: {type(e).__name__}: {str(e)[:300]} (at {where[-1] if where else '?'})", flush=True)
        for name in ("fifo", "dev"):
            p = os.path.join(tmp, name)
            if os.path.exists(p) and stat.S_ISREG(os.stat(p).st_mode):
                print(f"FAIL case {k}: {p} became a regular file", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--batch", type=int, default=50, help="cases per child interpreter")
    ap.add_argument("--timeout", type=float, default=120, help="seconds a batch may take")
    ap.add_argument("--only", type=int, default=None, help="replay this one case")
    ap.add_argument("--scenes", default=os.path.join(SOURCE, "scenes"))
    ap.add_argument("--worker", nargs=2, type=int, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker:
        worker(a.worker[0], a.worker[1], a.seed, a.scenes)
        return 0
    batches = [(a.only, 1)] if a.only is not None else [(f, min(a.batch, a.cases - f)) for f in range(0, a.cases, a.batch)]
    failures = []
    outcomes = {}
    for first, count in batches:
        while count > 0:
            cmd = [sys.executable, os.path.abspath(__file__), "--seed", str(a.seed), "--scenes", a.scenes,
                   "--worker", str(first), str(count)]
            try:
                p = subprocess.run(cmd, capture_output=True, text=True, timeout=a.timeout)
                out, died = p.stdout, p.returncode != 0
                why = f"exit {p.returncode}" if p.returncode >= 0 else f"signal {-p.returncode}"
            except subprocess.TimeoutExpired as e:
                out, died, why = (e.stdout or b"").decode() if isinstance(e.stdout, bytes) else (e.stdout or ""), True, \
                    f"no answer in {a.timeout:g} s"
            failures += [l for l in out.splitlines() if l.startswith("FAIL")]
            for l in out.splitlines():
                if l.startswith("outcome "):
                    outcomes[l.split()[1]] = outcomes.get(l.split()[1], 0) + 1
            started = [int(l.split()[1]) for l in out.splitlines() if l.startswith("case ")]
            if not died:
                break
            last = started[-1] if started else first
            failures.append(f"FAIL case {last}: the interpreter died ({why}): {p.stderr[-500:] if not why.startswith('no') else ''}")
            count -= last + 1 - first  # go on after the case that killed it
            first = last + 1
    total = 1 if a.only is not None else a.cases
    for f in failures:
        print(f)
    print("outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items())))
    print(f"{total - len(failures)} passed, {len(failures)} failed")
    if failures:
        print(f"replay one: python3 {os.path.relpath(__file__)} --seed {a.seed} --only K")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
