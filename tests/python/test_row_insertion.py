"""The insertion and the compliance design of a row of pegs: `insert --parts`, `design --parts`
(issue 23).

* N = 2: the run through --parts equals the dual-peg options' run, the sites
  mapped, on the golden set's insertion and design cases and on random pairs
  with jams and wedges among them. The two go through different kinematics
  (row_chamfer.hpp against chamfer.hpp), so poses and forces agree to
  round-off, outcomes, states and events exactly.
* The Python module equals the command; the pair's geometry beside --parts is
  refused, and so are bad parts files, with no output.
"""
import os
import random

import pytest

import dualpeg
from conftest import SOURCE_DIR, cli_error, cli_json
from test_rows import pair_name

THREE_PINS = os.path.join(SOURCE_DIR, "geometries", "parts", "three-pins.toml")


def pair_toml(mu, r1, r2, sp, sh, R1, R2, chamfer, angle=45.0):
    """Two pegs at ∓Sp/2 in holes at ∓Sh/2, both chamfered (row.hpp: row_of)."""
    text = f"mu = {mu!r}\n"
    for x, r in ((-sp / 2, r1), (sp / 2, r2)):
        text += f"[[peg]]\nx = {x!r}\nr = {r!r}\n"
    for x, R in ((-sh / 2, R1), (sh / 2, R2)):
        text += f"[[hole]]\nx = {x!r}\nR = {R!r}\n"
        if chamfer > 0:
            text += f"chamfer = {chamfer!r}\nchamfer_angle = {angle!r}\n"
    return text


def close(a, b, rel, floor=1.0):
    return abs(a - b) <= rel * max(floor, abs(a), abs(b))


def assert_runs_equal(row, pair):
    """The same run: outcome, steps, states and events; poses and forces to round-off."""
    assert row["summary"]["outcome"] == pair["summary"]["outcome"]
    assert close(row["summary"]["peak_fz"], pair["summary"]["peak_fz"], 1e-7)
    assert len(row["steps"]) == len(pair["steps"])
    for a, b in zip(row["steps"], pair["steps"]):
        assert sorted(pair_name(s) for s in a["state"]["active"]) == sorted(b["state"]["active"])
        assert a["state"]["mode"] == b["state"]["mode"]
        assert a["sliding"] == b["sliding"]
        assert (a["event"] is None) == (b["event"] is None)
        for key in ("depth", "offset"):
            assert close(a[key], b[key], 1e-9)
        assert abs(a["theta"] - b["theta"]) <= 1e-10
        scale = 1 + abs(b["wrench"]["fx"]) + abs(b["wrench"]["fz"] or 0)
        for key in ("fx", "fz"):
            if b["wrench"][key] is not None:
                assert abs(a["wrench"][key] - b["wrench"][key]) <= 1e-6 * scale
        forces = {pair_name(f["site"]): f["normal"] for f in a["forces"]}
        for f in b["forces"]:
            if f["normal"] is not None:
                assert abs(forces[f["site"]] - f["normal"]) <= 1e-6 * scale


WORKED = dict(mu=0.2, r1=5.0, r2=5.0, sp=30.0, sh=30.02, R1=5.025, R2=5.025)


@pytest.mark.parametrize("chamfer,flags,run", [
    (0.5, ["--compliance", "10,1e4,50", "--error", "0.3,0.002", "--depth-max", "12", "--steps", "60"], "worked"),
    (0.0, ["--compliance", "20,1e5,0", "--error", "-0.01,-0.003", "--depth-max", "10", "--steps", "120"], "inner"),
    (0.5, ["--compliance", "10,1e5,1000", "--error", "-10,0.01", "--depth-max", "12"], "jam"),
])
def test_two_pegs_insert_through_parts_as_the_pair_options(tmp_path, chamfer, flags, run):
    parts = tmp_path / "pair.toml"
    parts.write_text(pair_toml(chamfer=chamfer, **WORKED))
    pair_flags = ["--mu", "0.2", "--d", "10", "--sp", "30", "--sh", "30.02", "--D", "10.05"]
    if chamfer > 0:
        pair_flags += ["--chamfer", str(chamfer)]
    pair = cli_json("insert", *pair_flags, *flags, "--json", "-")
    row = cli_json("insert", "--parts", parts, *flags, "--json", "-")
    assert_runs_equal(row, pair)
    if run == "jam":
        assert pair["summary"]["outcome"] != "inserted"
    assert row["input"]["parts"]["holes"][0]["chamfer"] == chamfer
    assert "note" not in row["input"]["parts"]  # the insertion uses the chamfers


