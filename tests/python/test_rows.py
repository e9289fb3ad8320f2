"""Any number of pegs through --parts (issue 23): `states` and `wedge`.

* N = 2: the output through --parts equals the dual-peg options' output, the
  sites mapped (peg1.left = left.outer, peg1.right = left.inner, peg2.left =
  right.inner, peg2.right = right.outer), on the golden set's states cases and
  on random parts. The two go through different code (row.cpp against
  states.cpp / state_wedging.cpp).
* N = 1 is Whitney's single peg: the largest tilt at a depth satisfies the
  two-point pose written by hand below, and the state wedges exactly when the
  engagement and the tilt are inside the cones (Whitney 1982, the chord rule).
* The Python module equals the command; bad parts are refused naming the entry.
"""
import math
import os
import random

import pytest

import dualpeg
from conftest import SOURCE_DIR, cli_error, cli_json, run_cli

THREE_PINS = os.path.join(SOURCE_DIR, "geometries", "parts", "three-pins.toml")
PAIR_OF = {"peg1.left": "left.outer", "peg1.right": "left.inner", "peg2.left": "right.inner",
           "peg2.right": "right.outer"}


def pair_name(site):
    peg, flank, level = site.split(".")
    return f"{PAIR_OF[peg + '.' + flank]}.{level}"


def parts_toml(mu, pegs, holes):
    """A parts file's text from numbers (repr: every digit of the double kept)."""
    text = f"mu = {mu!r}\n"
    for x, r in pegs:
        text += f"[[peg]]\nx = {x!r}\nr = {r!r}\n"
    for x, R in holes:
        text += f"[[hole]]\nx = {x!r}\nR = {R!r}\n"
    return text


def pair_parts(tmp_path, g, name="pair.toml"):
    """The two pegs of a states JSON's "geometry" as a parts file: pegs at ∓Sp/2,
    holes at ∓Sh/2 (row.hpp: row_of)."""
    path = tmp_path / name
    path.write_text(parts_toml(g["mu"], [(-g["sp"] / 2, g["r1"]), (g["sp"] / 2, g["r2"])],
                               [(-g["sh"] / 2, g["R1"]), (g["sh"] / 2, g["R2"])]))
    return path


def extent(g):
    return g["sh"] + g["R1"] + g["R2"]


def assert_tilt_equal(row, pair, ext):
    assert row["tilt"] == pair["tilt"]
    assert row["limit"] == pair["limit"]
    # Two algorithms for the same root: round-off apart (test_row.cpp measures
    # 1.5e-10 of θ at issue 20's narrow window, 1e-12 elsewhere).
    assert abs(row["theta_max"] - pair["theta_max"]) <= 1e-9 * max(abs(pair["theta_max"]), 1e-12)
    assert abs(row["offset"] - pair["offset"]) <= 1e-9 * ext
    assert sorted(pair_name(s) for s in row["active"]) == pair["active"]
    assert row["mode"] == pair["mode"]
    if pair["mode"] is not None:
        assert row["name"].startswith(pair["name"] + ": ")
    assert row["wedging"]["possible"] == pair["wedging"]["possible"]


def assert_states_equal(row, pair):
    ext = extent(pair["geometry"])
    assert row["depth"] == pair["depth"]
    for r, p in zip(row["tilts"], pair["tilts"], strict=True):
        assert_tilt_equal(r, p, ext)
    assert ("fit" in row) == ("fit" in pair)
    if "fit" in pair:
        f, q = row["fit"], pair["fit"]
        assert (f["tilt"], f["empty"], f["in_hole"]) == (q["tilt"], q["empty"], q["in_hole"])
        assert abs(f["lo"] - q["lo"]) <= 1e-9 * ext and abs(f["hi"] - q["hi"]) <= 1e-9 * ext
        assert sorted(map(pair_name, f["at_lo"])) == q["at_lo"]
        assert sorted(map(pair_name, f["at_hi"])) == q["at_hi"]
    assert ("forming" in row) == ("forming" in pair)
    if "forming" in pair:
        f, q = row["forming"], pair["forming"]
        assert (f["tilt"], f["exists"], f["mode"]) == (q["tilt"], q["exists"], q["mode"])
        if q["exists"]:
            assert abs(f["depth"] - q["depth"]) <= 1e-9 * max(1.0, q["depth"])
            assert abs(f["offset"] - q["offset"]) <= 1e-9 * ext
            assert sorted(map(pair_name, f["active"])) == q["active"]
            assert f["wedging"]["possible"] == q["wedging"]["possible"]


