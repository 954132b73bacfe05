"""`pip install .` from the checkout, offline, with Debian's pip, setuptools and pybind11
(--no-build-isolation), into a fresh --target folder; the package imports from there with its
stubs. setup.py drives CMake's own _egompc target, here in the test's build folder (so only
what changed is rebuilt)."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE


def test_pip_installs_the_module_cmake_builds_into_a_fresh_target(tmp_path):
    if subprocess.run([sys.executable, "-m", "pip", "--version"], capture_output=True).returncode != 0:
        pytest.skip("pip is not installed (apt-get install python3-pip)")
    build = os.environ.get("EGOMPC_BUILD_DIR", os.path.join(SOURCE, "build", "release"))
    target = tmp_path / "site"
    env = dict(os.environ, EGOMPC_CMAKE_BUILD_DIR=build, PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1")
    p = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation", "--no-deps", "--no-index",
                        "--target", str(target), SOURCE], capture_output=True, text=True, timeout=1800, env=env)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    files = {f for f in os.listdir(target / "egompc")}
    assert "__init__.py" in files and "__init__.pyi" in files and "py.typed" in files, files
    assert any(f.startswith("_egompc") and f.endswith(".so") for f in files), files
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(target)
    q = subprocess.run([sys.executable, "-c", "import egompc, numpy as np; r = egompc.ego_minimize(lambda x: float(x @ x), "
                        "[-1, -1], [1, 1], seed=1); print(egompc.__file__); print(r.y_best < 0.05)"],
                       capture_output=True, text=True, timeout=300, env=env, cwd=str(tmp_path))
    assert q.returncode == 0, q.stderr
    where, good = q.stdout.split()
    assert where.startswith(str(target)), where
    assert good == "True"
