"""dualpeg.states() equals `dualpeg states --json -` on the same inputs (the
CLI run as a subprocess with an argument list), and refuses bad input with
ValueError naming the field."""
import pytest

import dualpeg
from conftest import cli_json


@pytest.mark.parametrize("cli,py", [
    (["--D", "10.04", "--depth", "5"], dict(D=10.04, depth=5)),
    (["--D", "10.04", "--depth", "5", "--tilt", "0.002"], dict(D=10.04, depth=5, tilt=0.002)),
    (["--D", "10.04", "--depth", "3", "--tilt", "-0.004"], dict(D=10.04, depth=3, tilt=-0.004)),
    (["--R1", "5.02", "--R2", "5.03", "--depth-range", "1:20", "--samples", "25"],
     dict(R1=5.02, R2=5.03, depth_range=(1, 20), samples=25)),
])
def test_states_default_pegs_equal_cli(cli, py):
    assert dualpeg.states(**py) == cli_json("states", *cli, "--json", "-")


def test_states_given_pegs_equal_cli_and_differ():
    g = dualpeg.Geometry(mu=0.15, l=1, r1=5, r2=4, sp=30, sh=30.01)
    j = cli_json("states", "--mu", "0.15", "--r1", "5", "--r2", "4", "--sp", "30", "--sh", "30.01",
                 "--R1", "5.02", "--R2", "4.03", "--depth", "6", "--tilt", "0.001", "--json", "-")
    p = dualpeg.states(g, R1=5.02, R2=4.03, depth=6, tilt=0.001)
    assert p == j
    assert p != dualpeg.states(R1=5.02, R2=5.03, depth=6, tilt=0.001)   # the pegs matter


@pytest.mark.parametrize("kwargs,needle", [
    (dict(depth=-1), "depth must be > 0"),
    (dict(depth=None), "give depth or depth_range"),
    (dict(depth_range=(1, 5)), "give either depth or depth_range, not both"),
    (dict(depth=None, depth_range=(5, 1)), "depth_range needs A < B"),
    (dict(depth=None, depth_range=(1, 5), samples=1), "samples must be a whole number from 2 to 100000"),
    # issue 20, item 6: the CLI's range and words (3e6 depths used to be killed for memory)
    (dict(depth=None, depth_range=(1, 5), samples=100_001), "samples must be a whole number from 2 to 100000"),
    (dict(depth=None, depth_range=(1, 5), samples=3_000_000), "samples must be a whole number from 2 to 100000"),
    (dict(depth=None, depth_range=(1, 5), tilt=0.1), "tilt needs depth"),
    (dict(tilt=2.0), "tilt must satisfy |THETA| < pi/2"),
    (dict(D=None), "states needs the holes"),
    (dict(D=9.0), "R1 (left hole radius) = 4.5 must be larger"),
    (dict(samples=2.5), "samples must be a whole number"),
])
def test_states_bad_input_is_value_error(kwargs, needle):
    args = dict(D=10.04, depth=5)
    args.update(kwargs)
    with pytest.raises(ValueError) as e:
        dualpeg.states(**args)
    assert needle in str(e.value)
