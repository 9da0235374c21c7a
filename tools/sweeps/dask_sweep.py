#!/usr/bin/env python3
"""A biped design sweep on Dask distributed: one task per shard, then the merge as a task.

    python tools/sweeps/dask_sweep.py --spec SPEC --out DIR --shards N            # LocalCluster
    python tools/sweeps/dask_sweep.py --spec SPEC --out DIR --shards N --scheduler tcp://HOST:8786

Task I runs `BIN sweep --spec SPEC --out DIR/shard-I --shard I/N --resume`, so a task that
runs again -- its worker died or was pre-empted, or it raised and Dask retried it -- continues
its shard where the earlier attempt stopped; the merge task then writes DIR/merged,
byte-identical to an unsharded `sweep --spec SPEC` (docs/sweeps.md).

* Without --scheduler: a LocalCluster of --workers worker processes (default 2), one task
  slot each, each shard using --threads threads (default: the cores shared out).
* With --scheduler: any running Dask cluster (`dask scheduler` + `dask worker` on each node,
  dask-jobqueue, dask-kubernetes). Every worker must reach BIN, SPEC and DIR under the same
  paths: DIR on a shared file system, BIN built once where all nodes see it (or the same path
  on each).

BIN: --bin, else $BIPED_XTASK, else $BIN, else target/release/xtask of this checkout (a
command line, split like a shell would: "cargo run --release -p xtask --" works too).

A shard's process dies with its worker (Linux: `setpriv --pdeathsig KILL`); where it cannot
(another OS, or a worker cut off from the scheduler that keeps running), the shard directory's
lock makes the next attempt wait for the earlier one rather than write the same log twice.
"""

import argparse
import os
import shlex
import shutil
import socket
import subprocess
import sys
import time
import uuid

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LOCKED = "another sweep process is writing this directory"


def xtask_command(bin_arg=None):
    """The biped command as an argument list (module docstring: BIN)."""
    cmd = bin_arg or os.environ.get("BIPED_XTASK") or os.environ.get("BIN")
    if not cmd:
        cmd = shlex.quote(os.path.join(ROOT, "target", "release", "xtask"))
    return shlex.split(cmd)


def _dies_with_parent():
    """A prefix that makes the shard process die when its worker process does (Linux)."""
    if sys.platform.startswith("linux") and shutil.which("setpriv"):
        return ["setpriv", "--pdeathsig", "KILL", "--"]
    return []


def shard_dir(out, index):
    return os.path.join(out, f"shard-{index}")


def attempts_file(out, index):
    """One line per attempt at shard `index`: host, worker pid, start time."""
    return os.path.join(out, f".shard-{index}.attempts")


def _bad_input(p):
    """The one-line error of a run that exited 2 (bad input: a retry cannot help), or None."""
    if p.returncode == 2 and LOCKED not in p.stderr:
        lines = p.stderr.strip().splitlines()
        return lines[-1].removeprefix("error: ") if lines else "exit 2"
    return None


def run_shard(cmd, spec, out, index, count, threads=None, lock_wait_s=600.0):
    """One shard as a Dask task (runs on a worker). Bad input (exit 2) is returned as
    `{"error": line}`; any other failure raises, so Dask retries the task."""
    os.makedirs(out, exist_ok=True)
    with open(attempts_file(out, index), "a") as f:
        f.write(f"{socket.gethostname()} {os.getpid()} {time.time():.3f}\n")
    argv = _dies_with_parent() + list(cmd)
    argv += ["sweep", "--spec", spec, "--out", shard_dir(out, index)]
    argv += ["--shard", f"{index}/{count}", "--resume"]
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    deadline = time.monotonic() + lock_wait_s
    t0 = time.monotonic()
    while True:
        p = subprocess.run(argv, env=env, capture_output=True, text=True)
        if p.returncode == 0:
            return {
                "shard": index,
                "host": socket.gethostname(),
                "pid": os.getpid(),
                "seconds": time.monotonic() - t0,
                "stdout": p.stdout.strip(),
            }
        if _bad_input(p):
            return {"shard": index, "error": _bad_input(p)}
        if LOCKED in p.stderr and time.monotonic() < deadline:
            time.sleep(1.0)  # an earlier attempt still runs: let it end, then resume
            continue
        raise RuntimeError(f"shard {index}/{count} failed (exit {p.returncode}): {p.stderr.strip()}")


