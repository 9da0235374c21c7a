"""Shared fixtures: paths, the default robot, and the CLI (`cargo xtask ... --json`) whose
output every binding is compared against.

The CLI runs as `$BIPED_XTASK` when set (a built xtask binary), else as
`cargo run -q --profile test -p xtask --` from the repository root (CI has built that
profile before pytest runs, so it costs nothing there).
"""

import json
import os
import shlex
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIXTURES = os.path.join(ROOT, "fixtures")


def fixture_path(*parts):
    return os.path.join(FIXTURES, *parts)


def report_number(key):
    """A number of the design report (fixtures/report_numbers.json)."""
    with open(fixture_path("report_numbers.json")) as f:
        for n in json.load(f):
            if n["id"] == key:
                return n["value"]
    raise KeyError(key)


def _xtask_cmd():
    env = os.environ.get("BIPED_XTASK")
    if env:
        return shlex.split(env)
    return ["cargo", "run", "-q", "--profile", "test", "-p", "xtask", "--"]


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI with the given arguments and returns its parsed JSON stdout."""

    def run(*args):
        out = subprocess.run(_xtask_cmd() + list(args), cwd=ROOT, capture_output=True, text=True)
        if out.returncode != 0:
            raise RuntimeError(f"xtask {' '.join(args)} failed ({out.returncode}): {out.stderr.strip()}")
        return json.loads(out.stdout)

    return run


@pytest.fixture(scope="session")
def cli_run():
    """Runs the CLI with the given arguments (files as output); returns its stdout."""

    def run(*args):
        out = subprocess.run(_xtask_cmd() + list(args), cwd=ROOT, capture_output=True, text=True)
        if out.returncode != 0:
            raise RuntimeError(f"xtask {' '.join(args)} failed ({out.returncode}): {out.stderr.strip()}")
        return out.stdout

    return run


@pytest.fixture(scope="session")
def cli_error():
    """Runs the CLI expecting failure; returns (exit code, the error line without 'error: ')."""

    def run(*args):
        out = subprocess.run(_xtask_cmd() + list(args), cwd=ROOT, capture_output=True, text=True)
        line = out.stderr.strip().splitlines()[-1] if out.stderr.strip() else ""
        return out.returncode, line.removeprefix("error: ")

    return run


@pytest.fixture(scope="session")
def robot():
    import biped

    return biped.Robot.default()
