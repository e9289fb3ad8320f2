"""dualpeg.insert() equals `dualpeg insert --json -` on the same inputs (the
CLI run as a subprocess with an argument list), and refuses bad input with
ValueError naming the field."""
import pytest

import dualpeg
from conftest import cli_json

# docs/insertion.md "Inserting with a compliance": inserted, wedged and jammed.
CASES = [
    ((10, 1e4, 50), (0.3, 0.002)),
    ((10, 1e5, 1000), (-10, 0.01)),
    ((10, 1e4, 4000), (-20, 0.005)),
]


@pytest.mark.parametrize("compliance,error", CASES)
def test_insert_equals_cli_json(compliance, error):
    flag = lambda v: ",".join(format(x, ".17g") for x in v)
    j = cli_json("insert", "--D", "10.05", "--chamfer", "0.5", "--compliance", flag(compliance),
                 "--error", flag(error), "--depth-max", "12", "--steps", "40", "--json", "-")
    p = dualpeg.insert(D=10.05, chamfer=0.5, compliance=compliance, error=error, depth_max=12,
                       steps=40)
    assert p == j
    # A run that gets in has every grid step (and the located events' steps, "event" set); a jam or
    # wedge ends it early.
    grid = [s for s in p["steps"] if s["event"] is None]
    if p["summary"]["outcome"] == "inserted":
        assert len(grid) == 41
    else:
        assert len(grid) < 41 and len(p["steps"]) >= 2


def test_insert_outcomes_differ_across_cases():
    outcomes = {dualpeg.insert(D=10.05, chamfer=0.5, compliance=c, error=e, depth_max=12,
                               steps=40)["summary"]["outcome"] for c, e in CASES}
    assert outcomes == {"inserted", "wedged", "jammed"}


def test_insert_with_given_pegs_equals_cli():
    g = dualpeg.Geometry(mu=0.15, l=1, d=10, sp=30, sh=30.01)
    j = cli_json("insert", "--mu", "0.15", "--d", "10", "--sp", "30", "--sh", "30.01", "--R1", "5.02",
                 "--R2", "5.03", "--chamfer", "0.3,30", "--compliance", "20,5e3,10",
                 "--error", "0.1,-0.003", "--depth-max", "6", "--steps", "30", "--json", "-")
    p = dualpeg.insert(g, R1=5.02, R2=5.03, chamfer=0.3, chamfer_angle=30, compliance=(20, 5e3, 10),
                       error=(0.1, -0.003), depth_max=6, steps=30)
    assert p == j


@pytest.mark.parametrize("kwargs,needle", [
    (dict(compliance=(-1, 1e4, 50)), "compliance: KX (lateral stiffness) must be a finite number > 0"),
    (dict(compliance=(10, 0, 50)), "compliance: KTHETA"),
    (dict(compliance=(10, 1e4, -1)), "compliance: LC"),
    (dict(error=(3.0, 0.0)), "does not enter: lateral error"),
    (dict(error=(0.0, 0.3)), "THETA0"),
    (dict(depth_max=-1), "depth_max must be a finite number > 0"),  # the keyword (errors.hpp: the field)
    (dict(depth_max=1e-320), "depth_max = 1e-320 is out of scale with the pegs"),  # subnormal: the CLI's parser refuses it
    (dict(depth_max=1e-300), "depth_max = 1e-300 is out of scale with the pegs"),
    (dict(steps=0), "steps must be a whole number between 1 and 1000000"),
    (dict(steps=2.5), "steps must be a whole number"),
    (dict(chamfer_angle=95), "chamfer_angle must be between 0 and 90 degrees"),
    (dict(chamfer=-0.5), "chamfer: width must be a finite number >= 0"),
    (dict(D=None), "insert needs the holes"),
    (dict(D=9.0), "R1 (left hole radius) = 4.5 must be larger"),
])
def test_insert_bad_input_is_value_error(kwargs, needle):
    args = dict(D=10.05, chamfer=0.5, compliance=(10, 1e4, 50), error=(0.3, 0.002), depth_max=12,
                steps=10)
    args.update(kwargs)
    with pytest.raises(ValueError) as e:
        dualpeg.insert(**args)
    assert needle in str(e.value)
