"""`diagram --parts F --depth L` (issue 23): the jamming diagram of the state a row reaches.

* N = 2: through --parts the lines (slope, intercept, x within 1e-9), the region
  and the wedging verdicts equal `diagram --mode auto` with the dual-peg
  options, on the golden set's diagram-auto case and on random parts. The two go
  through different code (row.cpp and row_diagram.cpp's placement against
  states.cpp, contacts.cpp and mode_line). Where the dual-peg diagram refuses a
  state that is not a paper mode, its line is `states`' (state_line) and
  --parts gives that line.
* Three pins: a two-contact state's lines written by hand below from the parts
  file's numbers: the 3x2 equilibrium system of the two normal forces,
  eliminated.
* classify --parts: the same verdicts, X, Y and margins as the pair's options
  (N = 2), and for three pins the verdict of the hand lines.
* dualpeg.diagram(parts=..., depth=...) equals the command.
* Misuse is refused (exit 2, a message naming the option or the state, no file;
  ValueError in Python).
"""
import json
import random

import pytest

import dualpeg
from conftest import SOURCE_DIR, cli_error, cli_json, run_cli
from test_rows import THREE_PINS, pair_name, pair_options, pair_parts, random_pair

TOL = 1e-9


def close(a, b):
    return abs(a - b) <= TOL * max(1.0, abs(b))


def assert_line_equal(row, pair):
    assert row["tilt"] == pair["tilt"]
    assert row.get("vertical", False) == pair.get("vertical", False)
    assert row["jam_side"] == pair["jam_side"]
    keys = ["x"] if pair.get("vertical") else ["slope", "intercept", "x_min", "x_max"]
    for k in keys:
        a, b = row[k], pair[k]
        if isinstance(b, str):   # "inf" / "-inf"
            assert a == b, k
        else:
            assert close(a, b), (k, a, b)


def assert_region_equal(row, pair):
    assert row["bounded"] == pair["bounded"] and row["empty"] == pair["empty"]
    assert len(row["vertices"]) == len(pair["vertices"])
    for (x, y), (u, v) in zip(sorted(row["vertices"]), sorted(pair["vertices"]), strict=True):
        assert close(x, u) and close(y, v)


def assert_wedging_equal(row, pair):
    assert row["possible"] == pair["possible"]
    assert row["contacts"] == pair["contacts"] == "exact"
    for r, p in zip(row["tilts"], pair["tilts"], strict=True):
        assert r["tilt"] == p["tilt"] and r["possible"] == p["possible"]
        assert [pair_name(w["site"]) for w in r["witness"]] == [w["site"] for w in p["witness"]]


def assert_diagram_equal(row, pair):
    assert row["mode"] == pair["mode"]
    assert row["r"] == pytest.approx(pair["geometry"]["r"], rel=1e-15)
    assert row["ratios"] == pair["ratios"]
    for r, p in zip(row["lines"], pair["lines"], strict=True):
        assert_line_equal(r, p)
    assert_region_equal(row["region"], pair["region"])
    assert_wedging_equal(row["wedging"], pair["wedging"])
    # The state: the pair's text is "at depth L, tilt s: NAME", the row's adds ": SITES".
    assert row["state"].startswith(pair["state"] + ": ")


def with_holes(pair_json):
    g = dict(pair_json["geometry"])
    g.update(pair_json["holes"])
    return g


@pytest.mark.parametrize("sign", ["+", "-"])
def test_golden_diagram_auto_through_parts(tmp_path, sign):
    pair = cli_json("diagram", "--D", "10.05", "--tilt-sign", sign, "--json", "-")
    g = with_holes(pair)
    row = cli_json("diagram", "--parts", pair_parts(tmp_path, g), "--depth", repr(g["l"]),
                   "--tilt-sign", sign, "--json", "-")
    assert_diagram_equal(row, pair)
    assert row["tilt"] == sign and row["depth"] == g["l"]
    # The lines' sites are the mode's, the other tilt's mirrored (peg1.left <-> peg2.right, ...).
    assert sorted(map(pair_name, row["lines"][0]["sites"])) == ["left.outer.mouth", "right.outer.tip"]
    assert sorted(map(pair_name, row["lines"][1]["sites"])) == ["left.outer.tip", "right.outer.mouth"]


