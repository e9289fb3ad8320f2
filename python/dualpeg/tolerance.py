"""Tolerance studies, locally or on a Dask cluster: ``tolerance(study, client=None)``.

The samples of a study are split into shards; each shard is a pure function of
(study text, samples, seed, I, N) because sample i draws from a counter-based
stream keyed by (seed, i) (lib tolerance.hpp), and a shard's partial result
holds only integer counts. So the shards can run anywhere, in any order, and
adding their counts gives the report of one run, bit for bit.

Everything runs in this process through the C++ io layer (dualpeg::io: the
study file, the partials and the report of ``dualpeg tolerance``), no command
needed: without a client the study runs here; with a
``dask.distributed.Client`` every shard is one task on the cluster, which gets
the study's text (the workers need no shared file system) and returns the
partial result's text, and the partials are merged here.

Typical use::

    from dask.distributed import Client, LocalCluster
    from dualpeg.tolerance import tolerance
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        report = tolerance("examples/tolerance/dowel-pins-h7h6.toml", client=client)
    report["outcomes"]["wedges"]["probability"], report["outcomes"]["wedges"]["wilson95"]

Errors: bad input raises ValueError with the message ``dualpeg tolerance``
prints after "dualpeg: " (its flags named by this module's keywords: samples,
seed, threads). The study file is read by the command's own capped reader
(4 MiB). Ctrl-C stops a run with KeyboardInterrupt.
"""
import json as _json
import os as _os

from . import _dualpeg
from ._arguments import whole as _whole

__all__ = ["tolerance", "tolerance_json", "run_shard"]


def _texts(samples, seed):
    """samples and seed as the decimal text the C++ side reads with the
    command's grammar and ranges (one range for the command and Python); here
    only that they are whole numbers."""
    return (None if samples is None else str(_whole(samples, "samples")),
            None if seed is None else str(_whole(seed, "seed")))


def run_shard(study_text, index, count, samples=None, seed=None):
    """Shard ``index`` of ``count`` of the study given as TOML text: the partial
    result's JSON text (as ``dualpeg tolerance --shard I/N --json -``). Runs
    where it is called (a Dask worker)."""
    return _dualpeg._tolerance_shard(study_text, str(_whole(index, "index")),
                                     str(_whole(count, "count")), *_texts(samples, seed))


def tolerance_json(study, client=None, samples=None, seed=None, shards=None, threads=None):
    """The report of ``dualpeg tolerance STUDY --json -`` as text.

    study: path of a study file (TOML). client: a dask.distributed Client, or
    None to run locally with ``threads`` threads (default 1). shards: the
    number of pieces on the cluster (default: 4 per worker); the result does
    not depend on it. shards without a client, or threads with one (each shard
    is one task), is refused rather than ignored.
    """
    path = _os.fspath(study)
    if client is None:
        if shards is not None:
            raise ValueError("shards needs a client (a dask.distributed Client): a local run is "
                             "one process")
        return _dualpeg._tolerance_json(path, *_texts(samples, seed),
                                        str(1 if threads is None else _whole(threads, "threads")))
    if threads is not None:
        raise ValueError("threads is for a local run (client=None): on a client each shard is "
                         "one task")
    text = _dualpeg._read_input_file(path)  # the command's capped reader
    _dualpeg._tolerance_check(text, path, *_texts(samples, seed))  # errors name the file
    if shards is None:
        count = 4 * max(1, len(client.scheduler_info()["workers"]))
    else:
        count = _whole(shards, "shards")
        if count < 1:
            raise ValueError(f"shards must be >= 1 (got {count})")
    futures = [client.submit(run_shard, text, i, count, samples, seed, pure=False)
               for i in range(count)]
    return _dualpeg._tolerance_merge(client.gather(futures))


def tolerance(study, client=None, samples=None, seed=None, shards=None, threads=None):
    """The report of a tolerance study as a dict (see tolerance_json): outcomes
    with counts, probabilities and Wilson 95 % intervals, the two-point depth
    histograms, the wedging-free depth quantiles and the sensitivity ranking."""
    return _json.loads(tolerance_json(study, client, samples, seed, shards, threads))
