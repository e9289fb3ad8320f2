"""The command line and Python on the SAME inputs give the same answers and the
same errors (issue 21): a geometry file, a contact set, a tolerance study and a
sensor log, each good and bad. Both front ends read them through dualpeg::io.

The errors: Python's ValueError message equals the command's after its
"dualpeg: " prefix. The one difference allowed is the field's spelling: the
command names a flag (--samples, --sensor-x), Python the keyword (samples,
x_axis); SPELLING below lists each pair a case uses, and the command's message
with the flag replaced by the keyword must be Python's, character for
character. A file key or a file's line is named the same by both."""
import csv
import json

import numpy as np
import pytest

import dualpeg
from dualpeg.tolerance import tolerance, tolerance_json
from conftest import SOURCE_DIR, cli_error, cli_json, run_cli

STUDY = f"{SOURCE_DIR}/examples/tolerance/dowel-pins-h7h6.toml"
CONTACTS = f"{SOURCE_DIR}/examples/contacts/two-point-inner.toml"
SENSOR_LOG = f"{SOURCE_DIR}/examples/sensor/insertion.csv"

# The flag of the command -> the keyword of Python, for the cases that name one.
SPELLING = {"--samples": "samples", "--seed": "seed", "--threads": "threads", "--sensor-x": "x_axis",
            "--sensor-reports": "reports", "--torque-unit": "torque_unit", "--length-unit": "length_unit"}


def python_error(call):
    with pytest.raises(ValueError) as e:
        call()
    return str(e.value)


def same_error(cli_args, call, flag=None):
    msg, status = cli_error(*cli_args)
    assert status == 2
    expected = msg.replace(flag, SPELLING[flag]) if flag else msg
    if flag:
        assert flag in msg  # the one difference is there to be spelled
    assert python_error(call) == expected


# --- a geometry file -------------------------------------------------------

GEOMETRY = "mu = 0.2\nl = 5\nr1 = 5\nr2 = 4\nsp = 30.02\nsh = 30\n"


def test_geometry_file_same_numbers(tmp_path):
    path = tmp_path / "g.toml"
    path.write_text(GEOMETRY)
    g = dualpeg.Geometry.from_file(path)
    # The file's values, read back (r = (5 + 4)/2, lambda = l/(2 r mu) = 5/1.8).
    assert (g.mu, g.l, g.r1, g.r2, g.sp, g.sh) == (0.2, 5.0, 5.0, 4.0, 30.02, 30.0)
    assert g.lambda_ == pytest.approx(5 / 1.8, rel=1e-15)
    cli = cli_json("diagram", "--mode", "two-point-outer", "--geometry", path, "--json", "-")
    assert cli["geometry"]["r"] == g.r and cli["geometry"]["lambda"] == g.lambda_
    d = dualpeg.diagram("two-point-outer", g)
    for row, line in zip(d.lines, cli["lines"]):
        assert (row[1], row[2], row[4], row[5]) == (line["slope"], line["intercept"], line["x_min"],
                                                     line["x_max"])
    np.testing.assert_array_equal(d.region.vertices, np.array(cli["region"]["vertices"]))


BAD_GEOMETRIES = {
    "unknown key": GEOMETRY + "width = 3\n",
    "not a number": GEOMETRY.replace("mu = 0.2", 'mu = "0.2"'),
    "d and r1": GEOMETRY + "d = 10\n",
    "missing key": GEOMETRY.replace("sh = 30\n", ""),
    "negative mu": GEOMETRY.replace("mu = 0.2", "mu = -0.2"),
    "malformed TOML": "mu = = 1\n",
    "holes where none are used": GEOMETRY + "D = 10.05\n",
}


# `wedge --geometry` reads the pegs alone, as Geometry.from_file does (the
# commands that take holes, diagram and states, read D, R1, R2 too).
@pytest.mark.parametrize("case", sorted(BAD_GEOMETRIES))
def test_bad_geometry_file_same_error(tmp_path, case):
    path = tmp_path / "g.toml"
    path.write_text(BAD_GEOMETRIES[case])
    same_error(["wedge", "--contacts", CONTACTS, "--geometry", path],
               lambda: dualpeg.Geometry.from_file(path))


@pytest.mark.parametrize("path", ["/nonexistent/g.toml", "/tmp", "/dev/zero"])
def test_unreadable_geometry_file_same_error(path):
    same_error(["wedge", "--contacts", CONTACTS, "--geometry", path],
               lambda: dualpeg.Geometry.from_file(path))


# --- a contact set (with a geometry file) ------------------------------------

def test_contact_set_same_answer(tmp_path):
    path = tmp_path / "g.toml"
    path.write_text(GEOMETRY)
    cli = cli_json("wedge", "--contacts", CONTACTS, "--geometry", path, "--json", "-")
    assert dualpeg.wedging(CONTACTS, dualpeg.Geometry.from_file(path)) == cli


