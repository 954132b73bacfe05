"""Bad input through the Python API ends in a Python exception naming what was wrong, never in a
crash: each case of the hardening audit runs in a child interpreter, so that a segfault or an abort
fails its test instead of ending the test run."""
import os
import stat
import subprocess
import sys
import textwrap

import pytest

import egompc

HERE = os.path.dirname(os.path.abspath(__file__))

# Shared by the child scripts: a 4-state model whose derivative (or step) returns what `ret` says.
PRELUDE = textwrap.dedent(
    """
    import egompc
    class M:
        def __init__(s, n, ret, names=None):
            s.n, s.ret, s.names = n, ret, names or [f"x{i}" for i in range(n)]
        def name(s): return "m"
        def states(s): return s.names
        def controls(s): return ["u"]
        def planar(s): return (0, 1, -1)
        def derivative(s, x, u): return s.ret(x, u)
    class D(M):
        def step(s, x, u, dt): return s.ret(x, u)
    def sim(model, **kw):
        args = dict(lower=[-1], upper=[1], start=[2, 3, 0, 0], goal=[15, 25], max_steps=3)
        args.update(kw)
        return egompc.simulate(model, None, **args)
    """
)

# (name, code raising the error, exception type, text the message must hold)
CASES = [
    ("start of 400 for the unicycle",
     "egompc.simulate('unicycle', None, lower=[-1], upper=[1], start=[0.0]*400, goal=[15, 25], max_steps=3)",
     "InputError", "start: expected 3 state values for model \"unicycle\", got 400"),
    ("start of 5000", "egompc.simulate('unicycle', None, lower=[-1], upper=[1], start=[0.0]*5000, goal=[15, 25])",
     "InputError", "got 5000"),
    ("start of 40", "egompc.simulate('unicycle', None, lower=[-1], upper=[1], start=[0.0]*40, goal=[15, 25])",
     "InputError", "got 40"),
    ("derivative of 40 for 4 states", "sim(M(4, lambda x, u: [0.0] * 40))",
     "InputError", "model.derivative(): returned 40 values, expected 4"),
    ("derivative of 3 for 4 states", "sim(M(4, lambda x, u: [1.0] * 3))",
     "InputError", "model.derivative(): returned 3 values, expected 4"),
    ("derivative of 1 for 4 states", "sim(M(4, lambda x, u: [1.0]))",
     "InputError", "model.derivative(): returned 1 value, expected 4"),
    ("derivative of a string", "sim(M(4, lambda x, u: 'abc'))",
     "InputError", "model.derivative(): returned a str, expected 4 values"),
    ("derivative of a 2-D array", "import numpy as np; sim(M(4, lambda x, u: np.zeros((2, 2))))",
     "InputError", "returned an array of shape (2, 2)"),
    ("derivative of None", "sim(M(4, lambda x, u: None))", "InputError", "returned a NoneType"),
    ("derivative that raises", "sim(M(4, lambda x, u: 1 / 0))", "ZeroDivisionError", "division by zero"),
    ("derivative that is NaN", "sim(M(4, lambda x, u: [float('nan')] * 4))", "InputError", "non-finite"),
    ("derivative short later in the loop",
     "calls = [0]\n"
     "def f(x, u):\n"
     "    calls[0] += 1\n"
     "    return [0.1] * (4 if calls[0] < 30 else 3)\n"
     "sim(M(4, f), max_steps=50)",
     "InputError", "model.derivative(): returned 3 values, expected 4"),
    ("step of 40 for 4 states", "sim(D(4, lambda x, u: [0.0] * 40))",
     "InputError", "model.step(): returned 40 values, expected 4"),
    ("1000 state names", "sim(M(1000, lambda x, u: [0.0] * 1000), start=[0.0] * 1000)",
     "InputError", "model.states(): must list 1 to 32 components, got 1000"),
    ("state names of numbers", "sim(M(4, lambda x, u: [0.0] * 4, names=[1, 2, 3, 4]))",
     "InputError", "model.states(): expected names or (name, unit) pairs of strings"),
    ("a cyclic options list", "a = []; a.append(a)\n"
     "egompc.ego_minimize(lambda x: float(x @ x), [-1, -1], [1, 1], options={'iterations': a})",
     "InputError", "options.iterations[0]: contains itself"),
    ("a cyclic dict", "d = {}; d['d'] = d\negompc.scene_from_dict(d)", "InputError", "contains itself"),
    ("a list nested 200,000 deep",
     "deep = cur = []\n"
     "for _ in range(200000):\n"
     "    n = []; cur.append(n); cur = n\n"
     "egompc.scene_from_dict({'name': deep})",
     "InputError", "is nested more than 256 levels deep"),
    ("an integer beyond 64 bits", "egompc.scene_from_dict({'seed': 2**80})", "InputError", "fits in 64 bits"),
    ("an objective returning a string", "egompc.ego_minimize(lambda x: 'x', [-1, -1], [1, 1])",
     "InputError", "f: returned a str, expected a number"),
    ("a batched objective of the wrong length",
     "egompc.ego_minimize(lambda X: [0.0] * (len(X) + 1), [-1, -1], [1, 1], batched=True)",
     "InputError", "f (batched): returned"),
    ("a cost returning the wrong count",
     "class C:\n"
     "    def term_names(self): return ['a', 'b']\n"
     "    def evaluate(self, p): return [1.0]\n"
     "egompc.simulate('unicycle', C(), lower=[-1], upper=[1], start=[2, 3, 1], max_steps=2)",
     "InputError", "cost.evaluate(): returned 1 value, expected 2"),
    ("a cost returning a string",
     "class C:\n"
     "    def term_names(self): return ['a']\n"
     "    def evaluate(self, p): return 'oops'\n"
     "egompc.simulate('unicycle', C(), lower=[-1], upper=[1], start=[2, 3, 1], max_steps=2)",
     "InputError", "cost.evaluate(): returned a str"),
    ("a resolution of 30000",
     "t = egompc.run(egompc.load_scene(SCENES + '/fig8.json'), solver={'type': 'random'})\n"
     "t.slice(step=0, resolution=30000)",
     "InputError", "resolution: must be at most 512"),
    ("EGO at d = 1000", "egompc.ego_minimize(lambda x: float(x @ x), [-1] * 1000, [1] * 1000)",
     "InputError", "at most 100 dimensions"),
    ("a box 1e-308 wide", "egompc.ego_minimize(lambda x: float(x @ x), [0], [1e-308])",
     "InputError", "must be at least 1e-100 wide"),
    ("saving over a FIFO",
     "import os, tempfile\n"
     "fifo = os.path.join(tempfile.mkdtemp(), 'trace.jsonl'); os.mkfifo(fifo)\n"
     "t = egompc.run(egompc.load_scene(SCENES + '/fig8.json'), solver={'type': 'random'})\nt.save(fifo)",
     "InputError", "trace.jsonl: is a FIFO"),
    ("loading /dev/zero", "egompc.load_trace('/dev/zero')", "InputError", "/dev/zero: is a device"),
    # Errors in Python's terms: the argument's name and range, a typo's likely key.
    ("a step out of range",
     "t = egompc.run(egompc.load_scene(SCENES + '/fig8.json'), solver={'type': 'random'})\nt.slice(step=999)",
     "InputError", "step: must be in [0, "),
    ("a step out of range in model_at",
     "t = egompc.run(egompc.load_scene(SCENES + '/fig8.json'), solver={'type': 'random'})\nt.model_at(step=-3)",
     "InputError", "step: must be in range("),
    ("a misspelt required key",
     "d = egompc.load_scene(SCENES + '/fig8.json').to_dict(); d['horizn'] = d.pop('horizon')\negompc.scene_from_dict(d)",
     "InputError", "horizon: is required: {\"h\": steps, \"delta\": seconds} (is \"horizn\" a misspelling of it?)"),
]


