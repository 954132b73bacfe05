"""A model and a cost of your own, in Python, through the same closed loop, trace and views as the
built-in UAV. Usage: python3 user_model.py [OUT_PREFIX]"""
import sys

import matplotlib.pyplot as plt
import numpy as np

import egompc


class DoubleIntegrator:
    """State [px, py, vx, vy], control [ax, ay]."""

    def name(self):
        return "double_integrator_py"

    def states(self):
        return [("px", "m"), ("py", "m"), ("vx", "m/s"), ("vy", "m/s")]

    def controls(self):
        return [("ax", "m/s^2"), ("ay", "m/s^2")]

    def planar(self):
        return (0, 1, -1)  # position at 0 and 1, no heading

    def derivative(self, x, u):
        return np.array([x[2], x[3], u[0], u[1]])


class TargetAndEffort:
    """Squared distance of the predicted positions to a target, and a little control effort."""

    target = np.array([5.0, 3.0])

    def name(self):
        return "target_and_effort"

    def term_names(self):
        return ["distance", "effort"]

    def evaluate(self, p):  # p.states (h+1, 4), p.controls (h, 2), p.positions (h+1, 2)
        d = ((p.positions[1:] - self.target) ** 2).sum()
        return [d, 0.1 * (p.controls**2).sum()]


trace = egompc.simulate(DoubleIntegrator(), TargetAndEffort(), lower=[-1, -1], upper=[1, 1], start=[0, 0, 0, 0],
                        h=3, delta=0.5, goal=[5, 3], goal_tolerance=0.5, max_steps=40, seed=1)
s = trace.summary
print(f"{s['status']} after {s['steps']} steps; cost terms of step 0: { {k: round(float(v[0]), 4) for k, v in trace.cost_terms.items()} }")
prefix = sys.argv[1] if len(sys.argv) > 1 else "user_model"
trace.render_png(prefix + "_dashboard.png", step=2)  # the stock views, labelled px, py, ax, ay
fig, ax = plt.subplots(figsize=(5, 4), constrained_layout=True)
ax.plot(trace.path[:, 0], trace.path[:, 1], "o-", ms=3)
ax.plot(5, 3, "*", ms=14, color="gold", mec="k")
ax.set(xlabel="px (m)", ylabel="py (m)", title="A Python model in the EGO-NMPC loop", aspect="equal")
fig.savefig(prefix + "_path.png", dpi=100)
print("wrote", prefix + "_dashboard.png", prefix + "_path.png")
