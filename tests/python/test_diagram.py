"""diagram(): lines and region equal the CLI's `dualpeg diagram --json -` on the same input."""
import math

import numpy as np
import pytest

import dualpeg
from conftest import cli_json

CASES = [  # k, q only where the mode has them (None: not given)
    ("one-point", None, None, None),
    ("two-point-inner", None, None, None),
    ("two-point-outer", None, None, None),
    ("three-point-outer", None, 2, None),
    ("three-point-inner", None, 0.5, None),
    ("four-point", None, 3, 0.25),
    # a geometry of one's own (unequal pegs, wider pitch)
    ("three-point-inner", dict(mu=0.3, l=4, r1=6, r2=4, sp=40, sh=40.1), 1.5, None),
]


def cli_args(mode, geom, k, q):
    args = ["diagram", "--mode", mode, "--json", "-"]
    if k is not None:
        args += ["--k", k]
    if q is not None:
        args += ["--q", q]
    if geom:
        for key in ("mu", "l", "r1", "r2", "sp", "sh"):
            args += [f"--{key}", geom[key]]
    return args


def num(v):
    return {"inf": math.inf, "-inf": -math.inf}.get(v, v) if isinstance(v, str) else v


@pytest.mark.parametrize("mode,geom,k,q", CASES)
def test_diagram_equals_cli_json(mode, geom, k, q):
    g = dualpeg.Geometry(**geom) if geom else None
    d = dualpeg.diagram(mode, g, k=k, q=q)
    j = cli_json(*cli_args(mode, geom, k, q))
    assert d.mode == j["mode"]
    for key in ("mu", "l", "r1", "r2", "sp", "sh"):
        assert getattr(d.geometry, key) == j["geometry"][key]
    col = {c: i for i, c in enumerate(dualpeg.LINE_COLUMNS)}
    assert d.lines.shape == (2, len(dualpeg.LINE_COLUMNS))
    for row, line in zip(d.lines, j["lines"]):
        if line.get("vertical"):
            assert row[col["vertical"]] == 1 and row[col["x"]] == line["x"]
            assert row[col["jam_side"]] == (1 if line["jam_side"] == "right" else -1)
        else:
            assert row[col["vertical"]] == 0
            for key in ("slope", "intercept", "x_min", "x_max"):
                assert row[col[key]] == num(line[key]), key
            assert row[col["jam_side"]] == (1 if line["jam_side"] == "above" else -1)
    r = j["region"]
    assert d.region.bounded == r["bounded"] and d.region.empty == r["empty"]
    np.testing.assert_array_equal(d.region.vertices, np.array(r["vertices"], dtype=float).reshape(-1, 2))
    if r["area"] is not None:
        assert d.region.area == r["area"]
    else:
        assert math.isinf(d.region.area)
    assert d.region.r == pytest.approx(d.geometry.r, rel=0, abs=0)


def test_geometry_object():
    g = dualpeg.Geometry(mu=0.2, l=5, d=10, sp=30, sh=30.02)
    assert (g.r1, g.r2, g.r) == (5, 5, 5)
    assert g.lambda_ == pytest.approx(5 / (2 * 5 * 0.2), rel=1e-15)
    assert dualpeg.Geometry.default("four-point").r2 == 4  # the paper's 10 mm and 8 mm pegs


def test_ratio_the_mode_does_not_have_is_refused():
    with pytest.raises(ValueError, match="one-point contact has no force ratio k"):
        dualpeg.diagram("one-point", k=2)
    with pytest.raises(ValueError, match="three-point-outer contact has no force ratio q"):
        dualpeg.diagram("three-point-outer", q=2)
    assert set(dualpeg.MODES) == {"one-point", "two-point-inner", "two-point-outer",
                                  "three-point-outer", "three-point-inner", "four-point"}