def run_child(code, scenes):
    script = PRELUDE + f"SCENES = {scenes!r}\n" + "try:\n" + textwrap.indent(code, "    ") + textwrap.dedent(
        """
        except Exception as e:
            print("RAISED", type(e).__name__, str(e))
        else:
            print("NO ERROR")
        """
    )
    return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                          env=dict(os.environ))


@pytest.mark.parametrize("name,code,kind,message", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_an_exception_never_a_crash(name, code, kind, message, scenes):
    r = run_child(code, scenes)
    assert r.returncode == 0, f"the interpreter died (exit {r.returncode}): {r.stderr[-2000:]}"
    out = r.stdout.strip().splitlines()[-1] if r.stdout.strip() else ""
    assert out.startswith("RAISED " + kind), out + r.stderr[-2000:]
    assert message in out, out


def private_device(folder):
    """A character device of our own, the twin of /dev/full, for a test that must not risk the
    machine's /dev (had the check regressed, /dev/full would become a regular file); None when not
    root."""
    path = os.path.join(folder, "full")
    try:
        os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 7))
    except PermissionError:
        return None
    return path


def test_devices_and_fifos_stay_what_they_are(tmp_path, scenes):
    t = egompc.run(egompc.load_scene(os.path.join(scenes, "fig8.json")), solver={"type": "random"})
    dev = private_device(str(tmp_path))
    if dev is not None:
        with pytest.raises(egompc.InputError, match="is a device"):
            t.save(dev)
        with pytest.raises(egompc.InputError, match="is a device"):
            t.render_png(dev, step=0)
        assert stat.S_ISCHR(os.stat(dev).st_mode), "still a character device"
    fifo = tmp_path / "pipe.png"
    os.mkfifo(fifo)
    with pytest.raises(egompc.InputError, match="is a FIFO"):
        t.render_png(str(fifo), step=0)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".tmp.")]
