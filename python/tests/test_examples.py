"""The Python examples run, headless, and write their figures."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE

EXAMPLES = os.path.join(SOURCE, "python", "examples")


@pytest.mark.parametrize("name,outputs", [
    ("branin_surrogate", ["out.png"]),
    ("fig8_closed_loop", None),
    ("user_model", ["out_dashboard.png", "out_path.png"]),
])
def test_example_runs_and_writes_its_figures(name, outputs, tmp_path):
    args = {"branin_surrogate": ["out.png"], "fig8_closed_loop": [os.path.join(SOURCE, "scenes", "fig8.json"), "out.png"],
            "user_model": ["out"]}[name]
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, name + ".py"), *args], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    for o in outputs or ["out.png"]:
        assert (tmp_path / o).stat().st_size > 10000, o
    assert "wrote" in r.stdout
