"""Run the Fig. 8 scene (guidance around a forbidden box) from Python, then plot the closed loop
and one step's EI slice with matplotlib from the arrays egompc returns.
Usage: python3 fig8_closed_loop.py [SCENE.json] [OUT.png]"""
import os
import sys

import matplotlib.pyplot as plt
import numpy as np

import egompc

here = os.path.dirname(os.path.abspath(__file__))
scene_file = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "scenes", "fig8.json")
out = sys.argv[2] if len(sys.argv) > 2 else "fig8_closed_loop.png"

trace = egompc.run(egompc.load_scene(scene_file), seed=1)
summary = trace.summary
print(f"{summary['status']} after {summary['steps']} steps, closed-loop cost {summary['closed_loop_cost']:.4f}")

step = 6
g = trace.slice(step, dims=(0, 1), resolution=96)
fig, ax = plt.subplots(1, 3, figsize=(14, 4.3), constrained_layout=True)
path = trace.path
ax[0].plot(path[:, 0], path[:, 1], lw=2, label="flown")
for z in trace.scene["zones"]:
    lo, hi = z["min"], z["max"]
    ax[0].add_patch(plt.Rectangle(lo, hi[0] - lo[0], hi[1] - lo[1], color="tab:green", alpha=0.3))
pred = trace.steps[step].predicted
ax[0].plot(pred[:, 0], pred[:, 1], "o-", color="tab:orange", label=f"predicted at step {step}")
ax[0].plot(*trace.scene["goal"], "*", ms=14, color="gold", mec="k", label="goal")
ax[0].set(aspect="equal", xlabel="x (m)", ylabel="y (m)", title="Closed loop")
ax[0].legend(fontsize=8)
ax[1].step(trace.times, trace.controls[:, 0], where="post")
ax[1].set(xlabel="t (s)", ylabel="omega (rad/s)", title="Applied controls")
im = ax[2].pcolormesh(g["xs"], g["ys"], g["ei"], shading="auto", cmap="magma")
fig.colorbar(im, ax=ax[2], label="EI (cost)")
ax[2].scatter(g["points"][:, 0], g["points"][:, 1], s=10, c="white", edgecolors="k")
ax[2].set(xlabel="omega_0 (rad/s)", ylabel="omega_1 (rad/s)", title=f"EI, step {step}, last EGO iteration")
fig.savefig(out, dpi=100)
print("wrote", out)
