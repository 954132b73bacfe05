"""The README's Python block runs as printed (with a model and a cost of one's own for its last
call, and the main job's trace on disk), and what it names is what the module returns."""
import os
import re

import numpy as np

import egompc
from conftest import SOURCE, egompc_cli
from test_user_model import PointMass as MyModel  # a double integrator


class MyCost:
    def name(self):
        return "distance_readme"

    def term_names(self):
        return ["distance"]

    def evaluate(self, p):
        return [((p.positions[1:] - np.array([5.0, 3.0])) ** 2).sum()]


def test_the_readmes_python_block_runs(tmp_path, monkeypatch):
    readme = open(os.path.join(SOURCE, "README.md")).read()
    block = re.search(r"```python\n(.*?)```", readme, re.S).group(1)
    os.symlink(os.path.join(SOURCE, "scenes"), tmp_path / "scenes")
    r = egompc_cli("run", os.path.join(SOURCE, "scenes", "fig8.json"), "--out", str(tmp_path / "out" / "fig8"))
    assert r.returncode == 0, r.stdout + r.stderr
    monkeypatch.chdir(tmp_path)
    ns = {"MyModel": MyModel, "MyCost": MyCost}
    exec(compile(block, "README.md", "exec"), ns)
    assert ns["r"].y_best < 1e-2 and ns["r"].X.shape[1] == 2
    assert ns["mean"].shape == (100,) and ns["sd"].shape == (100,)
    assert ns["rgb"].shape == (720, 1280, 3) and ns["rgb"].dtype == np.uint8
    assert ns["g"]["mean"].shape == (128, 128)
    assert ns["t"].summary["status"] == "goal_reached"  # the user's double integrator reaches [5, 3]
