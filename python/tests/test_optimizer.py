"""egompc.ego_minimize: the optimizer from Python, its options, its errors and interrupts."""
import os
import signal
import subprocess
import sys
import time
import traceback

import numpy as np
import pytest

import egompc


def sphere(x):
    return float(((x - 0.3) ** 2).sum())


def test_result_has_the_history_and_per_iteration_record():
    r = egompc.ego_minimize(sphere, [-1, -1], [1, 1], seed=3)
    assert r.solver == "ego"
    assert r.X.shape == (r.evaluations, 2) and r.y.shape == (r.evaluations,)
    assert isinstance(r.origin, np.ndarray) and r.origin.dtype.kind == "i"
    assert len(r.origin) == r.evaluations and (r.origin == 0).sum() == 20  # n0 = 10 d
    assert len(r.iterations) == 10
    it = r.iterations[0]
    assert it.design_size == 20 and it.length_scales.shape == (2,) and it.x_next.shape == (2,)
    assert it.ei_max >= 0 and it.fit_ms >= 0 and it.search_ms >= 0
    assert r.y_best == pytest.approx(sphere(r.x_best))
    assert r.y_best == r.y.min()
    assert np.all(r.X >= -1) and np.all(r.X <= 1)
    assert r.y_best < 0.05


def test_winsorizing_caps_what_the_model_sees_and_keeps_the_history():
    def cliff(x):  # a zone's penalty on half the box
        return sphere(x) + (1000.0 if x[0] > 0.5 else 0.0)

    plain = egompc.ego_minimize(cliff, [-1, -1], [1, 1], seed=4, mode="ml")
    capped = egompc.ego_minimize(cliff, [-1, -1], [1, 1], seed=4, mode="ml", options={"winsorize_quantile": 0.5})
    assert all(it.y_cap == float("inf") for it in plain.iterations)
    first = capped.iterations[0]
    assert first.y_cap == np.sort(capped.y[: first.design_size])[(first.design_size - 1) // 2]
    assert capped.y.max() > 1000 and capped.y_best == capped.y.min()  # the history is as observed
    assert np.array_equal(capped.X[: first.design_size], plain.X[: first.design_size])  # the same design


def test_a_local_search_after_the_iterations_polishes_the_best_point():
    plain = egompc.ego_minimize(sphere, [-1, -1, -1], [1, 1, 1], seed=2, mode="ml")
    polished = egompc.ego_minimize(sphere, [-1, -1, -1], [1, 1, 1], seed=2, mode="ml",
                                   options={"polish_evaluations": 40, "polish_step": 0.02})
    n = len(plain.y)
    assert np.array_equal(polished.X[:n], plain.X)  # the EI iterations are untouched
    origin = np.array(polished.origin)
    assert len(origin) == n + 40 and np.all(origin[n:] == -2) and np.all(origin[:n] >= -1)
    assert np.array_equal(polished.X[n], plain.x_best)  # Nelder-Mead starts at the best point
    assert polished.y_best < plain.y_best


def test_same_seed_same_history_and_batched_gives_the_same_history():
    a = egompc.ego_minimize(sphere, [-1, -1], [1, 1], seed=5)
    b = egompc.ego_minimize(sphere, [-1, -1], [1, 1], seed=5)
    assert np.array_equal(a.X, b.X) and np.array_equal(a.y, b.y)
    calls = []

    def vectorized(X):
        calls.append(X.shape)
        return ((X - 0.3) ** 2).sum(axis=1)

    c = egompc.ego_minimize(vectorized, [-1, -1], [1, 1], seed=5, batched=True)
    assert calls[0] == (20, 2), "the whole initial design in one call"
    assert all(s == (1, 2) for s in calls[1:])
    assert np.array_equal(a.X, c.X) and np.array_equal(a.y, c.y)


def test_options_use_the_scene_keys_and_an_unknown_key_names_the_nearest():
    r = egompc.ego_minimize(sphere, [-1, -1], [1, 1], options={"iterations": 3, "initial_points": 8}, mode="ml")
    assert r.evaluations == 11 and len(r.iterations) == 3
    with pytest.raises(egompc.InputError, match=r"options.iteratons.*iterations"):
        egompc.ego_minimize(sphere, [-1, -1], [1, 1], options={"iteratons": 3})
    with pytest.raises(egompc.InputError, match="kriging"):
        egompc.ego_minimize(sphere, [-1, -1], [1, 1], options={"kriging": {"nuget": 1e-6}})
    with pytest.raises(ValueError):  # InputError is a ValueError
        egompc.ego_minimize(sphere, [1, -1], [-1, 1])


def test_an_exception_in_f_propagates_with_its_traceback_and_nan_is_a_clear_error():
    def broken(x):
        raise RuntimeError("the plant model failed")

    with pytest.raises(RuntimeError, match="the plant model failed") as e:
        egompc.ego_minimize(broken, [0], [1])
    assert "broken" in "".join(traceback.format_tb(e.value.__traceback__))
    with pytest.raises(egompc.InputError, match="objective: returned NaN"):
        egompc.ego_minimize(lambda x: float("nan"), [0], [1])


def test_ctrl_c_interrupts_a_long_solve():
    script = (
        "import time, egompc\n"
        "def slow(x):\n"
        "    time.sleep(0.01)\n"
        "    return float((x**2).sum())\n"
        "print('started', flush=True)\n"
        "try:\n"
        "    egompc.ego_minimize(slow, [-1]*5, [1]*5, options={'iterations': 1000})\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    assert p.stdout.readline().strip() == "started"
    time.sleep(0.5)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert "interrupted" in out
    assert time.monotonic() - t0 < 10
