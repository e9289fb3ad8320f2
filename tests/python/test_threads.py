"""Calls from several Python threads at once (issue 22, "Threads"): no crash,
and every answer equals the one the same call gives alone.

Ipopt's linear solver (sequential MUMPS) is not thread-safe: before its solves
were serialised (lib/src/ipopt_lock.hpp), two threads each running an Ipopt
envelope or insertion crashed the interpreter (SIGSEGV in DMUMPS_LOAD_INIT).
The module releases the GIL in its long calls, so the calls below really run
at once. The run happens in a child interpreter, so that a crash fails this
test instead of ending pytest."""
import os
import subprocess
import sys

STUDY = os.path.join(os.environ["DUALPEG_SOURCE_DIR"], "examples/tolerance/dowel-pins-h7h6-wrist.toml")

CHILD = """
import json, math, sys, threading
import numpy as np
import dualpeg

STUDY = sys.argv[1]
CALLS = {
    # worked example (docs/insertion.md); insert's step solver is Ipopt by default.
    "insert": lambda: dualpeg.insert(D=10.05, chamfer=0.5, compliance=(10, 1e4, 50),
                                     error=(0.3, 0.002), depth_max=12, steps=1000),
    "insert-tilted": lambda: dualpeg.insert(D=10.05, chamfer=0.5, compliance=(10, 1e4, 50),
                                            error=(-0.2, -0.002), depth_max=12, steps=1000),
    "envelope": lambda: dualpeg.envelope("four-point", k_range=(0.2, 5), q_range=(0.5, 2),
                                         mu_range=(0.15, 0.3), samples=201, solver="ipopt"),
    "tolerance": lambda: dualpeg.tolerance(STUDY, samples=40, threads=2),
}

def canonical(value):
    # Comparable form of a result: arrays as lists, Regions by their vertices,
    # a Geometry by its repr,
    # without the envelope's wall times.
    if isinstance(value, dict):
        return {k: canonical(v) for k, v in value.items() if k != "seconds"}  # a wall time
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if isinstance(value, np.ndarray):
        return canonical(value.tolist())
    if isinstance(value, dualpeg.Geometry):
        return repr(value)
    if hasattr(value, "vertices"):
        return canonical(value.vertices)
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return value

alone = {name: canonical(call()) for name, call in CALLS.items()}
together, errors = {}, []

def work(name):
    try:
        for _ in range(3):
            got = canonical(CALLS[name]())
            together.setdefault(name, []).append(got)
    except BaseException as e:
        errors.append(f"{name}: {type(e).__name__}: {e}")

threads = [threading.Thread(target=work, args=(name,)) for name in CALLS]
for t in threads:
    t.start()
for t in threads:
    t.join()
assert not errors, errors
for name in CALLS:
    for got in together[name]:
        if got != alone[name]:
            diffs = [k for k in alone[name] if got.get(k) != alone[name][k]] if isinstance(got, dict) else got
            raise AssertionError(f"{name}: {diffs}")
print("ok", len(threads), flush=True)
"""


def test_four_threads_at_once_give_the_single_threaded_answers():
    done = subprocess.run([sys.executable, "-c", CHILD, STUDY], capture_output=True, text=True,
                          env=os.environ.copy(), timeout=280)
    assert done.returncode == 0, f"exit {done.returncode}\n{done.stdout}\n{done.stderr[-3000:]}"
    assert done.stdout == "ok 4\n"