def test_golden_diagram_auto_text_and_csv_through_parts(tmp_path):
    pair = cli_json("diagram", "--D", "10.05", "--json", "-")
    path = pair_parts(tmp_path, with_holes(pair))
    text = run_cli("diagram", "--parts", path, "--depth", "5").stdout
    # The pair's line texts, the sites added after the tilt sign.
    assert "  tilt + (peg1.left.mouth + peg2.right.tip): Y = -1.3 X +2.5   for -5 <= X <= 5\n" in text
    assert "  tilt - (peg1.left.tip + peg2.right.mouth): Y = -1.3 X -2.5   for -5 <= X <= 5\n" in text
    assert "  slide region: 4 vertices, area 50\n" in text
    assert "wedging possible at this depth" in text
    assert (run_cli("diagram", "--parts", path, "--depth", "5", "--csv", "-").stdout ==
            run_cli("diagram", "--D", "10.05", "--csv", "-").stdout)


@pytest.mark.parametrize("seed", range(16))
def test_two_pegs_through_parts_equal_the_pair_options_on_random_parts(tmp_path, seed):
    rnd = random.Random(1000 + seed)
    g = random_pair(rnd)
    depth = rnd.uniform(0.05, 2) * (g["r1"] + g["r2"])
    sign = rnd.choice("+-")
    path = pair_parts(tmp_path, g)
    args = ["--tilt-sign", sign, "--json", "-"]
    pair = run_cli("diagram", *pair_options(g), "--l", repr(depth), *args, check=False)
    row = run_cli("diagram", "--parts", path, "--depth", repr(depth), *args, check=False)
    if pair.returncode == 0:
        assert row.returncode == 0, row.stderr
        assert_diagram_equal(json.loads(row.stdout), json.loads(pair.stdout))
        return
    # Not a paper mode: the dual-peg diagram refuses it; `states` gives its line.
    assert pair.returncode == 2 and "not one of the paper's modes" in pair.stderr
    st = cli_json("states", *pair_options(g), "--depth", repr(depth), "--json", "-")
    chosen = st["tilts"][0 if sign == "+" else 1]
    if chosen["line"] is None:   # no contact, or more than two sites
        assert row.returncode == 2, row.stdout
        return
    assert row.returncode == 0, row.stderr
    r = json.loads(row.stdout)
    assert r["mode"] is None and "ratios" not in r
    assert_line_equal(r["lines"][0 if sign == "+" else 1], chosen["line"])
    assert sorted(map(pair_name, r["lines"][0 if sign == "+" else 1]["sites"])) == chosen["active"]


def test_random_pairs_reach_both_kinds_of_state(tmp_path):
    # The test above must see paper modes and other states, or it tests half.
    kinds = set()
    for seed in range(16):
        rnd = random.Random(1000 + seed)
        g = random_pair(rnd)
        depth = rnd.uniform(0.05, 2) * (g["r1"] + g["r2"])
        sign = rnd.choice("+-")
        st = cli_json("states", *pair_options(g), "--depth", repr(depth), "--json", "-")
        kinds.add(st["tilts"][0 if sign == "+" else 1]["mode"] is not None)
    assert kinds == {True, False}


# The paper's three- and four-point states need two pairs of sites to close at
# one pose; the exact kinematics reach them only on special parts (measure
# zero), so their ties and --k through a row are tested in the library
# (tests/states/test_row_diagram.cpp: row_state_diagram against mode_line).


# --- three pins, by hand ---