# The golden set's states cases (tests/golden/golden.py), without their outputs.
GOLDEN_STATES = [
    ["--D", "10.05", "--depth", "5", "--tilt", "0.004"],
    ["--D", "10.05", "--depth", "5"],
]


@pytest.mark.parametrize("args", GOLDEN_STATES)
def test_two_pegs_through_parts_equal_the_pair_options(tmp_path, args):
    pair = cli_json("states", *args, "--json", "-")
    depth_at = args.index("--depth")
    rest = args[depth_at:]
    row = cli_json("states", "--parts", pair_parts(tmp_path, pair["geometry"]), *rest, "--json", "-")
    assert_states_equal(row, pair)


def test_two_pegs_sweep_through_parts_equals_the_pair_options(tmp_path):
    pair = cli_json("states", "--D", "10.05", "--depth-range", "0.5:12", "--samples", "20", "--json", "-")
    row = cli_json("states", "--parts", pair_parts(tmp_path, pair["geometry"]), "--depth-range", "0.5:12",
                   "--samples", "20", "--json", "-")
    assert row["depth_range"] == pair["depth_range"]
    ext = extent(pair["geometry"])
    for r, p in zip(row["samples"], pair["samples"], strict=True):
        assert r["depth"] == p["depth"]
        for rt, pt in zip(r["tilts"], p["tilts"], strict=True):
            assert_tilt_equal(rt, pt, ext)


def random_pair(rnd):
    """Random real parts: radii 1..8, clearances 1e-4..3e-2 of the radius, a
    pitch error within the clearances (the pegs fit untilted)."""
    r1, r2 = rnd.uniform(1, 8), rnd.uniform(1, 8)
    R1, R2 = r1 * (1 + 10 ** rnd.uniform(-4, -1.5)), r2 * (1 + 10 ** rnd.uniform(-4, -1.5))
    sp = (r1 + r2) * rnd.uniform(1.2, 4)
    sh = sp + rnd.uniform(-0.9, 0.9) * ((R1 - r1) + (R2 - r2))
    return dict(mu=round(rnd.uniform(0.05, 0.6), 3), r1=r1, r2=r2, sp=sp, sh=sh, R1=R1, R2=R2)


def pair_options(g):
    """The dual-peg options of the same parts, every digit kept."""
    return [a for k in ("mu", "r1", "r2", "sp", "sh", "R1", "R2") for a in (f"--{k}", repr(g[k]))]


@pytest.mark.parametrize("seed", range(12))
def test_two_pegs_through_parts_equal_the_pair_options_on_random_parts(tmp_path, seed):
    rnd = random.Random(seed)
    g = random_pair(rnd)
    ext = g["sh"] + g["R1"] + g["R2"]
    depth = rnd.uniform(0.05, 2) * (g["r1"] + g["r2"])
    tilt = rnd.uniform(-1, 1) * ((g["R1"] - g["r1"]) + (g["R2"] - g["r2"])) / depth
    args = ["--depth", repr(depth), "--tilt", repr(tilt)]
    pair = cli_json("states", *pair_options(g), *args, "--json", "-")
    path = pair_parts(tmp_path, g)
    row = cli_json("states", "--parts", path, *args, "--json", "-")
    assert extent(pair["geometry"]) == pytest.approx(ext)
    assert_states_equal(row, pair)
    # wedge --parts: the reached state's contacts and the exact test, the same verdict.
    w = cli_json("wedge", "--parts", path, "--depth", repr(depth), "--json", "-")
    for wt, pt in zip(w["tilts"], pair["tilts"], strict=True):
        assert wt["possible"] == pt["wedging"]["possible"]
        assert sorted(pair_name(c["site"]) for c in wt["contacts"]) == pt["active"]
        if wt["possible"]:
            assert len(wt["witness"]) == len(wt["contacts"])