@pytest.mark.parametrize("seed", range(6))
def test_two_pegs_insert_through_parts_on_random_pairs(tmp_path, seed):
    rnd = random.Random(seed)
    r1, r2, sp = rnd.uniform(4, 6), rnd.uniform(4, 6), rnd.uniform(20, 40)
    c1, c2 = rnd.uniform(0.005, 0.05), rnd.uniform(0.005, 0.05)
    g = dict(mu=rnd.uniform(0.1, 0.4), r1=r1, r2=r2, sp=sp, sh=sp + rnd.uniform(-0.9, 0.9) * (c1 + c2),
             R1=r1 + c1, R2=r2 + c2)
    chamfer = rnd.uniform(0.2, 1.0)
    parts = tmp_path / "pair.toml"
    parts.write_text(pair_toml(chamfer=chamfer, **g))
    theta0 = rnd.choice((-1, 1)) * rnd.uniform(1e-4, 5e-3)
    lc = rnd.uniform(0, 60)
    eps0 = rnd.uniform(-0.8, 0.8) * chamfer - lc * theta0
    flags = ["--compliance", f"{rnd.uniform(1, 100)!r},{10 ** rnd.uniform(2, 5)!r},{lc!r}",
             "--error", f"{eps0!r},{theta0!r}", "--depth-max", "8", "--steps", "40", "--json", "-"]
    pair = cli_json("insert", "--mu", repr(g["mu"]), "--r1", repr(r1), "--r2", repr(r2), "--sp", repr(sp),
                    "--sh", repr(g["sh"]), "--R1", repr(g["R1"]), "--R2", repr(g["R2"]),
                    "--chamfer", repr(chamfer), *flags)
    assert_runs_equal(cli_json("insert", "--parts", parts, *flags), pair)


def test_two_pegs_design_through_parts_as_the_pair_options(tmp_path):
    parts = tmp_path / "pair.toml"
    parts.write_text(pair_toml(chamfer=0.5, **WORKED))
    flags = ["--error-box", "-0.3:0.3,-0.002:0.002", "--mu-range", "0.15:0.25", "--bounds",
             "KX=1:100,KTHETA=1e2:1e5,LC=0:60", "--depth-max", "6", "--steps", "30", "--box-points", "2",
             "--json", "-"]
    pair = cli_json("design", "--D", "10.05", "--chamfer", "0.5", *flags)
    row = cli_json("design", "--parts", parts, *flags)
    assert row["feasible"] == pair["feasible"]
    for key in ("kx", "ktheta", "lc"):
        assert close(row["compliance"][key], pair["compliance"][key], 1e-6)
    assert close(row["peak_fz"], pair["peak_fz"], 1e-6)
    assert row["worst"]["outcome"] == pair["worst"]["outcome"]
    assert "parts" in row["input"] and "geometry" not in row["input"]


def test_python_insert_and_design_with_parts_equal_the_cli():
    run = dict(compliance=(10, 1e5, 20), error=(-0.09, 0.005), depth_max=8, steps=50)
    assert dualpeg.insert(parts=THREE_PINS, **run) == cli_json(
        "insert", "--parts", THREE_PINS, "--compliance", "10,1e5,20", "--error", "-0.09,0.005",
        "--depth-max", "8", "--steps", "50", "--json", "-")
    box = dict(error_box=((-0.01, 0.01), (-0.002, 0.002)), mu_range=(0.2, 0.2), mu_points=1, depth_max=5,
               steps=20, box_points=2, bounds={"kx": (1, 100), "ktheta": (1e3, 1e4), "lc": (0, 0)},
               global_evaluations=6, local_evaluations=4, reference_points=2)
    got = dualpeg.design(parts=THREE_PINS, **box)
    want = cli_json("design", "--parts", THREE_PINS, "--error-box", "-0.01:0.01,-0.002:0.002", "--mu-range",
                    "0.2:0.2", "--mu-points", "1", "--depth-max", "5", "--steps", "20", "--box-points", "2",
                    "--bounds", "KX=1:100,KTHETA=1e3:1e4,LC=0:0", "--global-evaluations", "6",
                    "--local-evaluations", "4", "--reference-points", "2", "--json", "-")
    for d in (got, want):  # timings differ
        for run_ in d["solvers"] + [d["reference"]]:
            run_.pop("seconds")
    assert got == want


@pytest.mark.parametrize("args,needle", [
    (["insert", "--parts", THREE_PINS, "--chamfer", "0.5", "--compliance", "10,1e4,0", "--depth-max", "5"],
     "--chamfer goes with the dual-peg options"),
    (["insert", "--parts", THREE_PINS, "--D", "10", "--compliance", "10,1e4,0", "--depth-max", "5"],
     "--parts holds the pegs"),
    (["insert", "--parts", THREE_PINS, "--compliance", "10,1e4,0", "--error", "0.5,0", "--depth-max", "5"],
     "does not enter"),
    (["design", "--parts", THREE_PINS, "--chamfer", "0.5", "--error-box", "0:0,0:0", "--mu-range", "0.2:0.2",
      "--bounds", "KX=1:2,KTHETA=1e3:1e4,LC=0:0", "--depth-max", "5"], "--chamfer goes with the dual-peg options"),
])
def test_cli_row_insertion_misuse(tmp_path, args, needle):
    out = tmp_path / "out.json"
    message, status = cli_error(*args, "--json", out)
    assert status == 2 and needle in message, message
    assert not out.exists()