def hand_line(sites, pegs, depth, mu, r):
    """The sliding line of two contacts, written out. Contact i at (x_i, z_i) in P
    (x = peg x -/+ r on the left/right flank, z = 0 at the tip, -depth at the
    mouth), normal n_i = +1 on a left flank, -1 on a right one, friction mu*f_i
    upward (-z). Balance with the wrench (Fx, Fz, M) at P's origin, moment
    z*Fx - x*Fz:
        n1 f1 + n2 f2                               = -Fx
        -mu f1 - mu f2                              = -Fz
        (z1 n1 + mu x1) f1 + (z2 n2 + mu x2) f2     = -M
    At Fz = 1: f1 + f2 = 1/mu, and from the first row (n1 != n2)
        f1 = (-X - n2/mu) / (n1 - n2),  f2 = 1/mu - f1,
    so Y = M/r = -(a1 f1 + a2 f2)/r with a_i = z_i n_i + mu x_i, linear in X."""
    (x1, z1, n1), (x2, z2, n2) = [contact(s, pegs, depth) for s in sites]
    assert n1 != n2
    a1, a2 = z1 * n1 + mu * x1, z2 * n2 + mu * x2

    def Y(X):
        f1 = (-X - n2 / mu) / (n1 - n2)
        f2 = 1 / mu - f1
        return -(a1 * f1 + a2 * f2) / r
    return Y(1) - Y(0), Y(0)    # slope, intercept


def contact(site, pegs, depth):
    peg, flank, level = site.split(".")
    x, r = pegs[int(peg[3:]) - 1]
    return (x - r if flank == "left" else x + r, 0.0 if level == "tip" else -depth,
            1.0 if flank == "left" else -1.0)


def mirror(site, n):
    peg, flank, level = site.split(".")
    return f"peg{n + 1 - int(peg[3:])}.{'right' if flank == 'left' else 'left'}.{level}"


THREE_PEGS = [(-12.0, 3.0), (0.0, 2.5), (9.0, 2.0)]   # geometries/parts/three-pins.toml


@pytest.mark.parametrize("depth,sign", [(1.0, "+"), (1.0, "-"), (4.0, "+"), (3.0, "-")])
def test_three_pins_lines_by_hand(depth, sign):
    d = cli_json("diagram", "--parts", THREE_PINS, "--depth", repr(depth), "--tilt-sign", sign, "--json", "-")
    st = cli_json("states", "--parts", THREE_PINS, "--depth", repr(depth), "--json", "-")
    chosen = 0 if sign == "+" else 1
    active = st["tilts"][chosen]["active"]
    assert len(active) == 2 and d["mode"] is None and "ratios" not in d
    mu, r = 0.2, (3.0 + 2.5 + 2.0) / 3
    assert d["r"] == pytest.approx(r, rel=1e-15)
    # The chosen tilt's line is the state's sites, the other tilt's their mirror image.
    assert d["lines"][chosen]["sites"] == active
    assert sorted(d["lines"][1 - chosen]["sites"]) == sorted(mirror(s, 3) for s in active)
    for line in d["lines"]:
        slope, intercept = hand_line(line["sites"], THREE_PEGS, depth, mu, r)
        assert line["slope"] == pytest.approx(slope, rel=1e-12, abs=1e-12)
        assert line["intercept"] == pytest.approx(intercept, rel=1e-12, abs=1e-12)
        # The jam side: a wrench held with friction below its limit, mu' = mu (1 - 1e-6),
        # balances on the line of mu' instead; at X = 0 that line is above or below.
        _, held = hand_line(line["sites"], THREE_PEGS, depth, mu * (1 - 1e-6), r)
        assert line["jam_side"] == ("above" if held > intercept else "below")
        # Both forces >= 0 on the line: f1, f2 in [0, 1/mu] gives X in [-1/mu, 1/mu] when n1 = -n2.
        assert (line["x_min"], line["x_max"]) == pytest.approx((-1 / mu, 1 / mu), rel=1e-12)
    # The region's vertices lie on the lines or on X = +-1/mu, and it is the slide side of both.
    for X, Y in d["region"]["vertices"]:
        on = [abs(abs(X) - 1 / mu) < 1e-9] + [abs(Y - (l["slope"] * X + l["intercept"])) < 1e-9
                                              for l in d["lines"]]
        assert sum(on) >= 2
    # The wedging verdicts are `wedge --parts`' (the exact contacts of each tilt's state).
    w = cli_json("wedge", "--parts", THREE_PINS, "--depth", repr(depth), "--json", "-")
    assert [t["possible"] for t in d["wedging"]["tilts"]] == [t["possible"] for t in w["tilts"]]
    assert d["other_tilt_state"] == st["tilts"][1 - chosen]["name"]
    assert d["other_tilt_drawn"] == (sorted(st["tilts"][1 - chosen]["active"]) ==
                                     sorted(d["lines"][1 - chosen]["sites"]))


