"""Minimize Branin by EGO from Python, then fit a Kriging model to the points it evaluated and
plot its mean with matplotlib. Usage: python3 branin_surrogate.py [OUT.png]"""
import sys

import matplotlib.pyplot as plt
import numpy as np

import egompc


def branin(x):
    a, b, c, r, s, t = 1.0, 5.1 / (4 * np.pi**2), 5 / np.pi, 6.0, 10.0, 1 / (8 * np.pi)
    return a * (x[1] - b * x[0] ** 2 + c * x[0] - r) ** 2 + s * (1 - t) * np.cos(x[0]) + s


lower, upper = [-5.0, 0.0], [10.0, 15.0]
result = egompc.ego_minimize(branin, lower, upper, options={"iterations": 15}, mode="ml", seed=1)
print(f"best {result.y_best:.5f} at {np.round(result.x_best, 4)} (minimum 0.397887), {result.evaluations} evaluations")

model = egompc.fit_kriging(result.X, result.y, lower, upper,
                           options={"correlation": "matern52", "trend": "constant", "length_scale_mode": "ml"})
xs, ys = np.linspace(-5, 10, 120), np.linspace(0, 15, 120)
gx, gy = np.meshgrid(xs, ys)
mean, sd = model.predict(np.column_stack([gx.ravel(), gy.ravel()]))

fig, ax = plt.subplots(1, 2, figsize=(10, 4.2), constrained_layout=True)
for a, z, title in ((ax[0], mean, "Kriging mean"), (ax[1], sd, "Kriging standard deviation")):
    im = a.contourf(gx, gy, z.reshape(gx.shape), levels=30)
    fig.colorbar(im, ax=a)
    first = np.array(result.origin) == 0
    a.scatter(*result.X[first].T, c="white", edgecolors="k", s=18, label="initial design")
    a.scatter(*result.X[~first].T, c="tab:orange", edgecolors="k", s=24, label="EI points")
    a.plot(*result.x_best, "r*", ms=12, label="best")
    a.set(title=title, xlabel="x1", ylabel="x2")
ax[0].legend(loc="upper right", fontsize=8)
out = sys.argv[1] if len(sys.argv) > 1 else "branin_surrogate.png"
fig.savefig(out, dpi=110)
print("wrote", out)