def run_merge(cmd, out, count, *shards_done):
    """The merge as a Dask task, after every shard (`shards_done`: their results)."""
    failed = [r for r in shards_done if "error" in r]
    if failed:
        return {"error": f"shard {failed[0]['shard']}: {failed[0]['error']}", "shards": list(shards_done)}
    dirs = [shard_dir(out, i) for i in range(count)]
    merged = os.path.join(out, "merged")
    p = subprocess.run(list(cmd) + ["sweep", "merge", "--out", merged] + dirs, capture_output=True, text=True)
    if _bad_input(p):
        return {"error": f"merge: {_bad_input(p)}", "shards": list(shards_done)}
    if p.returncode != 0:
        raise RuntimeError(f"merge failed (exit {p.returncode}): {p.stderr.strip()}")
    return {"merged": merged, "stdout": p.stdout.strip(), "shards": list(shards_done)}


def submit_sweep(client, cmd, spec, out, shards, threads=None, retries=3):
    """Submits the shard tasks and the merge task; returns (shard futures, merge future)."""
    spec, out = os.path.abspath(spec), os.path.abspath(out)
    if __name__ != "__main__":
        # Imported (a test, a user's script): send these functions by value, so the workers
        # need not have tools/sweeps on their path.
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    token = uuid.uuid4().hex[:8]
    futures = [
        client.submit(
            run_shard, cmd, spec, out, i, shards, threads,
            key=f"biped-shard-{i}-of-{shards}-{token}", retries=retries, pure=False,
        )
        for i in range(shards)
    ]
    merge = client.submit(run_merge, cmd, out, shards, *futures, key=f"biped-merge-{token}", retries=retries, pure=False)
    return futures, merge


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spec", required=True, help="the sweep spec (JSON)")
    ap.add_argument("--out", required=True, help="directory of the shards and of merged/")
    ap.add_argument("--shards", type=int, required=True, help="number of shards (tasks)")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://HOST:8786)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--threads", type=int, help="threads per shard (RAYON_NUM_THREADS)")
    ap.add_argument("--bin", help="the biped command (default: $BIPED_XTASK, $BIN, target/release/xtask)")
    ap.add_argument("--retries", type=int, default=3, help="retries of a task that raised (default 3)")
    a = ap.parse_args(argv)
    if a.shards < 1:
        ap.error("--shards must be at least 1")
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        sys.exit("dask_sweep.py needs Dask distributed: pip install dask distributed")
    cmd = xtask_command(a.bin)
    if a.scheduler:
        client, cluster, threads = Client(a.scheduler), None, a.threads
    else:
        cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
        threads = a.threads or max(1, (os.cpu_count() or 1) // a.workers)
    try:
        t0 = time.monotonic()
        futures, merge = submit_sweep(client, cmd, a.spec, a.out, a.shards, threads, a.retries)
        for f in as_completed(futures):
            r = f.result()
            if "error" in r:
                print(f"shard {r['shard']}/{a.shards}: {r['error']}", file=sys.stderr)
            else:
                print(f"shard {r['shard']}/{a.shards} done on {r['host']} (worker pid {r['pid']}, {r['seconds']:.1f} s)")
        m = merge.result()
        if "error" in m:
            print(f"error: {m['error']}", file=sys.stderr)
            return 2
        print(m["stdout"])
        print(f"{a.shards} shards and the merge in {time.monotonic() - t0:.1f} s: {m['merged']}")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    sys.exit(main())