# --- misuse ---

def refusal(*args):
    message, status = cli_error(*args)
    assert status == 2
    return message


@pytest.mark.parametrize("args,words", [
    (["--D", "10.05"], "--parts holds the pegs"),
    (["--mu", "0.3", "--depth", "1"], "--parts holds the pegs"),
    (["--l", "5", "--depth", "1"], "--parts holds the pegs"),
    (["--any-spacing", "--depth", "1"], "--parts holds the pegs"),
    ([], "--parts needs --depth L"),
    (["--depth", "0"], "--depth must be > 0"),
    (["--depth", "-1"], "--depth must be > 0"),
    (["--depth", "nan"], "--depth"),
    (["--depth", "1", "--tilt-sign", "x"], "--tilt-sign"),
    (["--depth", "1", "--mode", "two-point-outer"], "the paper's modes are of two pegs, the parts have 3"),
    (["--depth", "1", "--mode", "nonsense"], "nonsense"),
    (["--depth", "1", "--k", "2"], "--k: at depth 1, tilt +: peg1's own two-point contact"),
    (["--depth", "1", "--q", "2"], "--q: at depth 1, tilt +"),
    (["--depth", "1e-6"], "at depth 1e-06, tilt +: peg3 leaves its hole"),
])
def test_misuse_is_refused(tmp_path, args, words):
    out = tmp_path / "d.json"
    err = refusal("diagram", "--parts", THREE_PINS, *args, "--json", str(out))
    assert words in err
    assert not out.exists()


def test_depth_without_parts_is_refused():
    assert "--depth goes with --parts" in refusal("diagram", "--D", "10.05", "--depth", "5")


def test_pair_mode_options_through_parts(tmp_path):
    pair = cli_json("diagram", "--D", "10.05", "--json", "-")
    path = pair_parts(tmp_path, with_holes(pair))
    # The state's own mode is taken; another is refused with both named; a ratio
    # the mode does not have is refused as with the dual-peg options.
    assert cli_json("diagram", "--parts", path, "--depth", "5", "--mode", "two-point-outer",
                    "--json", "-")["mode"] == "two-point-outer"
    err = refusal("diagram", "--parts", path, "--depth", "5", "--mode", "two-point-inner")
    assert "--mode two-point-inner contradicts the parts: at depth 5, tilt +: two-point outer" in err
    assert "--k: two-point-outer contact has no force ratio k" in refusal(
        "diagram", "--parts", path, "--depth", "5", "--k", "2")


# --- classify --parts ---

WRENCHES = ["1,10,3", "0,10,300", "-8,10,0", "0.5,10,30", "3,10,-200", "1,0,1"]


def paper_mode_pairs(count):
    """The golden parts, then random pairs whose state at a random depth is a
    paper mode (the dual-peg classify refuses the others), `count` in all."""
    g = with_holes(cli_json("diagram", "--D", "10.05", "--json", "-"))
    found = [(g, g["l"])]
    rnd = random.Random(2000)
    for _ in range(200):
        if len(found) == count:
            break
        g = random_pair(rnd)
        depth = rnd.uniform(0.05, 2) * (g["r1"] + g["r2"])
        if run_cli("diagram", *pair_options(g), "--l", repr(depth), check=False).returncode == 0:
            found.append((g, depth))
    assert len(found) == count
    return found


