"""classify(): the vectorised call equals the scalar one, the CLI's, and an independent
numpy computation of the margin, on 10^5 random wrenches."""
import numpy as np
import pytest

import dualpeg
from conftest import run_cli

N = 100_000


def random_wrenches(rng, n):
    w = np.column_stack([rng.uniform(-60, 60, n), rng.uniform(-2, 20, n), rng.uniform(-400, 400, n)])
    w[:50, 1] = 0.0  # Fz = 0 exactly: no insertion force
    return w


def margin_by_numpy(region, xy):
    """Signed distance to the region's boundary, > 0 inside, from its vertices
    (bounded) or half-planes (the one-point strip): written here, not taken from lib."""
    if not region.bounded:
        hp = region.half_planes
        d = (hp[:, 2][None, :] - xy @ hp[:, :2].T) / np.linalg.norm(hp[:, :2], axis=1)[None, :]
        return d.min(axis=1)
    v = region.vertices
    a, b = v, np.roll(v, -1, axis=0)
    e = b - a
    length = np.linalg.norm(e, axis=1)
    # distance to each edge's line, positive on the left of a counter-clockwise polygon
    rel = xy[:, None, :] - a[None, :, :]
    left = (e[None, :, 0] * rel[:, :, 1] - e[None, :, 1] * rel[:, :, 0]) / length[None, :]
    inside = left.min(axis=1)
    t = np.clip((rel * e[None, :, :]).sum(axis=2) / (length**2)[None, :], 0, 1)
    nearest = a[None, :, :] + t[:, :, None] * e[None, :, :]
    outside = np.linalg.norm(xy[:, None, :] - nearest, axis=2).min(axis=1)
    return np.where(inside >= 0, inside, -outside)


@pytest.mark.parametrize("mode", dualpeg.MODES)
def test_vectorised_equals_scalar_and_numpy(mode):
    rng = np.random.default_rng(12)
    ratios = {"three-point-outer": dict(k=2), "three-point-inner": dict(k=2), "four-point": dict(k=2, q=0.5)}
    d = dualpeg.diagram(mode, **ratios.get(mode, {}))
    w = random_wrenches(rng, N)
    v = dualpeg.classify(d.region, w)
    assert v["status"].shape == (N,) and v["margin"].dtype == np.float64
    # the scalar call (lib's classify(), the CLI's --wrench path), one wrench at a
    # time: the same X, Y; the margin to round-off (the vectorised loop uses
    # precomputed unit edges); the same verdict unless a margin sits within
    # round-off of the boundary tolerance (none does here: counted)
    near_tol = 0
    for i in range(N):
        s = dualpeg.classify(d.region, w[i])
        for key in ("x", "y"):
            assert (np.isnan(s[key]) and np.isnan(v[key][i])) or s[key] == v[key][i]
        if np.isnan(s["margin"]):
            assert np.isnan(v["margin"][i])
            assert s["status"] == dualpeg.STATUS_NAMES[v["status"][i]]
            continue
        assert abs(s["margin"] - v["margin"][i]) <= 1e-12 * (1 + abs(s["margin"]))
        if abs(abs(s["margin"]) - 1e-9) < 1e-12:
            near_tol += 1
            continue
        assert s["status"] == dualpeg.STATUS_NAMES[v["status"][i]]
    assert near_tol == 0
    # independent: X, Y by definition and the margin from the polygon
    fz_pos = w[:, 1] > 0
    assert np.all(v["status"][~fz_pos] == dualpeg.STATUS_NAMES.index("no-insertion-force"))
    xy = np.column_stack([w[fz_pos, 0] / w[fz_pos, 1], w[fz_pos, 2] / (d.geometry.r * w[fz_pos, 1])])
    np.testing.assert_allclose(v["x"][fz_pos], xy[:, 0], rtol=1e-15)
    np.testing.assert_allclose(v["y"][fz_pos], xy[:, 1], rtol=1e-15)
    m = margin_by_numpy(d.region, xy)
    np.testing.assert_allclose(v["margin"][fz_pos], m, rtol=1e-9, atol=1e-9)
    expect = np.where(np.abs(m) <= 1e-9, 2, np.where(m > 0, 0, 1))
    clear = np.abs(m) > 1e-6  # away from the edges round-off cannot flip a verdict
    np.testing.assert_array_equal(v["status"][fz_pos][clear], expect[clear])
    assert (v["status"] == 0).any() and (v["status"] == 1).any()  # both verdicts occur


