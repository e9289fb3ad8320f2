"""Bad input raises ValueError (and a solver failure RuntimeError) with the CLI's message."""
import pytest

import dualpeg
from conftest import cli_error


def test_unknown_mode_same_message_as_cli():
    msg, status = cli_error("diagram", "--mode", "five-point")
    assert status == 2
    with pytest.raises(ValueError) as e:
        dualpeg.diagram("five-point")
    assert str(e.value) == msg


def test_invalid_geometry_same_message_as_cli():
    msg, status = cli_error("diagram", "--mode", "two-point-inner", "--mu", "-0.2", "--l", 5, "--d", 10,
                            "--sp", 30, "--sh", 30.02)
    assert status == 2
    with pytest.raises(ValueError) as e:
        dualpeg.Geometry(mu=-0.2, l=5, d=10, sp=30, sh=30.02)
    assert str(e.value) == msg


def test_mode_condition_same_message_as_cli():
    # two-point inner needs Sp < Sh
    msg, _ = cli_error("diagram", "--mode", "two-point-inner", "--mu", 0.2, "--l", 5, "--d", 10,
                       "--sp", 30, "--sh", 29.98)
    g = dualpeg.Geometry(mu=0.2, l=5, d=10, sp=30, sh=29.98)
    with pytest.raises(ValueError) as e:
        dualpeg.diagram("two-point-inner", g)
    # The one difference: the switch that skips the check, as each front end spells it.
    assert msg.endswith("(pass --any-spacing to analyse it anyway)")
    assert str(e.value) == msg.replace("--any-spacing", "any_spacing=True")
    assert dualpeg.diagram("two-point-inner", g, any_spacing=True).region.area > 0


def test_negative_ratio():
    # The CLI refuses --k -1 while parsing its option ("--k must be >= 0 (got '-1')");
    # Python gets the library's check of the ratios, which names k the same way.
    msg, status = cli_error("diagram", "--mode", "three-point-outer", "--k", -1)
    assert status == 2 and "must be >= 0" in msg
    with pytest.raises(ValueError, match="k must be >= 0"):
        dualpeg.diagram("three-point-outer", k=-1)


def test_bad_ranges_and_options():
    with pytest.raises(ValueError, match="k_range"):
        dualpeg.envelope("three-point-outer", k_range=(3, 1))
    with pytest.raises(ValueError, match="mu_range"):
        dualpeg.envelope("three-point-outer", k_range=(0, 1), mu_range=(0, 0.3))
    with pytest.raises(ValueError):
        dualpeg.envelope("three-point-outer", k_range=(0, 1), solver="simplex")
    with pytest.raises(ValueError):  # one-point contact has no force ratio
        dualpeg.envelope("one-point", k_range=(0, 1))
    with pytest.raises(ValueError, match="either d or r1 and r2"):
        dualpeg.Geometry(mu=0.2, l=5, d=10, r1=5, r2=5, sp=30, sh=30)


def test_solver_failure_is_runtime_error():
    # An iteration limit of 0 stops every local solve before it can meet the
    # optimality check (docs/design.md "Errors": a failure, exit 3) — the same in Python.
    msg, status = cli_error("envelope", "--mode", "three-point-inner", "--k-range", "0.3:7",
                            "--mu-range", "0.1:0.3", "--max-iterations", 0, "--samples", 11)
    assert status == 3 and msg.startswith("solver failure: ")
    with pytest.raises(RuntimeError) as e:
        dualpeg.envelope("three-point-inner", k_range=(0.3, 7), mu_range=(0.1, 0.3), max_iterations=0,
                         samples=11)
    assert str(e.value) == msg[len("solver failure: "):]
