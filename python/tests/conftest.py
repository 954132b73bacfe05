import os
import subprocess

import pytest

SOURCE = os.environ.get("EGOMPC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("EGOMPC_BINARY", os.path.join(SOURCE, "build", "release", "app", "egompc"))


@pytest.fixture
def scenes():
    return os.path.join(SOURCE, "scenes")


def egompc_cli(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=300)
