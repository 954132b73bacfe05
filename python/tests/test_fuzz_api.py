"""The Python module's fuzzer (fuzz_api.py) as a test: mutated arguments, models, costs and options
through every public function, each batch in a child interpreter; a crash or an exception other
than InputError, TypeError or the callbacks' own fails it, naming the case to replay."""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def test_the_python_api_survives_mutated_calls():
    p = subprocess.run([sys.executable, os.path.join(HERE, "fuzz_api.py"), "--cases", "1500", "--seed", "1"],
                       capture_output=True, text=True, timeout=600, env=dict(os.environ))
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-2000:]
    assert "1500 passed, 0 failed" in p.stdout, p.stdout[-2000:]
    # The cases reach past the argument checks: some calls run to the end.
    returned = int(p.stdout.split("returned ")[1].split()[0].rstrip(",")) if "returned " in p.stdout else 0
    assert returned > 50, p.stdout[-500:]