def single_peg(tmp_path, r, R, mu):
    path = tmp_path / "one.toml"
    path.write_text(parts_toml(mu, [(0.0, r)], [(0.0, R)]))
    return path


def test_one_peg_is_whitneys_two_point_contact(tmp_path):
    # By hand (tests/states/test_row.cpp derives it): in the two-point state of
    # tilt "+" (right tip on the wall, left mouth edge on the flank) the depth
    # of P's origin is l = (2R cos θ − r (1 + cos² θ)) / sin θ, and the mouth
    # contact's height along the peg is Whitney's L = (2R − 2r cos θ) / sin θ.
    # The state wedges exactly when L ≤ μ d and θ ≤ atan μ + atan(L/d), d = 2r.
    r, R, mu = 5.0, 5.05, 0.25
    path = single_peg(tmp_path, r, R, mu)
    seen = set()
    for depth in [1.0, 1.5, 2.0, 2.4, 2.6, 3.0, 5.0, 8.0]:   # deeper than l² = 2r(R − r): contact first
        st = cli_json("states", "--parts", path, "--depth", repr(depth), "--json", "-")
        plus, minus = st["tilts"]
        th = plus["theta_max"]
        assert plus["limit"] == "contact" and minus["limit"] == "contact"
        c, s = math.cos(th), math.sin(th)
        assert (2 * R * c - r * (1 + c * c)) / s == pytest.approx(depth, rel=1e-9)
        assert minus["theta_max"] == pytest.approx(-th, rel=1e-9)
        assert plus["active"] == ["peg1.left.mouth", "peg1.right.tip"]
        assert minus["active"] == ["peg1.left.tip", "peg1.right.mouth"]
        assert plus["mode"] is None
        assert plus["name"] == "peg1's own two-point contact (peg1.left.mouth + peg1.right.tip)"
        L, d = (2 * R - 2 * r * c) / s, 2 * r
        hand = L <= mu * d and th <= math.atan(mu) + math.atan(L / d)
        assert plus["wedging"]["possible"] == hand
        seen.add(hand)
        # wedge --parts: the mouth contact's height is L.
        w = cli_json("wedge", "--parts", path, "--depth", repr(depth), "--json", "-")
        mouth = next(k for k in w["tilts"][0]["contacts"] if k["site"] == "peg1.left.mouth")
        assert -mouth["z"] == pytest.approx(L, rel=1e-9)
        assert w["tilts"][0]["possible"] == hand
    assert seen == {True, False}   # both verdicts are reached


@pytest.mark.parametrize("cli,py", [
    (["--depth", "2"], dict(depth=2)),
    (["--depth", "2", "--tilt", "0.001"], dict(depth=2, tilt=0.001)),
    (["--depth-range", "0.5:6", "--samples", "12"], dict(depth_range=(0.5, 6), samples=12)),
])
def test_python_parts_equals_cli(cli, py):
    assert dualpeg.states(parts=THREE_PINS, **py) == cli_json("states", "--parts", THREE_PINS, *cli,
                                                               "--json", "-")


def test_python_wedging_parts_equals_cli():
    assert dualpeg.wedging(parts=THREE_PINS, depth=2) == cli_json("wedge", "--parts", THREE_PINS,
                                                                  "--depth", "2", "--json", "-")


