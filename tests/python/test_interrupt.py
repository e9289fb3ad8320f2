"""Ctrl-C (SIGINT) stops a long call with KeyboardInterrupt while it runs (issue 20,
item 18): lib's loops poll a cancellation check that runs Python's signal handlers;
tolerance() polls it between pieces of its run (dualpeg/io/tolerance_run.hpp).

Each call below runs far longer than the wait and the guard (insert about a
minute, the envelope and the check of the paper 30 s or more, the study hours);
before the fix the interrupt took effect only when the call returned."""
import os
import signal
import subprocess
import sys

import pytest

STUDY = os.path.join(os.environ["DUALPEG_SOURCE_DIR"], "examples/tolerance/dowel-pins-h7h6.toml")

CHILD = """
import dualpeg
print("ready", flush=True)
try:
    {call}
    print("finished", flush=True)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
"""

LONG_CALLS = {
    "insert": "dualpeg.insert(D=10.05, chamfer=0.5, compliance=(10, 1e4, 50), error=(0.3, 0.002), "
              "depth_max=12, steps=1000000)",
    "envelope": "dualpeg.envelope('three-point-outer', k_range=(0.5, 3), mu_range=(0.1, 0.3), "
                "samples=1000000)",
    "verify": "dualpeg.verify(samples=2500000, threads=2)",  # its workers stop too
    "tolerance": f"dualpeg.tolerance({STUDY!r}, samples=10**9)",
}


@pytest.mark.parametrize("name", sorted(LONG_CALLS))
def test_sigint_stops_a_long_call(name):
    child = subprocess.Popen([sys.executable, "-c", CHILD.format(call=LONG_CALLS[name])],
                             stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert child.stdout.readline() == "ready\n"
        try:  # let the call get under way; the signal may come at any point of it
            child.communicate(timeout=1.5)
        except subprocess.TimeoutExpired:
            pass
        else:
            raise AssertionError(f"{name} ended before the interrupt")
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=10)  # a hang guard, far below the call's length
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert out == "KeyboardInterrupt\n"
    assert child.returncode == 0
