"""What the command refuses, Python refuses (issue 20, items 5, 11 and 13): counts
that are not whole numbers, complex arrays, offset with origin, shards without a
client; tolerance() reads the study only through the command's capped reader (in
this process, dualpeg::io) and raises ValueError for every bad path."""
import ast
import os
import pathlib
import resource
import subprocess
import sys
import warnings

import numpy as np
import pytest

import dualpeg
from dualpeg.tolerance import tolerance
from conftest import SOURCE_DIR, cli_error

STUDY = pathlib.Path(SOURCE_DIR) / "examples/tolerance/dowel-pins-h7h6.toml"


def test_offset_and_origin_exclusive_as_cli(tmp_path):
    log = tmp_path / "log.csv"
    log.write_text("time,Fx,Fy,Fz,Tx,Ty,Tz\n0,0,0,1,0,0,0\n")
    _, status = cli_error("classify", "--mode", "two-point-inner", "--sensor", log,
                          "--sensor-offset", 1, "--sensor-origin", "0,0,1")
    assert status == 2
    with pytest.raises(ValueError, match="either offset or origin"):
        dualpeg.sensor_to_wrench(np.zeros((1, 6)), offset=1, origin=(0, 0, 1))
    # offset alone is origin (0, 0, -offset): a vertical force at S has no moment at O
    s = dualpeg.sensor_to_wrench(np.array([[1.0, 0, 0, 0, 0, 0]]), offset=2)
    np.testing.assert_allclose(s["wrench"], [[1.0, 0, -2.0]])  # M = p_z*F_x - p_x*F_z = -2*1


@pytest.mark.parametrize("dtype", [np.complex128, np.bool_, np.str_, object])
def test_non_real_arrays_refused_without_warning(dtype):
    region = dualpeg.diagram("two-point-inner").region
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's cast used to drop the imaginary part with a warning
        with pytest.raises(ValueError, match="wrenches must be an array of real numbers"):
            dualpeg.classify(region, np.array([[1, 10, 3]], dtype=dtype))
        with pytest.raises(ValueError, match="samples must be an array of real numbers"):
            dualpeg.sensor_to_wrench(np.zeros((2, 6), dtype=dtype))


@pytest.mark.parametrize("bad", [1.9, True, "3", 3j, float("nan")])
def test_counts_must_be_whole(bad):
    for call in (lambda: tolerance(STUDY, samples=bad),
                 lambda: tolerance(STUDY, seed=bad),
                 lambda: dualpeg.states(D=10.04, depth_range=(1, 2), samples=bad),
                 lambda: dualpeg.insert(D=10.05, compliance=(10, 1e4, 50), depth_max=1, steps=bad),
                 lambda: dualpeg.verify(samples=bad),
                 lambda: dualpeg.sensor_to_wrench(np.zeros((2, 6)), bias_samples=bad)):
        with pytest.raises(ValueError, match="must be a whole number"):
            call()


def test_numbers_must_be_real():
    with pytest.raises(ValueError, match="depth_max must be a real number"):
        dualpeg.insert(D=10.05, compliance=(10, 1e4, 50), depth_max="12")
    with pytest.raises(ValueError, match=r"origin\[2\] must be a real number"):
        dualpeg.sensor_to_wrench(np.zeros((1, 6)), origin=(0, 0, 1j))
    with pytest.raises(ValueError, match="mass must be a real number"):
        dualpeg.sensor_to_wrench(np.zeros((1, 6)), mass=True)


def test_huge_counts_are_value_errors():
    # beyond a C long: refused naming the keyword (pybind11 used to raise TypeError)
    with pytest.raises(ValueError, match="samples = 18446744073709551615 is out of range"):
        dualpeg.states(D=10.04, depth_range=(1, 2), samples=2**64 - 1)
    with pytest.raises(ValueError, match="samples = 1099511627776 is out of range"):
        dualpeg.envelope("three-point-outer", k_range=(0.5, 3), samples=2**40)


def test_integral_float_counts_run_that_many():
    assert tolerance(STUDY, samples=3.0, seed=2.0)["samples"] == 3


def test_range_is_the_commands_and_names_the_keyword():
    msg, _ = cli_error("tolerance", STUDY, "--samples", 0)
    assert "--samples" in msg
    with pytest.raises(ValueError) as e:
        tolerance(STUDY, samples=0)
    assert str(e.value) == msg.replace("--samples", "samples")