def test_bad_contact_set_same_error(tmp_path):
    bad = tmp_path / "c.toml"
    bad.write_text('name = "x"\n[[contact]]\nfoo = 1\n')
    same_error(["wedge", "--contacts", bad], lambda: dualpeg.wedging(bad))
    same_error(["wedge", "--contacts", "/nonexistent.toml"], lambda: dualpeg.wedging("/nonexistent.toml"))


# --- a tolerance study ---------------------------------------------------------

def test_study_same_report():
    cli = run_cli("tolerance", STUDY, "--samples", 5000, "--seed", 3, "--json", "-").stdout
    assert tolerance_json(STUDY, samples=5000, seed=3) == cli  # byte for byte
    report = tolerance(STUDY, samples=5000, seed=3, threads=2)
    assert report == json.loads(cli)
    assert sum(o["count"] for o in report["outcomes"].values()) == 5000


BAD_STUDIES = {
    "unknown distribution": 'sp = { dist = "gauss" }\n',
    "missing key": "sp = 30\nsh = 30\n",
    "bad samples in the file": open(STUDY).read() + "samples = 0\n",
}


class Unreached:
    def __getattr__(self, name):
        raise AssertionError("the client was used: " + name)


@pytest.mark.parametrize("case", sorted(BAD_STUDIES))
def test_bad_study_same_error(tmp_path, case):
    bad = tmp_path / "s.toml"
    bad.write_text(BAD_STUDIES[case])
    same_error(["tolerance", bad], lambda: tolerance(bad))
    same_error(["tolerance", bad], lambda: tolerance(bad, client=Unreached()))  # checked before the cluster


@pytest.mark.parametrize("flag, value", [("--samples", 0), ("--samples", 2**53 + 1), ("--seed", -1),
                                         ("--seed", 2**64), ("--threads", 0), ("--threads", 2000)])
def test_bad_run_option_same_error(flag, value):
    keyword = SPELLING[flag]
    same_error(["tolerance", STUDY, flag, value], lambda: tolerance(STUDY, **{keyword: value}), flag)


# --- a sensor log ----------------------------------------------------------------

SENSOR = {"--sensor-x": "-y", "--sensor-z": "+z", "--sensor-offset": "120", "--bias-samples": "100"}


def test_sensor_log_same_numbers():
    args = [a for kv in SENSOR.items() for a in kv]
    out = run_cli("classify", "--mode", "two-point-inner", "--sensor", SENSOR_LOG, *args, "--out", "-").stdout
    rows = list(csv.DictReader(out.splitlines()))
    with open(SENSOR_LOG) as f:
        log = np.array([[float(v) for v in row[1:]] for row in csv.reader(f) if row[0] != "time"])
    assert len(rows) == len(log) == 600
    region = dualpeg.diagram("two-point-inner").region
    py = dualpeg.classify_sensor(region, log, x_axis="-y", z_axis="+z", offset=120, bias_samples=100)
    measured = [i for i, r in enumerate(rows) if r["status"] != "bias"]
    assert [r["status"] for r in rows[:100]] == ["bias"] * 100 and len(measured) == 500
    cli_wrench = np.array([[float(rows[i][k]) for k in ("fx", "fz", "m")] for i in measured])
    # The command prints 10 significant digits (sensor_csv.cpp: g10).
    np.testing.assert_allclose(py["wrench"][measured], cli_wrench, rtol=1e-9, atol=1e-9)
    statuses = [dualpeg.STATUS_NAMES[s] for s in py["status"][measured]]
    assert statuses == [rows[i]["status"] for i in measured]
    assert {"slide", "jam"} <= set(statuses)  # not vacuous


@pytest.mark.parametrize("flag, value", [("--sensor-x", "q"), ("--sensor-reports", "sideways"),
                                         ("--torque-unit", "N*cm"), ("--length-unit", "cm")])
def test_bad_sensor_option_same_error(flag, value):
    # Python named the convention and the units "sensor convention", "torque
    # unit", "length unit", not by their keywords.
    same_error(["classify", "--mode", "two-point-inner", "--sensor", SENSOR_LOG, flag, value],
               lambda: dualpeg.sensor_to_wrench(np.zeros((1, 6)), **{SPELLING[flag]: value}), flag)


# --- a design: one field, each front end's spelling of it ---------------------
# The library names a field by its own name (errors.hpp: "error_box.eps"); the
# command prints its flag ("--error-box EPS"), Python its keyword
# ("error_box[0]"). The rest of the message is the same text.

DESIGN_FLAGS = {"--D": "10.05", "--chamfer": "0.5", "--depth-max": "6", "--steps": "10", "--box-points": "2",
                "--error-box": "-0.3:0.3,-0.002:0.002", "--mu-range": "0.2:0.2", "--mu-points": "1",
                "--bounds": "KX=1:100,KTHETA=1e3:1e3,LC=0:0", "--global-evaluations": "8",
                "--local-evaluations": "4", "--reference-points": "2"}
