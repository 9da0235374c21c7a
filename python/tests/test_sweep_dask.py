"""A sweep on a real distributed engine (issue 25): the shards of a walk sweep as tasks on a
Dask LocalCluster of two worker processes (tools/sweeps/dask_sweep.py), one worker killed
(SIGKILL) while its shard runs, the shard resumed by the task's next attempt with --resume,
and the merge byte-identical to the single run.

Skipped, saying so, where Dask distributed is not installed (CI installs it: .ci/run).
"""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import ROOT, _xtask_cmd

distributed = pytest.importorskip(
    "distributed",
    reason="Dask distributed is not installed (pip install dask distributed): "
    "the sweep-on-Dask test needs it",
)

sys.path.insert(0, os.path.join(ROOT, "tools", "sweeps"))
import dask_sweep  # noqa: E402

SHARDS = 4
VARIANTS = 40
COMPARED = [
    "results.jsonl", "results.csv", "table.md", "sensitivity.md", "sensitivity.csv",
    "sensitivity.json", "pareto.json", "summary.json", "sweep.json",
]
SPEC = {
    "name": "dask-walk",
    "note": "40 free walks of 4 s near the default robot: long enough to kill a shard mid-way",
    "design": {"method": "sobol", "count": VARIANTS, "seed": 5},
    "parameters": [
        {"name": "/segments/trunk/mass_kg", "min": 33.0, "max": 40.0},
        {"name": "thigh_length_m", "min": 0.31, "max": 0.335},
    ],
    "analyses": {"walk": {"seconds": 4, "seed": 1}},
    "objective": {"metric": "walk.cost_of_transport"},
}


def lines(path):
    try:
        with open(path) as f:
            return sum(1 for line in f if line.endswith("\n"))
    except FileNotFoundError:
        return 0


def attempts(out, i):
    try:
        with open(dask_sweep.attempts_file(out, i)) as f:
            return [line.split() for line in f if line.strip()]
    except FileNotFoundError:
        return []


def test_shards_on_dask_survive_a_killed_worker_and_merge_to_the_single_run(tmp_path):
    cmd = _xtask_cmd()
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(SPEC))
    whole = tmp_path / "whole"
    env = dict(os.environ, RAYON_NUM_THREADS="2")
    p = subprocess.run(cmd + ["sweep", "--spec", str(spec), "--out", str(whole)],
                       cwd=ROOT, env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    out = str(tmp_path / "dask")
    per_shard = VARIANTS // SHARDS
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        futures, merge = dask_sweep.submit_sweep(client, cmd, str(spec), out, SHARDS, threads=1)
        # Wait until some shard is part-way (≥ 2 rows, ≥ 3 still to do), then kill the worker
        # process running it: the nanny starts a new worker, the scheduler runs the task again.
        killed, deadline = None, time.monotonic() + 60
        while killed is None and time.monotonic() < deadline:
            for i in range(SHARDS):
                n, a = lines(os.path.join(dask_sweep.shard_dir(out, i), "results.jsonl")), attempts(out, i)
                if a and 2 <= n <= per_shard - 3:
                    os.kill(int(a[-1][1]), signal.SIGKILL)
                    killed = (i, n, int(a[-1][1]))
                    break
            time.sleep(0.02)
        assert killed is not None, "no shard was seen part-way"
        result = merge.result(timeout=120)
        shard_results = client.gather(futures)
    assert "error" not in result, result
    i, rows_then, pid = killed
    # The shard ran twice, the second time in another worker process, and the second attempt
    # resumed: it ran only the variants the first had not finished.
    a = attempts(out, i)
    assert len(a) >= 2 and int(a[-1][1]) != pid, a
    assert shard_results[i]["pid"] != pid
    with open(os.path.join(dask_sweep.shard_dir(out, i), "run.json")) as f:
        ran = json.load(f)["variants_run"]
    assert ran <= per_shard - rows_then, (ran, rows_then)
    print(f"shard {i}: worker {pid} killed after {rows_then} of {per_shard} rows; "
          f"attempts {[x[1] for x in a]}; the resumed attempt ran {ran}")
    # Every variant once, and the merged files byte-identical to the single run's.
    merged = result["merged"]
    for name in COMPARED:
        with open(os.path.join(merged, name), "rb") as f, open(whole / name, "rb") as g:
            assert f.read() == g.read(), f"{name} differs between the Dask merge and the single run"
