"""Tolerance studies on a Dask cluster: ``tolerance(study, client=None)``.

The samples of a study are split into shards (``dualpeg tolerance --shard I/N``);
each shard is a pure function of (study text, samples, seed, I, N) because
sample i draws from a counter-based stream keyed by (seed, i) (lib
tolerance.hpp), and a shard's partial result holds only integer counts. So the
shards can run anywhere, in any order, and ``dualpeg tolerance merge`` adds
their counts into the report of one run, bit for bit.

Without a client the study runs in one local process. With a
``dask.distributed.Client`` every shard is one task on the cluster; the task
runs the ``dualpeg`` command (found as $DUALPEG_CLI, else the one of the same
build tree or install, else ``dualpeg`` on PATH; on each worker) with an argument vector, never through a shell, and returns
the partial result's text, so the workers need no shared file system.

Typical use::

    from dask.distributed import Client, LocalCluster
    from dualpeg.tolerance import tolerance
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        report = tolerance("examples/tolerance/dowel-pins-h7h6.toml", client=client)
    report["outcomes"]["wedges"]["probability"], report["outcomes"]["wedges"]["wilson95"]

Errors: the command's one-line message as ValueError (bad input, exit 2; the
flags this module passes named by their keywords) or RuntimeError (anything
else). The study file is read only by the command's own capped reader (4 MiB):
by the command for a local run, through the module for a cluster run.
"""
import json as _json
import os as _os
import pathlib as _pathlib
import shutil as _shutil
import subprocess as _subprocess
import tempfile as _tempfile

from . import _dualpeg
from ._arguments import whole as _whole
from ._paths import CLI_FROM_PACKAGE as _CLI_FROM_PACKAGE

__all__ = ["tolerance", "tolerance_json", "run_shard"]


def _program(program=None):
    beside = (_pathlib.Path(__file__).resolve().parent / _CLI_FROM_PACKAGE).resolve()
    found = (program or _os.environ.get("DUALPEG_CLI")
             or (str(beside) if _os.access(beside, _os.X_OK) else None) or _shutil.which("dualpeg"))
    if not found:
        raise RuntimeError("the dualpeg command was not found: set $DUALPEG_CLI or put it on PATH")
    return str(found)


# The command's flags that stand for this module's keywords: its messages
# name the keyword instead.
_KEYWORDS = {"--samples": "samples", "--seed": "seed", "--threads": "threads"}


def _run(argv):
    done = _subprocess.run(argv, stdout=_subprocess.PIPE, stderr=_subprocess.PIPE, text=True,
                           check=False)
    if done.returncode == 2:
        message = done.stderr.strip().removeprefix("dualpeg: ")
        for flag, keyword in _KEYWORDS.items():
            message = message.replace(flag, keyword)
        raise ValueError(message)
    if done.returncode != 0:
        raise RuntimeError(done.stderr.strip() or f"dualpeg exited with {done.returncode}")
    return done.stdout


def _options(samples, seed):
    """--samples/--seed for the command, which checks their range (one range for
    the command and Python); here only that they are whole numbers."""
    argv = []
    if samples is not None:
        argv += ["--samples", str(_whole(samples, "samples"))]
    if seed is not None:
        argv += ["--seed", str(_whole(seed, "seed"))]
    return argv


def run_shard(study_text, index, count, samples=None, seed=None, program=None):
    """Shard ``index`` of ``count`` of the study given as TOML text: the partial
    result's JSON text. Runs where it is called (a Dask worker)."""
    with _tempfile.TemporaryDirectory(prefix="dualpeg-shard-") as tmp:
        study = _pathlib.Path(tmp) / "study.toml"
        study.write_text(study_text)
        return _run([_program(program), "tolerance", "--shard", f"{index}/{count}", "--json", "-"]
                    + _options(samples, seed) + ["--", str(study)])


def tolerance_json(study, client=None, samples=None, seed=None, shards=None, threads=None,
                   program=None):
    """The report of ``dualpeg tolerance STUDY --json -`` as text.

    study: path of a study file (TOML). client: a dask.distributed Client, or
    None to run locally with ``threads`` threads (default 1). shards: the
    number of pieces on the cluster (default: 4 per worker); the result does
    not depend on it. shards without a client, or threads with one (each shard
    is one task), is refused rather than ignored.
    """
    path = _os.fspath(study)
    options = _options(samples, seed)
    if client is None:
        if shards is not None:
            raise ValueError("shards needs a client (a dask.distributed Client): a local run is "
                             "one process")
        return _run([_program(program), "tolerance", "--json", "-", "--threads",
                     str(1 if threads is None else _whole(threads, "threads"))]
                    + options + ["--", path])
    if threads is not None:
        raise ValueError("threads is for a local run (client=None): on a client each shard is "
                         "one task")
    text = _dualpeg._read_input_file(path)  # the command's capped reader
    if shards is None:
        count = 4 * max(1, len(client.scheduler_info()["workers"]))
    else:
        count = _whole(shards, "shards")
        if count < 1:
            raise ValueError(f"shards must be >= 1 (got {count})")
    futures = [client.submit(run_shard, text, i, count, samples, seed, program, pure=False)
               for i in range(count)]
    parts = client.gather(futures)
    with _tempfile.TemporaryDirectory(prefix="dualpeg-merge-") as tmp:
        files = []
        for i, part in enumerate(parts):
            f = _pathlib.Path(tmp) / f"part{i}.json"
            f.write_text(part)
            files.append(str(f))
        return _run([_program(program), "tolerance", "merge"] + files + ["--json", "-"])


def tolerance(study, client=None, samples=None, seed=None, shards=None, threads=None, program=None):
    """The report of a tolerance study as a dict (see tolerance_json): outcomes
    with counts, probabilities and Wilson 95 % intervals, the two-point depth
    histograms, the wedging-free depth quantiles and the sensitivity ranking."""
    return _json.loads(tolerance_json(study, client, samples, seed, shards, threads, program))