def test_classify_two_pegs_through_parts_equals_the_pair_options(tmp_path):
    modes = set()
    for i, (g, depth) in enumerate(paper_mode_pairs(6)):
        path = pair_parts(tmp_path, g, f"pair{i}.toml")
        pair_geometry = pair_options(g) + ["--l", repr(depth)]
        r_pair = (g["r1"] + g["r2"]) / 2
        for w in WRENCHES:
            fx, fz, m = map(float, w.split(","))
            w = f"{fx},{fz},{m * r_pair}"     # moments on the pegs' scale
            p = cli_json("classify", *pair_geometry, "--wrench", w, "--json", "-")
            r = cli_json("classify", "--parts", path, "--depth", repr(depth), "--wrench", w, "--json", "-")
            assert (r["status"], r["mode"]) == (p["status"], p["mode"])
            for k in ("x", "y", "margin"):
                assert (k in r) == (k in p)
                if k in p and p[k] is not None:
                    assert close(r[k], p[k]), (k, r[k], p[k])
            assert r["wedging"]["possible"] == p["wedging"]["possible"]
            assert [t["possible"] for t in r["wedging"]["tilts"]] == [t["possible"] for t in p["wedging"]["tilts"]]
            modes.add(p["mode"])
    assert len(modes) >= 2, modes


def test_classify_three_pins_against_the_lines_by_hand():
    # Inside the region: between the two hand lines and |X| <= 1/mu; on each line's slide side.
    depth, mu, r = 1.0, 0.2, 2.5
    d = cli_json("diagram", "--parts", THREE_PINS, "--depth", "1", "--json", "-")
    lines = [(hand_line(l["sites"], THREE_PEGS, depth, mu, r), l["jam_side"]) for l in d["lines"]]
    seen = set()
    for X, Y in [(0, 0), (0, 7), (0, -6), (4.9, 0), (-4.9, 8), (5.5, 0), (1, 4)]:
        slides = abs(X) <= 1 / mu and all((Y < m * X + c) if side == "above" else (Y > m * X + c)
                                          for (m, c), side in lines)
        got = cli_json("classify", "--parts", THREE_PINS, "--depth", "1", "--wrench", f"{X * 10},10,{Y * r * 10}",
                       "--json", "-")
        assert got["status"] == ("slide" if slides else "jam"), (X, Y)
        assert got["r"] == r and got["mode"] is None and got["state"] == d["state"]
        seen.add(slides)
    assert seen == {True, False}


def test_classify_csv_through_parts_equals_the_pair_options(tmp_path):
    pair = cli_json("diagram", "--D", "10.05", "--json", "-")
    path = pair_parts(tmp_path, with_holes(pair))
    csv = f"{SOURCE_DIR}/examples/wrenches/wrenches.csv"
    assert (run_cli("classify", "--parts", path, "--depth", "5", "--csv", csv, "--out", "-").stdout ==
            run_cli("classify", "--D", "10.05", "--csv", csv, "--out", "-").stdout)


@pytest.mark.parametrize("args,words", [
    (["--depth", "1", "--k-range", "0.5:2"], "--k-range is for the dual-peg options"),
    (["--depth", "1", "--D", "10"], "--parts holds the pegs"),
    (["--wrench", "1,10,3"], "--parts needs --depth L"),
    (["--depth", "0.7", "--tilt-sign", "-"], "peg1 leaves its hole"),
])
def test_classify_misuse_is_refused(tmp_path, args, words):
    out = tmp_path / "c.json"
    extra = [] if "--wrench" in args else ["--wrench", "1,10,3"]
    assert words in refusal("classify", "--parts", THREE_PINS, *args, *extra, "--json", str(out))
    assert not out.exists()


