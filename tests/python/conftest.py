"""Shared fixtures of the repository-level Python tests (peer checks of what the CLI writes):
the repository root (tests run from it) and the `screwkit` binary under test."""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(autouse=True)
def _in_repo(monkeypatch):
    monkeypatch.chdir(REPO)


def binary():
    exe = os.environ.get("SCREWKIT_BIN") or str(REPO / "target" / "debug" / "screwkit")
    if not pathlib.Path(exe).is_file():
        pytest.fail(
            f"no screwkit binary at {exe}: build it (cargo build) or set SCREWKIT_BIN",
            pytrace=False,
        )
    return exe


def cli(*args, check=True):
    """Run the screwkit binary from the repository root; returns the CompletedProcess."""
    r = subprocess.run([binary(), *args], cwd=REPO, capture_output=True, text=True, check=False)
    if check and r.returncode != 0:
        raise AssertionError(f"screwkit {' '.join(args)} exited {r.returncode}: {r.stderr}")
    return r


def cli_json(*args):
    return json.loads(cli(*args).stdout)
