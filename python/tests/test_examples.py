"""The examples (examples/*.py) run without their optional dependency, matplotlib: the
results are printed, the figure is skipped with one line, the exit code is 0 (issue 24)."""

import os
import subprocess
import sys

import pytest

from conftest import ROOT

# Runs an example as __main__ with matplotlib made unimportable (sys.modules entry None:
# `import matplotlib` raises ImportError), whether or not it is installed.
RUNNER = (
    "import runpy, sys; sys.modules['matplotlib'] = None; "
    "path = sys.argv[1]; sys.argv = sys.argv[1:]; runpy.run_path(path, run_name='__main__')"
)

EXAMPLES = [
    ("kinematics_example.py", ["--plot", "ws.png"], "max |ΔT|"),
    ("walk_example.py", ["--seconds", "0.3", "--out", "walk.png"], "RMS tracking error"),
]


@pytest.mark.parametrize("name,args,expect", EXAMPLES)
def test_example_runs_without_matplotlib(tmp_path, name, args, expect):
    path = os.path.join(ROOT, "examples", name)
    with open(path, encoding="utf-8") as f:
        head = f.read(2000)
    assert "Optional: matplotlib" in head, "the docstring states the optional dependency"
    out = subprocess.run([sys.executable, "-c", RUNNER, path] + args, cwd=tmp_path,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert expect in out.stdout
    skipped = [ln for ln in out.stdout.splitlines() if "matplotlib is not installed" in ln]
    assert len(skipped) == 1, out.stdout
    assert not any(tmp_path.iterdir()), "no figure is written without matplotlib"
