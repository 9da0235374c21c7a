#!/usr/bin/env python3
"""MuJoCo's 100 000 `mj_step` of the exported robot: the reference the stride planner's wall
time is compared with (issue 26, docs/performance.md "The stride plan").

The MJCF is the one `cargo xtask export-mjcf --robot fixtures/robot.json --out target/robot.xml`
writes (0.1 ms Euler steps, the free walk's rubber sole mapped onto MuJoCo's contact, four
contact spheres and floor-only capsules). Three workloads, each `--steps` steps from the
`standing` keyframe, best and median of `--repeats` runs (wall time, time.perf_counter):

- `held`: the six leg hinges held at the standing pose by joint springs inside MuJoCo
  (stiffness 3000 N·m/rad, damping 60 N·m·s/rad, the drop test of tools/check_mjcf.py), so
  the robot stands on its four spheres the whole run; a Python loop calling mujoco.mj_step.
- `passive`: the same loop with no joint springs and zero torque (the robot folds onto the
  floor, capsules and spheres in contact).
- `held_rollout`: `held` stepped by mujoco.rollout (the loop in C, no Python per step).

The issue's figure (1.41 s for 100 000 steps on this VM) is a Python loop of mj_step: the
`held` line is the one to compare with.

Needs `pip install mujoco` (a venv under target/, e.g.
`python3 -m venv target/mujoco-bench-venv && target/mujoco-bench-venv/bin/pip install mujoco`).
Usage: python tools/bench_mujoco_steps.py [--mjcf target/robot.xml] [--steps 100000]
       [--repeats 5] [--xtask "cargo xtask"] [--json]
"""

import argparse
import json
import os
import shlex
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LEG = ["q4_hip_r", "q5_knee_r", "q6_ankle_r", "q7_hip_l", "q8_knee_l", "q9_ankle_l"]
KP, KD = 3000.0, 60.0


def load(mujoco, path, held):
    m = mujoco.MjModel.from_xml_path(path)
    key = m.key("standing").id
    if held:
        for name in LEG:
            j = m.joint(name)
            m.jnt_stiffness[j.id] = KP
            m.qpos_spring[m.jnt_qposadr[j.id]] = m.key_qpos[key][m.jnt_qposadr[j.id]]
            m.dof_damping[m.jnt_dofadr[j.id]] = KD
    d = mujoco.MjData(m)
    return m, d, key


def python_loop(mujoco, m, d, key, steps):
    mujoco.mj_resetDataKeyframe(m, d, key)
    step = mujoco.mj_step
    t0 = time.perf_counter()
    for _ in range(steps):
        step(m, d)
    return time.perf_counter() - t0, d


def c_rollout(mujoco, m, d, key, steps):
    import numpy as np
    from mujoco import rollout

    mujoco.mj_resetDataKeyframe(m, d, key)
    size = mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    state = np.zeros(size)
    mujoco.mj_getState(m, d, state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    ctrl = np.zeros((1, steps, m.nu))
    t0 = time.perf_counter()
    st, _ = rollout.rollout(m, d, state[None, :], ctrl)
    return time.perf_counter() - t0, st


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mjcf", default=os.path.join(ROOT, "target", "robot.xml"))
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--xtask", default="cargo xtask", help="command to export the MJCF if missing")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    if a.steps < 1 or a.repeats < 1:
        sys.exit("bench_mujoco_steps: --steps and --repeats must be >= 1")
    try:
        import mujoco
    except ImportError:
        sys.exit("bench_mujoco_steps: needs `pip install mujoco` (see the docstring)")
    if not os.path.exists(a.mjcf):
        cmd = shlex.split(a.xtask) + ["export-mjcf", "--robot", os.path.join(ROOT, "fixtures", "robot.json"),
                                      "--out", a.mjcf]
        subprocess.run(cmd, cwd=ROOT, check=True)
    out = {"mujoco": mujoco.__version__, "mjcf": a.mjcf, "steps": a.steps, "repeats": a.repeats}
    for name, held, fn in [("held", True, python_loop), ("passive", False, python_loop),
                           ("held_rollout", True, c_rollout)]:
        m, d, key = load(mujoco, a.mjcf, held)
        times = []
        for _ in range(a.repeats):
            try:
                t, _ = fn(mujoco, m, d, key, a.steps)
            except (ImportError, AttributeError) as e:  # rollout needs MuJoCo >= 3.1
                t = None
                out[name] = {"skipped": str(e)}
                break
            times.append(t)
        if times:
            # Contacts at the end of a Python-loop run (the rollout does not write d).
            ncon = d.ncon if fn is python_loop else None
            out[name] = {"best_s": min(times), "median_s": statistics.median(times),
                         "per_step_us": 1e6 * min(times) / a.steps, "contacts_at_end": ncon,
                         "timestep_s": m.opt.timestep}
    if a.json:
        print(json.dumps(out, indent=1))
        return
    print(f"MuJoCo {out['mujoco']}, {a.mjcf}, {a.steps} steps, best / median of {a.repeats}:")
    for name in ("held", "passive", "held_rollout"):
        r = out[name]
        if "skipped" in r:
            print(f"  {name:13s} skipped: {r['skipped']}")
        else:
            print(f"  {name:13s} {r['best_s']:.3f} / {r['median_s']:.3f} s  ({r['per_step_us']:.2f} µs/step,"
                  f" {r['contacts_at_end']} contacts at the end)")


if __name__ == "__main__":
    main()
