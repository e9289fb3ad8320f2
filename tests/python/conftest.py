"""Shared helpers: run the built `dualpeg` command (DUALPEG_CLI) and read its JSON."""
import json
import os
import subprocess

import pytest

CLI = os.environ.get("DUALPEG_CLI", "")
SOURCE_DIR = os.environ.get("DUALPEG_SOURCE_DIR", "")


def run_cli(*args, check=True):
    """Runs `dualpeg ARGS` (an argument vector, no shell); returns CompletedProcess."""
    assert CLI and os.path.exists(CLI), "DUALPEG_CLI must name the built dualpeg command"
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"dualpeg {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
    return p


def cli_json(*args):
    return json.loads(run_cli(*args).stdout)


def cli_error(*args):
    """The CLI's message for bad input (stderr without 'dualpeg: '), and its status."""
    p = run_cli(*args, check=False)
    assert p.returncode != 0
    line = p.stderr.strip()
    assert line.startswith("dualpeg: "), line
    return line[len("dualpeg: "):], p.returncode


@pytest.fixture
def tmp_csv(tmp_path):
    return tmp_path
