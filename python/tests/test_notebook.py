"""The notebook tutorial (python/notebooks/tutorial.ipynb) runs from top to bottom under
`jupyter nbconvert --execute` (Debian's jupyter-nbconvert and python3-ipykernel), and shows what it
says: the Trace's table and the frame as a PNG."""
import json
import os
import shutil
import subprocess
import sys

import pytest

from conftest import SOURCE

NOTEBOOK = os.path.join(SOURCE, "python", "notebooks", "tutorial.ipynb")


def test_the_tutorial_notebook_executes_and_shows_its_pictures(tmp_path):
    if shutil.which("jupyter-nbconvert") is None and shutil.which("jupyter") is None:
        pytest.skip("jupyter-nbconvert is not installed (apt-get install jupyter-nbconvert python3-ipykernel)")
    env = dict(os.environ, EGOMPC_SCENES=os.path.join(SOURCE, "scenes"), MPLBACKEND="Agg")
    out = tmp_path / "executed.ipynb"
    p = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute", "--ExecutePreprocessor.timeout=600",
                        "--output", str(out), NOTEBOOK], capture_output=True, text=True, timeout=900, env=env, cwd=str(tmp_path))
    assert p.returncode == 0, p.stderr[-4000:]
    nb = json.load(open(out))
    outputs = [o for c in nb["cells"] if c["cell_type"] == "code" for o in c["outputs"]]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    kinds = [k for o in outputs for k in o.get("data", {})]
    assert kinds.count("image/png") >= 2, kinds  # the dashboard frame and the matplotlib slices
    assert "text/html" in kinds  # the Trace's summary table
    text = "".join("".join(o.get("text", "")) for o in outputs)
    assert "iterations" in text or "ego" in text, text[:500]