def test_vectorised_equals_cli_csv(tmp_path):
    rng = np.random.default_rng(5)
    mode = "three-point-outer"
    d = dualpeg.diagram(mode, k=2)
    w = random_wrenches(rng, N)
    path = tmp_path / "w.csv"
    np.savetxt(path, w, delimiter=",", header="fx,fz,m", comments="", fmt="%.17g")
    out = run_cli("classify", "--mode", mode, "--k", 2, "--csv", path).stdout.splitlines()
    assert out[0] == "fx,fz,m,x,y,status,margin" and len(out) == N + 1
    v = dualpeg.classify(d.region, w)
    rows = [r.split(",") for r in out[1:]]
    assert [r[5] for r in rows] == [dualpeg.STATUS_NAMES[s] for s in v["status"]]
    cli_margin = np.array([float(r[6]) if r[6] else np.nan for r in rows])
    np.testing.assert_allclose(v["margin"], cli_margin, rtol=1e-9, equal_nan=True)  # CLI prints 10 digits


def test_bad_wrenches():
    d = dualpeg.diagram("two-point-inner")
    with pytest.raises(ValueError, match=r"wrenches row 1: \(nan, 1, 2\) must be finite"):
        dualpeg.classify(d.region, np.array([[0, 1, 0], [np.nan, 1, 2]]))
    with pytest.raises(ValueError, match=r"\(N, 3\) array"):
        dualpeg.classify(d.region, np.zeros((4, 2)))
    with pytest.raises(ValueError, match="tol must be"):
        dualpeg.classify(d.region, np.zeros((1, 3)), tol=-1)
    with pytest.raises(ValueError, match=r"wrench \(1, inf, 0\) must be finite"):
        dualpeg.classify(d.region, np.array([1, np.inf, 0]))


def test_out_reuses_the_arrays_and_equals_a_fresh_call():
    rng = np.random.default_rng(5)
    region = dualpeg.diagram("three-point-outer").region
    first = dualpeg.classify(region, random_wrenches(rng, 5000))
    ids = {k: id(v) for k, v in first.items()}
    w = random_wrenches(rng, 5000)
    fresh = dualpeg.classify(region, w)
    reused = dualpeg.classify(region, w, out=first)
    assert {k: id(v) for k, v in reused.items()} == ids  # the same arrays, written in place
    for key in ("status", "x", "y", "margin"):
        np.testing.assert_array_equal(reused[key], fresh[key])


@pytest.mark.parametrize("bad, message", [
    ("not a dict", "out must be the dict of a previous classify()"),
    ({"status": np.zeros(10, np.int8)}, "out has no 'x' array"),
])
def test_out_refused_when_it_does_not_fit(bad, message):
    region = dualpeg.diagram("two-point-inner").region
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        dualpeg.classify(region, np.ones((10, 3)), out=bad)


def test_out_of_another_length_or_type_is_refused():
    region = dualpeg.diagram("two-point-inner").region
    prev = dualpeg.classify(region, np.ones((10, 3)))
    with pytest.raises(ValueError, match="length 11"):
        dualpeg.classify(region, np.ones((11, 3)), out=prev)
    bad = dict(prev, margin=np.zeros(10, np.float32))
    with pytest.raises(ValueError, match="out\\['margin'\\] must be a writable contiguous float64"):
        dualpeg.classify(region, np.ones((10, 3)), out=bad)
    with pytest.raises(ValueError, match="single wrench"):
        dualpeg.classify(region, np.ones(3), out=prev)
