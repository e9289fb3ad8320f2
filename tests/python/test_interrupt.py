"""Ctrl-C (SIGINT) stops a long call with KeyboardInterrupt while it runs (issue 20,
item 18): lib's loops poll a cancellation check that runs Python's signal handlers.

Each call below runs for far longer than the wait (insert: about a minute,
the envelope and the check of the paper 30 s or more); before the fix the
interrupt took effect only when the call returned."""
import os
import signal
import subprocess
import sys

import pytest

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
}


@pytest.mark.parametrize("name", sorted(LONG_CALLS))
def test_sigint_stops_a_long_call(name):
    child = subprocess.Popen([sys.executable, "-c", CHILD.format(call=LONG_CALLS[name])],
                             stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert child.stdout.readline() == "ready\n"
        # The call is under way once the module is imported and it started; the
        # signal may come at any point of it.
        try:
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
