"""dualpeg.tolerance on a Dask LocalCluster of 2 workers gives the report of
the single-process run, bit for bit (issue 14)."""
import json
import os
import pathlib

from dask.distributed import Client, LocalCluster

from dualpeg.tolerance import tolerance, tolerance_json

STUDY = pathlib.Path(os.environ["DUALPEG_SOURCE_DIR"]) / "examples/tolerance/dowel-pins-h7h6.toml"


def test_local_cluster_equals_one_process():
    one = tolerance_json(STUDY, samples=40000, seed=9)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        dask = tolerance_json(STUDY, client=client, samples=40000, seed=9, shards=7)
    assert dask == one
    report = json.loads(one)
    assert report["samples"] == 40000
    assert sum(o["count"] for o in report["outcomes"].values()) == 40000
    assert report["outcomes"]["wedges"]["count"] > 0   # the comparison is not vacuous


def test_bad_study_is_a_value_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('sp = { dist = "gauss" }\n')
    try:
        tolerance(bad)
    except ValueError as e:
        assert "unknown distribution 'gauss'" in str(e)
    else:
        raise AssertionError("a bad study was accepted")
