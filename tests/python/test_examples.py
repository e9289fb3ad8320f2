"""The example script runs and draws; the shipped synthetic log is classified the same
by the CLI and by Python."""
import pathlib
import runpy
import sys

import numpy as np

import dualpeg
from conftest import SOURCE_DIR, run_cli


def test_diagram_and_trace_writes_png(tmp_path, capsys):
    script = pathlib.Path(SOURCE_DIR) / "examples" / "python" / "diagram_and_trace.py"
    out = tmp_path / "fig.png"
    sys.argv = [str(script), str(out)]
    runpy.run_path(str(script), run_name="__main__")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = capsys.readouterr().out
    assert "500 samples after the bias" in text and "first jam" in text


def test_shipped_log_cli_equals_python():
    log = pathlib.Path(SOURCE_DIR) / "examples" / "sensor" / "insertion.csv"
    out = run_cli("classify", "--mode", "two-point-inner", "--sensor", log, "--sensor-x", "-y",
                  "--sensor-z", "+z", "--sensor-offset", 120, "--bias-samples", 100).stdout.splitlines()
    data = np.genfromtxt(log, delimiter=",", names=True)
    samples = np.column_stack([data[c] for c in ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")])
    v = dualpeg.classify_sensor(dualpeg.diagram("two-point-inner").region, samples, bias_samples=100,
                                x_axis="-y", z_axis="+z", offset=120)
    statuses = [r.split(",")[10] for r in out[1:]]
    assert statuses[:100] == ["bias"] * 100
    assert statuses[100:] == [dualpeg.STATUS_NAMES[s] for s in v["status"][100:]]
    assert "slide" in statuses and "jam" in statuses