def test_classify_depth_without_parts_is_refused():
    assert "--depth goes with --parts" in refusal("classify", "--D", "10.05", "--depth", "5", "--wrench", "1,10,3")


# --- Python ---

@pytest.mark.parametrize("depth,sign", [(1.0, "+"), (1.0, "-"), (4.0, "+")])
def test_python_diagram_parts_equals_cli(depth, sign):
    d = dualpeg.diagram(parts=THREE_PINS, depth=depth, tilt_sign=sign)
    c = cli_json("diagram", "--parts", THREE_PINS, "--depth", repr(depth), "--tilt-sign", sign, "--json", "-")
    assert d.mode == c["mode"] and d.geometry is None and d.state == c["state"]
    assert d.sites == [l["sites"] for l in c["lines"]]
    for row, line in zip(d.lines, c["lines"], strict=True):
        assert (row[1], row[2], row[4], row[5]) == (line["slope"], line["intercept"], line["x_min"], line["x_max"])
        assert row[6] == (1 if line["jam_side"] == "above" else -1)
    assert d.region.r == c["r"] and d.region.area == c["region"]["area"]
    assert sorted(map(list, d.region.vertices)) == sorted(c["region"]["vertices"])


def test_python_diagram_parts_two_pegs_ratio_and_mode(tmp_path):
    pair = cli_json("diagram", "--D", "10.05", "--json", "-")
    path = pair_parts(tmp_path, with_holes(pair))
    d = dualpeg.diagram("two-point-outer", parts=path, depth=5)
    assert d.mode == "two-point-outer" and (d.k, d.q) == (1.0, 1.0)
    with pytest.raises(ValueError, match="mode two-point-inner contradicts the parts"):
        dualpeg.diagram("two-point-inner", parts=path, depth=5)
    with pytest.raises(ValueError, match="k: two-point-outer contact has no force ratio k"):
        dualpeg.diagram(parts=path, depth=5, k=2)


@pytest.mark.parametrize("kwargs,words", [
    (dict(parts=THREE_PINS), "parts needs depth"),
    (dict(parts=THREE_PINS, depth=1, geometry=dualpeg.Geometry(mu=0.2, l=5, d=10, sp=30, sh=29.98)),
     "parts holds the pegs"),
    (dict(parts=THREE_PINS, depth=1, any_spacing=True), "parts holds the pegs"),
    (dict(parts=THREE_PINS, depth=0), "depth must be > 0"),
    (dict(parts=THREE_PINS, depth=float("nan")), "depth must be > 0"),
    (dict(parts=THREE_PINS, depth="1"), "depth must be a real number"),
    (dict(parts=THREE_PINS, depth=1, tilt_sign="x"), "tilt_sign must be '+' or '-'"),
    (dict(parts=THREE_PINS, depth=1, tilt_sign=1), "tilt_sign must be '+' or '-'"),
    (dict(parts=THREE_PINS, depth=1, k=2), "k: at depth 1, tilt +: peg1's own two-point contact"),
    (dict(parts=THREE_PINS, depth=1, mode="four-point"), "the paper's modes are of two pegs, the parts have 3"),
    (dict(parts=THREE_PINS, depth=0.7, tilt_sign="-"), "peg1 leaves its hole"),
    (dict(parts=THREE_PINS + "\0x", depth=1), "parts"),
    (dict(parts=f"{SOURCE_DIR}/geometries/parts/missing.toml", depth=1), "missing.toml"),
    (dict(mode="two-point-inner", depth=1), "depth goes with parts"),
    (dict(mode="two-point-inner", tilt_sign="-"), "tilt_sign goes with parts"),
    (dict(), "give a mode"),
])
def test_python_diagram_misuse(kwargs, words):
    with pytest.raises(ValueError) as e:
        dualpeg.diagram(**kwargs)
    assert words in str(e.value)
