"""Tolerance studies of a row of pegs (issue 23) through Python and the command.

* dualpeg.tolerance(study) on a row study is the command's --json report, and
  the report does not depend on the thread count (counts merge exactly).
* Rows run whole: a Dask client (sharding) is refused saying so, as are the
  command's --shard and --csv; a bad row study raises ValueError naming its entry.
* The report's bookkeeping adds up: the outcomes to the samples, each tilt sign's
  limits and states to the samples that enter, each decile's counts to its input's.
"""
import os

import pytest

import dualpeg
from conftest import SOURCE_DIR, cli_error, cli_json

FOUR_PINS = os.path.join(SOURCE_DIR, "examples", "tolerance", "four-pins.toml")


def test_python_equals_the_command_and_threads_do_not_matter():
    py = dualpeg.tolerance(FOUR_PINS, samples=3000, threads=2)
    assert py == cli_json("tolerance", FOUR_PINS, "--samples", "3000", "--json", "-")
    assert py == dualpeg.tolerance(FOUR_PINS, samples=3000, threads=1)
    assert py["study"]["kind"] == "row" and py["study"]["pegs"] == 4
    assert set(py["outcomes"]) == {"does-not-enter", "no-two-point", "two-point", "wedges"}


def test_the_counts_add_up():
    r = dualpeg.tolerance(FOUR_PINS, samples=2000, seed=9)
    n = r["samples"]
    assert sum(o["count"] for o in r["outcomes"].values()) == n
    entering = n - r["outcomes"]["does-not-enter"]["count"]
    for tilt in r["tilts"]:
        assert sum(tilt["limits"].values()) == entering
        assert sum(s["count"] for s in tilt["states"]) == entering
        assert sum(s["can_wedge"] for s in tilt["states"]) == tilt["wedges"]["count"]
        assert all(s["can_wedge"] <= s["count"] and len(s["active"]) >= 1 for s in tilt["states"])
    # A sample wedges when a tilt sign's state can: at least either sign's count, at most their sum.
    plus, minus = (t["wedges"]["count"] for t in r["tilts"])
    assert max(plus, minus) <= r["outcomes"]["wedges"]["count"] <= plus + minus
    names = {e["input"] for e in r["sensitivity"]["ranking"]}
    assert names == {f"{kind}{i}.{key}" for i in range(1, 5) for kind, key in
                     [("peg", "x"), ("peg", "r"), ("hole", "x"), ("hole", "R")]} | {"mu"}
    for e in r["sensitivity"]["ranking"]:
        assert sum(b["samples"] for b in e["deciles"]) == n


class _Client:
    def scheduler_info(self):
        return {"workers": {"w": {}}}


def test_rows_run_whole(tmp_path):
    with pytest.raises(ValueError, match="not yet available for rows"):
        dualpeg.tolerance(FOUR_PINS, client=_Client())
    for flags in (["--shard", "0/2", "--json", "-"], ["--csv", str(tmp_path / "x.csv")]):
        message, status = cli_error("tolerance", FOUR_PINS, *flags)
        assert status == 2 and "not yet available for a study of a row of pegs" in message
    assert not (tmp_path / "x.csv").exists()


HOLE3_X = 'x = { dist = "band", nominal = 15.0, tol = 0.006, read = "normal" }'


def last_replaced(text, old, new):
    head, _, tail = text.rpartition(old)  # the last: the holes come after the pegs
    return head + new + tail


@pytest.mark.parametrize("edit,field", [
    (lambda t: t.replace('r = { dist = "band", nominal = 5.0, dev = [-0.0045, 0.0], read = "uniform" }',
                         'r = { dist = "normal", mean = 5.0, sd = 2.0 }', 1), "peg1.r"),
    (lambda t: last_replaced(t, HOLE3_X, 'x = { dist = "uniform", lo = 2.0, hi = 1.0 }'), "hole3.x"),
    (lambda t: t.replace("depth = 4.0", "depth = 4.0\ntheta0 = 0.001"), "theta0"),
])
def test_bad_row_studies_name_the_entry(tmp_path, edit, field):
    text = open(FOUR_PINS).read()
    bad = tmp_path / "bad.toml"
    bad.write_text(edit(text))
    assert bad.read_text() != text
    with pytest.raises(ValueError, match=rf": {field}[ :]"):
        dualpeg.tolerance(bad, samples=10)
    message, status = cli_error("tolerance", str(bad), "--samples", "10")
    assert status == 2 and f": {field}" in message
