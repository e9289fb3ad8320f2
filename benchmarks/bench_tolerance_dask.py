"""Dask scaling of a tolerance study (issue 14): dualpeg.tolerance on a
LocalCluster of 1 worker and of 2 workers, same study, same shards, and the
ratio of their wall-clock times. Run once by hand (not by ctest); the issue
asks for >= 1.7x on a run of at least 30 s.

    PYTHONPATH=build/python \\
        /usr/bin/python3 benchmarks/bench_tolerance_dask.py [--samples N] [--shards K]

Prints one line per cluster size: wall seconds, the CPU seconds of the
finished child processes (the cluster's workers, which run the shards in
process through the module), the load
average before and after, and at the end the ratio and whether the two
reports are equal byte for byte (they must be).
"""
import argparse
import os
import pathlib
import resource
import time

from dask.distributed import Client, LocalCluster

from dualpeg.tolerance import tolerance_json

HERE = pathlib.Path(__file__).resolve().parent
STUDY = HERE.parent / "examples/tolerance/dowel-pins-h7h6.toml"


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(workers, samples, shards):
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        client.wait_for_workers(workers)
        load0 = os.getloadavg()[0]
        t0 = time.perf_counter()
        report = tolerance_json(STUDY, client=client, samples=samples, seed=3, shards=shards)
        wall = time.perf_counter() - t0
        load1 = os.getloadavg()[0]
    return wall, report, load0, load1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=40_000_000)
    ap.add_argument("--shards", type=int, default=16)
    a = ap.parse_args()
    results = {}
    for workers in (1, 2):
        wall, report, load0, load1 = timed(workers, a.samples, a.shards)
        results[workers] = (wall, report)
        print(f"{workers} worker(s): {wall:.1f} s wall for {a.samples} samples "
              f"({a.samples / wall / 1e6:.2f} M samples/s); load average {load0:.2f} -> {load1:.2f}")
    ratio = results[1][0] / results[2][0]
    print(f"speed-up 2 workers / 1 worker: {ratio:.2f}x; reports equal: {results[1][1] == results[2][1]}")
    print(f"CPU seconds of the child processes (all runs): {children_cpu():.1f}")


if __name__ == "__main__":
    main()