def test_shards_or_threads_never_ignored():
    with pytest.raises(ValueError, match="shards needs a client"):
        tolerance(STUDY, samples=10, shards=3)

    class Unreached:
        def __getattr__(self, name):
            raise AssertionError("the client was used: " + name)

    with pytest.raises(ValueError, match="threads is for a local run"):
        tolerance(STUDY, samples=10, threads=2, client=Unreached())


@pytest.mark.parametrize("path", ["/nonexistent/study.toml", "/tmp"])
def test_bad_study_paths_are_value_errors_as_cli(path):
    msg, status = cli_error("tolerance", path)
    assert status == 2
    with pytest.raises(ValueError) as e:
        tolerance(path, samples=10)
    assert str(e.value) == msg


def test_dev_zero_in_bounded_memory():
    # In a child limited to 1 GiB of address space, locally (the command reads
    # the study) and for a cluster run (the module reads it, to ship its text;
    # the client must not be reached). The wrapper used to read the whole
    # "file" itself first (killed for memory).
    code = ("from dualpeg.tolerance import tolerance\n"
            "class Unreached:\n"
            "    def __getattr__(self, name):\n"
            "        raise AssertionError('the client was used: ' + name)\n"
            "for client in (None, Unreached()):\n"
            "    try:\n        tolerance('/dev/zero', client=client)\n"
            "    except ValueError as e:\n        print(e)\n")

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))

    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       preexec_fn=limit, env=os.environ.copy(), timeout=60)
    assert p.returncode == 0, p.stderr
    msg, _ = cli_error("tolerance", "/dev/zero")
    assert msg == "cannot read /dev/zero: larger than 4194304 bytes (the limit for this file)"
    assert p.stdout.splitlines() == [msg, msg]


def test_study_path_starting_with_dash(tmp_path, monkeypatch):
    (tmp_path / "-s.toml").write_text(STUDY.read_text())
    monkeypatch.chdir(tmp_path)
    report = tolerance("-s.toml", samples=5, seed=1)
    assert report["samples"] == 5


def test_runs_in_process_without_the_command(tmp_path):
    # No dualpeg command reachable: $DUALPEG_CLI names one that fails, PATH has
    # none, and there is no program= keyword any more. tolerance() runs through the module (it
    # used to run the command of the build tree, or $DUALPEG_CLI).
    env = dict(os.environ, DUALPEG_CLI="/bin/false", PATH="/usr/bin:/bin")
    code = f"from dualpeg.tolerance import tolerance; print(tolerance({str(STUDY)!r}, samples=7)['samples'])"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 0, p.stderr
    assert p.stdout == "7\n"
    with pytest.raises(TypeError, match="program"):
        tolerance(STUDY, samples=7, program="/usr/local/bin/dualpeg")


def test_readme_dask_example_runs_as_a_script(tmp_path):
    # The guide's block (docs/tolerance.md), as written, run as a script from the
    # source directory (it used to hang: no __main__ guard under spawn).
    readme = (pathlib.Path(SOURCE_DIR) / "docs" / "tolerance.md").read_text()
    blocks = [b.split("```", 1)[0] for b in readme.split("```python\n")[1:]]
    (block,) = [b for b in blocks if "LocalCluster(" in b]
    script = tmp_path / "study.py"
    script.write_text(block)
    env = {k: v for k, v in os.environ.items() if k != "DUALPEG_CLI"}
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env,
                       cwd=SOURCE_DIR, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    wedges = ast.literal_eval(p.stdout.strip())  # the printed dict
    assert set(wedges) >= {"count", "probability", "wilson95"}
    assert 0 < wedges["count"] < 1000000


def test_import_from_another_interpreter_names_the_right_one(tmp_path):
    # Another interpreter (a copy of this one at another path) whose numpy is
    # missing, as pyenv's python3 first on PATH: the error names the interpreter
    # the module was built for.
    other = tmp_path / "python3"
    other.write_bytes(pathlib.Path(sys.executable).resolve().read_bytes())
    other.chmod(0o755)
    (tmp_path / "numpy").mkdir()
    (tmp_path / "numpy" / "__init__.py").write_text("raise ImportError('No module named numpy')\n")
    env = dict(os.environ, PYTHONPATH=f"{tmp_path}{os.pathsep}{os.environ['PYTHONPATH']}")
    p = subprocess.run([str(other), "-c", "import dualpeg"], capture_output=True, text=True, env=env,
                       timeout=60)
    assert p.returncode != 0
    from dualpeg._paths import BUILT_FOR
    assert f"dualpeg was built for {BUILT_FOR[0]} (Python {BUILT_FOR[1]}, with numpy)" in p.stderr, \
        p.stderr[-500:]
    assert f"this is {other}" in p.stderr