def test_bad_parts_file_refused_by_insert_and_design(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("mu = 0.2\n[[peg]]\nx = 0.0\nr = 3.0\n[[hole]]\nx = 0.0\nR = 2.9\n")
    message, status = cli_error("insert", "--parts", bad, "--compliance", "10,1e4,0", "--depth-max", "5")
    assert status == 2 and "hole1.R" in message, message
    with pytest.raises(ValueError, match="hole1.R"):
        dualpeg.insert(parts=bad, compliance=(10, 1e4, 0), depth_max=5)


@pytest.mark.parametrize("call,needle", [
    (lambda: dualpeg.insert(parts=THREE_PINS, D=10, compliance=(10, 1e4, 0), depth_max=5), "without D"),
    (lambda: dualpeg.insert(parts=THREE_PINS, chamfer=0.2, compliance=(10, 1e4, 0), depth_max=5),
     "without chamfer"),
    (lambda: dualpeg.insert(parts=3, compliance=(10, 1e4, 0), depth_max=5), "parts must be a file name"),
    (lambda: dualpeg.insert(parts=THREE_PINS, compliance=(10, 1e4, 0), depth_max=5, steps=0), "steps"),
    (lambda: dualpeg.design(parts=THREE_PINS, chamfer_angle=30, error_box=((0, 0), (0, 0)), mu_range=(0.2, 0.2),
                            bounds={"kx": (1, 2), "ktheta": (1, 2), "lc": (0, 0)}, depth_max=5),
     "without chamfer_angle"),
])
def test_python_row_insertion_misuse(call, needle):
    with pytest.raises(ValueError) as e:
        call()
    assert needle in str(e.value), str(e.value)


def test_envelope_through_parts_equals_the_pair_options(tmp_path):
    """`envelope --parts` (two pegs as the paper's geometry) equals the dual-peg options, the
    hole offsets and P's origin left where the file puts them; other counts refused."""
    parts = tmp_path / "pair.toml"
    shifted = pair_toml(chamfer=0.3, mu=0.2, r1=5.0, r2=4.0, sp=30.0, sh=29.98, R1=5.025, R2=4.03)
    parts.write_text(shifted.replace("x = -15.0\n", "x = -14.0\n").replace("x = 15.0\n", "x = 16.0\n")
                     .replace("x = -14.99\n", "x = -13.99\n").replace("x = 14.99\n", "x = 15.99\n"))
    flags = ["--mode", "three-point-outer", "--k-range", "0:2", "--samples", "21", "--json", "-"]
    pair = cli_json("envelope", "--mu", "0.2", "--l", "5", "--r1", "5", "--r2", "4", "--sp", "30", "--sh", "29.98",
                    *flags)
    row = cli_json("envelope", "--parts", parts, "--depth", "5", *flags)
    for d in (pair, row):
        d.pop("solvers", None)  # timings
    assert row == pair
    got = dualpeg.envelope("three-point-outer", parts=parts, depth=5, k_range=(0, 2), samples=21)
    want = dualpeg.envelope("three-point-outer", dualpeg.Geometry(mu=0.2, l=5, r1=5, r2=4, sp=30, sh=29.98),
                            k_range=(0, 2), samples=21)
    for d in (got, want):
        d.pop("solvers", None)
    g, w = got.pop("geometry"), want.pop("geometry")
    assert [getattr(g, k) for k in ("mu", "l", "r1", "r2", "sp", "sh")] == [getattr(w, k) for k in
                                                                             ("mu", "l", "r1", "r2", "sp", "sh")]
    for key in ("x", "upper_min", "upper_max", "lower_guard"):  # NaN outside the strip
        assert repr(list(got[key])) == repr(list(want[key])), key
    assert got["outer_area"] == want["outer_area"]
    message, status = cli_error("envelope", "--mode", "three-point-outer", "--parts", THREE_PINS, "--depth", "5",
                                "--k-range", "0:2")
    assert status == 2 and "peg" in message and "two pegs" in message, message
    message, status = cli_error("envelope", "--mode", "three-point-outer", "--parts", parts, "--k-range", "0:2")
    assert status == 2 and "needs --depth" in message, message
    with pytest.raises(ValueError, match="parts needs depth"):
        dualpeg.envelope("three-point-outer", parts=parts, k_range=(0, 2))
