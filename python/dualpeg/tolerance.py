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

A study of a row of pegs (``[[peg]]``/``[[hole]]`` entries, docs/tolerance.md
"Rows of pegs") runs here only, whole (``threads`` as for two pegs): a client
and ``run_shard`` refuse it with ValueError, saying so.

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
    """One shard of a study: the partial result, as ``dualpeg tolerance --shard I/N --json -``.

    Runs where it is called (a Dask worker); the shards of a study, merged,
    give the report of one run bit for bit.

    Parameters
    ----------
    study_text : str
        The study file's text (TOML).
    index, count : int
        This shard is ``index`` of ``count`` (0 <= index < count).
    samples, seed : int, optional
        As the study's own ``samples`` and ``seed``, which they replace.

    Returns
    -------
    str
        The partial result's JSON text (integer counts only).

    Raises
    ------
    ValueError
        A bad study, or index/count/samples/seed out of range (named).

    Examples
    --------
    >>> from dualpeg.tolerance import run_shard
    >>> text = open("examples/tolerance/dowel-pins-h7h6.toml").read()
    >>> import json
    >>> part = json.loads(run_shard(text, 0, 2, samples=10))
    >>> part["format"], part["samples"], part["shard_count"]
    ('dualpeg-tolerance-partial', 10, 2)
    """
    return _dualpeg._tolerance_shard(study_text, str(_whole(index, "index")),
                                     str(_whole(count, "count")), *_texts(samples, seed))


def tolerance_json(study, client=None, samples=None, seed=None, shards=None, threads=None):
    """The report of ``dualpeg tolerance STUDY --json -``, as text.

    Parameters
    ----------
    study : str or os.PathLike
        Path of a study file (TOML; read by the command's capped reader).
    client : dask.distributed.Client, optional
        Run the shards on this cluster; None (default) runs here.
    samples, seed : int, optional
        Replace the study's own ``samples`` and ``seed``.
    shards : int, optional
        Pieces on the cluster (default: 4 per worker); the report does not
        depend on it. Only with a client.
    threads : int, optional
        Threads of a local run (default 1). Only without a client.

    Returns
    -------
    str
        The report's JSON text, byte for byte the command's.

    Raises
    ------
    ValueError
        A bad study (naming the file and key), a bad count, ``shards``
        without a client or ``threads`` with one.

    Examples
    --------
    >>> from dualpeg.tolerance import tolerance_json
    >>> tolerance_json("examples/tolerance/dowel-pins-h7h6.toml", samples=100)[:1]
    '{'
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
    """The report of a tolerance study, as a dict.

    Parameters
    ----------
    study, client, samples, seed, shards, threads
        As for :func:`tolerance_json`.

    Returns
    -------
    dict
        Outcomes with counts, probabilities and Wilson 95 % intervals, the
        two-point depth histograms, the wedging-free depth quantiles and the
        sensitivity ranking (the command's ``--json``).

    Raises
    ------
    ValueError
        As :func:`tolerance_json`.

    Examples
    --------
    >>> from dualpeg.tolerance import tolerance
    >>> report = tolerance("examples/tolerance/dowel-pins-h7h6.toml", samples=1000, seed=1)
    >>> report["samples"]
    1000
    """
    return _json.loads(tolerance_json(study, client, samples, seed, shards, threads))
