"""A model and a cost of your own, in Python, through the closed loop and the stock views."""
import numpy as np
import pytest

import egompc


class PointMass:
    def name(self):
        return "point_mass_py"

    def states(self):
        return [("px", "m"), ("py", "m"), ("vx", "m/s"), ("vy", "m/s")]

    def controls(self):
        return [("ax", "m/s^2"), ("ay", "m/s^2")]

    def planar(self):
        return (0, 1, -1)

    def derivative(self, x, u):
        return np.array([x[2], x[3], u[0], u[1]])


class Target:
    def name(self):
        return "target"

    def term_names(self):
        return ["miss", "effort"]

    def evaluate(self, p):
        return [float(((p.positions[1:] - [4.0, 3.0]) ** 2).sum()), float(0.1 * (p.controls**2).sum())]


def run(model=None, cost=None, **kw):
    args = dict(lower=[-1, -1], upper=[1, 1], start=[0, 0, 0, 0], h=2, delta=0.5, goal=[4, 3], goal_tolerance=0.5,
                max_steps=30, seed=1)
    args.update(kw)
    return egompc.simulate(model or PointMass(), cost or Target(), **args)


def test_a_python_model_and_cost_reach_the_goal_with_their_names_in_the_trace():
    t = run()
    assert t.summary["status"] == "goal_reached"
    p = t.problem
    assert p["model"] == "point_mass_py" and p["cost"] == "target" and not p["builtin"]
    assert [s["name"] for s in p["states"]] == ["px", "py", "vx", "vy"]
    assert p["cost_terms"] == ["miss", "effort"]
    terms = t.cost_terms  # data as arrays: each term over the steps
    assert set(terms) == {"miss", "effort"}
    assert all(isinstance(v, np.ndarray) and v.shape == (len(t.steps),) for v in terms.values())
    assert sum(v[0] for v in terms.values()) == pytest.approx(t.steps[0].cost)
    rgb = t.render(step=1, width=640, height=400)
    assert rgb.shape == (400, 640, 3)
    assert run().to_json() == t.to_json(), "the same seed, the same trace"


def test_a_discrete_python_model_and_the_stock_cost():
    class Euler(PointMass):
        def step(self, x, u, dt):
            return np.array([x[0] + dt * x[2], x[1] + dt * x[3], x[2] + dt * u[0], x[3] + dt * u[1]])

    t = run(Euler(), None, cost=None) if False else egompc.simulate(
        Euler(), lower=[-1, -1], upper=[1, 1], start=[0, 0, 0, 0], h=2, goal=[4, 3], goal_tolerance=0.6,
        max_steps=30)
    assert t.summary["status"] == "goal_reached"
    assert t.problem["cost"] == "goal"
    assert t.path.shape[0] == len(t.steps) + 1, "one path entry per step for a discrete model"


def test_errors_in_a_python_model_or_cost_are_clear():
    class Raises(PointMass):
        def derivative(self, x, u):
            raise ZeroDivisionError("inside my model")

    with pytest.raises(ZeroDivisionError, match="inside my model"):
        run(Raises())

    class Nan(Target):
        def evaluate(self, p):
            return [float("nan"), 0.0]

    with pytest.raises(egompc.InputError, match='cost "target"'):
        run(cost=Nan())

    class Wrong(PointMass):
        def planar(self):
            return (0, 9, -1)

    with pytest.raises(egompc.InputError, match="planar"):
        run(Wrong())
    with pytest.raises(egompc.InputError, match="expected 4 state values"):
        run(start=[0, 0, 0])
