"""envelope() and verify() equal the CLI's JSON on the same inputs."""
import math

import numpy as np
import pytest

import dualpeg
from conftest import cli_json


def num(v):
    return {"inf": math.inf, "-inf": -math.inf}.get(v, v) if isinstance(v, str) else v


@pytest.mark.parametrize("mode,k,q,mu,solver", [
    ("three-point-outer", (0.5, math.inf), None, None, "nlopt"),
    ("four-point", (0.2, 5), (0.5, 2), (0.15, 0.3), "nlopt"),
    ("three-point-inner", (0.1, 10), None, (0.1, 0.4), "both"),
    # Ipopt does not converge here: both fall back to NLopt, said in a note
    # (before the study moved into lib, Python raised RuntimeError).
    ("four-point", (0, math.inf), (0, math.inf), (0.01, 10), "ipopt"),
])
def test_envelope_equals_cli_json(mode, k, q, mu, solver):
    fmt = lambda r: f"{r[0]:.17g}:{'inf' if math.isinf(r[1]) else format(r[1], '.17g')}"
    args = ["envelope", "--mode", mode, "--k-range", fmt(k), "--samples", 51, "--solver", solver,
            "--json", "-"]
    if q:
        args += ["--q-range", fmt(q)]
    if mu:
        args += ["--mu-range", fmt(mu)]
    j = cli_json(*args)
    e = dualpeg.envelope(mode, k_range=k, q_range=q, mu_range=mu, samples=51, solver=solver)
    assert e["notes"] == j["notes"]
    assert sorted(e["solvers"]) == sorted(j["solvers"])
    if solver == "ipopt":
        assert list(e["solvers"]) == ["nlopt"] and e["notes"][0].startswith("Ipopt failed")
    for key in ("x", "upper_min", "upper_max", "lower_guard"):
        np.testing.assert_allclose(e[key], [s[key] for s in j["samples"]], rtol=1e-12, atol=1e-12)
    for key in ("upper_min_at", "upper_max_at", "lower_guard_at"):
        np.testing.assert_allclose(e[key]["k"], [num(s[key]["k"]) for s in j["samples"]], rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(e[key]["mu"], [s[key]["mu"] for s in j["samples"]], rtol=1e-9, atol=1e-9)
    gr = j["guaranteed_region"]
    np.testing.assert_allclose(e["guaranteed_region"].vertices, np.array(gr["vertices"]).reshape(-1, 2),
                               rtol=1e-12, atol=1e-12)
    assert e["guaranteed_region"].area == pytest.approx(gr["area"], rel=1e-12)
    assert e["outer_area"] == pytest.approx(num(gr["outer_area"]), rel=1e-12)
    assert e["worst_case"]["area"] == pytest.approx(j["worst_case"]["area"], rel=1e-12)
    assert tuple(e["x_range"]) == tuple(j["x_range"])


def test_verify_equals_cli_json():
    steps = dualpeg.verify(samples=50)
    j = cli_json("verify", "--samples", 50, "--json", "-")
    assert steps == j["steps"]
    assert len(steps) > 100 and {"id"} <= set(steps[0])
    full = dualpeg.verify(samples=50, full=True)
    assert full["summary"] == j["summary"]


def test_verify_bad_directory(tmp_path):
    with pytest.raises(ValueError):
        dualpeg.verify(tmp_path / "missing", samples=10)