DESIGN_KEYWORDS = dict(D=10.05, chamfer=0.5, depth_max=6, steps=10, box_points=2,
                       error_box=((-0.3, 0.3), (-0.002, 0.002)), mu_range=(0.2, 0.2), mu_points=1,
                       bounds={"kx": (1, 100), "ktheta": (1e3, 1e3), "lc": (0, 0)}, global_evaluations=8,
                       local_evaluations=4, reference_points=2)


def design_cli(**flags):
    args = ["design"]
    for flag, value in {**DESIGN_FLAGS, **flags}.items():
        args.append(f"{flag}={value}")  # "=": a value may start with '-'
    return args


def without_seconds(value):
    if isinstance(value, dict):
        return {k: without_seconds(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [without_seconds(v) for v in value]
    return value


def test_design_same_answer():
    cli = cli_json(*design_cli(**{"--json": "-"}))
    py = dualpeg.design(**DESIGN_KEYWORDS)
    assert without_seconds(py) == without_seconds(cli)
    assert py["feasible"] and py["input"]["bounds"]["kx"] == [1.0, 100.0]


# (the command's flags, Python's keywords, the command's spelling, Python's)
SPELLED = [
    ({"--error-box": "0.3:-0.3,0:0.001"}, dict(error_box=((0.3, -0.3), (0, 0.001))),
     "--error-box EPS", "error_box[0]"),
    ({"--error-box": "0:0.1,0.002:-0.002"}, dict(error_box=((0, 0.1), (0.002, -0.002))),
     "--error-box THETA", "error_box[1]"),
    ({"--bounds": "KX=0:10,KTHETA=1e3:1e4,LC=0:10"}, dict(bounds={"kx": (0, 10), "ktheta": (1e3, 1e4), "lc": (0, 10)}),
     "--bounds KX", "bounds['kx']"),
    ({"--bounds": "KX=1:10,KTHETA=1e3:1e4,LC=-1:10"}, dict(bounds={"kx": (1, 10), "ktheta": (1e3, 1e4), "lc": (-1, 10)}),
     "--bounds LC", "bounds['lc']"),
    # A corner of the box that does not enter the chamfer (lateral error 2 > 0.5 + 0.015).
    ({"--error-box": "-2:2,0:0.001"}, dict(error_box=((-2, 2), (0, 0.001))), "--error-box", "error_box"),
]


@pytest.mark.parametrize("flags, keywords, flag, keyword", SPELLED)
def test_design_error_spelled_by_each_front_end(flags, keywords, flag, keyword):
    msg, status = cli_error(*design_cli(**flags))
    assert status == 2 and (msg.startswith(flag + ":") or msg.startswith(flag + " "))
    py = python_error(lambda: dualpeg.design(**{**DESIGN_KEYWORDS, **keywords}))
    assert py == keyword + msg[len(flag):]
    # Neither shows the library's own name of the field.
    for library_name in ("error_box.", "bounds."):
        assert library_name not in msg and library_name not in py


def test_insert_error_spelled_by_each_front_end():
    # The tips land 3 off centre. The default pegs (r = 5, pitch 30) in holes R = 5.025 at pitch
    # 30.02 have 0.025 - 0.01 of play each: chamfer 0 + clearance 0.015 does not take them.
    msg, status = cli_error("insert", "--D", "10.05", "--compliance", "10,1e4,50", "--error", "3,0",
                            "--depth-max", "6")
    assert status == 2
    assert msg == "does not enter: lateral error 3 > chamfer 0 + clearance 0.015 (--error EPS0)"
    py = python_error(lambda: dualpeg.insert(D=10.05, compliance=(10, 1e4, 50), error=(3, 0), depth_max=6))
    assert py == msg.replace("(--error EPS0)", "(error[0])")


# Values the command refuses in its own option parsing (a count's range) reach
# the library only from Python: the message names the keyword.
@pytest.mark.parametrize("keywords, says", [
    (dict(box_points=1), "box_points must be between 2 and 50 (got 1)"),
    (dict(mu_points=0), "mu_points must be between 1 and 20 (got 0)"),
    (dict(reference_points=21), "reference_points must be between 2 and 20 (got 21)"),
    (dict(max_iterations=0), "max_iterations must be between 1 and 100000 (got 0)"),
    (dict(mu_range=(0, 0.2)), "mu_range: mu must be > 0 (got 0)"),
    (dict(objective="mean-fz"), "objective must be peak-fz (got 'mean-fz')"),
    (dict(solver="all"), "solver must be nlopt, ipopt or both (got 'all')"),
    (dict(bounds={"kx": (1, 2), "ktheta": (1, 2)}), "bounds needs the keys kx, ktheta and lc (got no 'lc')"),
    (dict(bounds={"kx": (1, 2), "ktheta": (1, 2), "lc": (0, 1), "ky": (1, 2)}),
     "bounds has no key 'ky' (its keys are kx, ktheta and lc)"),
])
def test_design_python_names_its_keyword(keywords, says):
    assert python_error(lambda: dualpeg.design(**{**DESIGN_KEYWORDS, **keywords})) == says