def test_three_pins_reach_a_state_of_their_own():
    st = cli_json("states", "--parts", THREE_PINS, "--depth", "2", "--json", "-")
    assert st["parts"]["note"].startswith("the holes' chamfers are not used")
    for t in st["tilts"]:
        assert t["mode"] is None  # no paper mode for three pegs
        assert len(t["active"]) >= 2
        assert set(t["bound"]) <= set(t["active"])


BAD = "mu = 0.2\n[[peg]]\nx = 0.0\nr = 3.0\n[[peg]]\nx = 9.0\n[[hole]]\nx = 0.0\nR = 3.02\n[[hole]]\nx = 9.0\nR = 2.1\n"


def test_bad_parts_are_refused_naming_the_entry(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(BAD)
    out = tmp_path / "out.json"
    for cmd in (["states", "--depth", "2"], ["wedge", "--depth", "2"]):
        message, status = cli_error(*cmd, "--parts", bad, "--json", out)
        assert status == 2 and "peg2.r" in message, message
        assert not out.exists()
    with pytest.raises(ValueError, match="peg2.r"):
        dualpeg.states(parts=bad, depth=2)
    with pytest.raises(ValueError, match="peg2.r"):
        dualpeg.wedging(parts=bad, depth=2)


@pytest.mark.parametrize("args,needle", [
    (["states", "--parts", THREE_PINS, "--mu", "0.3", "--depth", "2"], "--parts holds the pegs"),
    (["states", "--parts", THREE_PINS, "--D", "10", "--depth", "2"], "--parts holds the pegs"),
    (["wedge", "--parts", THREE_PINS], "wedge --parts needs --depth"),
    (["wedge", "--parts", THREE_PINS, "--depth", "-1"], "--depth must be > 0"),
    (["wedge", "--depth", "2"], "give either --contacts FILE or --parts FILE --depth L"),
    (["wedge", "--contacts", "x.toml", "--parts", THREE_PINS, "--depth", "2"],
     "give either --contacts FILE or --parts FILE --depth L"),
])
def test_cli_parts_misuse(args, needle):
    message, status = cli_error(*args)
    assert status == 2 and needle in message, message


@pytest.mark.parametrize("call,needle", [
    (lambda: dualpeg.states(parts=b"x.toml", depth=2), "parts must be a file name"),
    (lambda: dualpeg.states(parts="x\0.toml", depth=2), "without a NUL"),
    (lambda: dualpeg.states(parts=3, depth=2), "parts must be a file name"),
    (lambda: dualpeg.states(parts=THREE_PINS, D=10, depth=2), "parts holds the pegs"),
    (lambda: dualpeg.states(parts=THREE_PINS, depth=True), "depth must be a real number"),
    (lambda: dualpeg.states(parts=THREE_PINS, depth=float("nan")), "depth must be > 0"),
    (lambda: dualpeg.wedging(parts=THREE_PINS), "parts needs depth"),
    (lambda: dualpeg.wedging(parts=THREE_PINS, depth=-2), "depth must be > 0"),
    (lambda: dualpeg.wedging("x.toml", parts=THREE_PINS, depth=2), "not both"),
    (lambda: dualpeg.wedging(), "give contacts"),
    (lambda: dualpeg.states(parts=THREE_PINS, depth=1e300), "out of scale"),
    (lambda: dualpeg.states(D=10.05, depth=1e300), "l/r = 2e+299"),  # the pair's geometry check (l = depth)
    (lambda: dualpeg.wedging(parts=THREE_PINS, depth=1e-300), "out of scale"),
])
def test_python_parts_misuse(call, needle):
    with pytest.raises(ValueError, match=None) as e:
        call()
    assert needle in str(e.value), str(e.value)


def test_missing_parts_file(tmp_path):
    message, status = cli_error("states", "--parts", tmp_path / "none.toml", "--depth", "2")
    assert status == 2 and "none.toml" in message, message
    run_cli("states", "--parts", THREE_PINS, "--depth", "2")   # and the good file runs
