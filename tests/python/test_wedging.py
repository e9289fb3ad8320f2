"""dualpeg.wedging() equals `dualpeg wedge --contacts FILE --json -` on the
same inputs (the CLI run as a subprocess with an argument list), and refuses
bad input with ValueError carrying the CLI's message."""
import os
import pathlib

import pytest

import dualpeg
from conftest import cli_error, cli_json

CONTACTS = pathlib.Path(os.environ["DUALPEG_SOURCE_DIR"]) / "examples/contacts"


@pytest.mark.parametrize("name", ["two-point-inner", "two-point-outer", "three-point-outer",
                                  "single-peg"])
def test_wedging_default_geometry_equals_cli(name):
    path = CONTACTS / f"{name}.toml"
    assert dualpeg.wedging(path) == cli_json("wedge", "--contacts", path, "--json", "-")


def test_wedging_given_geometry_equals_cli_both_verdicts():
    path = CONTACTS / "two-point-outer.toml"
    verdicts = set()
    for l in (0.5, 40.0):   # shallow and deep: wedging l < mu (Sp + d) = 8 here
        g = dualpeg.Geometry(mu=0.2, l=l, d=10, sp=30, sh=29.98)
        j = cli_json("wedge", "--contacts", path, "--mu", "0.2", "--l", format(l, ".17g"), "--d", "10",
                     "--sp", "30", "--sh", "29.98", "--json", "-")
        w = dualpeg.wedging(path, g)
        assert w == j
        verdicts.add(w["possible"])
    assert verdicts == {True, False}


def test_wedging_bad_file_is_value_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n[[contact]]\nname = "A"\nx = "k + 1"\nz = "0"\nn = 1\n')
    message, status = cli_error("wedge", "--contacts", bad)
    assert status == 2
    with pytest.raises(ValueError) as e:
        dualpeg.wedging(bad)
    assert str(e.value) == message
    with pytest.raises(ValueError):
        dualpeg.wedging(tmp_path / "missing.toml")
