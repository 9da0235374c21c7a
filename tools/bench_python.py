#!/usr/bin/env python3
"""Time the biped Python package beside Pinocchio's Python API on the same machine
(docs/python.md, "Speed").

- Forward kinematics of the robot's 7-joint leg chain on 30 000 seeded poses within the
  joint limits: `biped.fk_many` (one batch call) and `biped.fk` (one call per pose) against
  Pinocchio `forwardKinematics` called per pose from Python on a 7-revolute-joint chain
  built with the same DH frames (Pinocchio has no batch FK in Python).
- Inverse dynamics over a 10 s trajectory sampled at 1 kHz (10 001 states, the planar
  9-DOF model): `biped.inverse_dynamics` on the (n, 9) arrays against Pinocchio `rnea`
  per state on the model from `cargo xtask export-urdf`.

Each timing is the best of --repeat runs (wall clock, time.perf_counter). Needs
`pip install pin numpy` and the biped package (a release build: `pip install crates/py`).
Usage: python tools/bench_python.py [--repeat 5] [--xtask "cargo xtask"] [--json FILE]
"""

import argparse
import json
import os
import platform
import shlex
import subprocess
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


CPU = {}


def best(f, repeat, key=None):
    """Best wall time of `repeat` runs; the best CPU time (all threads) goes to CPU[key]."""
    out, cpu = [], []
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    if key:
        CPU[key] = min(cpu)
    return min(out)


def pin_chain(pin, chain_dict):
    """A Pinocchio model of a modified-DH chain: joint i placed by Rx(α)·Tx(a)·Tz(d)·Rz(offset)
    after joint i−1, revolute about its local z (θ = q + offset)."""
    m = pin.Model()
    parent = 0
    for j in chain_dict["joints"]:
        R = pin.utils.rotate("x", j["alpha_rad"])
        p = R @ np.array([0.0, 0.0, 0.0]) + np.array([j["a"], 0.0, 0.0])
        place = pin.SE3(R, p) * pin.SE3(np.eye(3), np.array([0.0, 0.0, j["d"]])) * pin.SE3(
            pin.utils.rotate("z", j["offset_rad"]), np.zeros(3))
        parent = m.addJoint(parent, pin.JointModelRZ(), place, j["name"])
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--xtask", default="cargo xtask")
    ap.add_argument("--json", help="write the numbers to this file")
    a = ap.parse_args()
    import pinocchio as pin

    import biped

    robot = biped.Robot.default()
    leg = robot.leg_chain
    rng = np.random.default_rng(2024)
    lim = leg.limits
    n = 30_000
    Q = rng.uniform(lim[:, 0], lim[:, 1], size=(n, 7))
    res = {"machine": platform.processor() or platform.machine(), "cpus": os.cpu_count(),
           "pinocchio": pin.__version__, "biped": biped.__version__, "poses": n}

    # --- FK -------------------------------------------------------------------------------
    pm = pin_chain(pin, leg.to_dict())
    pd = pm.createData()
    pin.forwardKinematics(pm, pd, Q[0])
    T_pin = pd.oMi[pm.njoints - 1].homogeneous
    T_ours = biped.fk(leg, Q[0])
    res["fk_same_pose_max_abs_diff"] = float(np.abs(T_pin - T_ours).max())

    def pin_loop():
        for q in Q:
            pin.forwardKinematics(pm, pd, q)

    def ours_loop():
        for q in Q:
            biped.fk(leg, q)

    res["fk_many_s"] = best(lambda: biped.fk_many(leg, Q), a.repeat, "fk_many_s")
    res["fk_loop_s"] = best(ours_loop, max(1, a.repeat // 2), "fk_loop_s")
    res["pin_fk_loop_s"] = best(pin_loop, max(1, a.repeat // 2), "pin_fk_loop_s")
    # --- inverse dynamics over 10 s -------------------------------------------------------
    urdf = os.path.join(tempfile.mkdtemp(), "biped.urdf")
    subprocess.run(shlex.split(a.xtask) + ["export-urdf", "--out", urdf], cwd=ROOT, check=True,
                   capture_output=True)
    pmu = pin.buildModelFromUrdf(urdf)
    pmu.gravity.linear = np.array([0.0, 0.0, -robot.gravity_mps2])
    pdu = pmu.createData()
    t = np.linspace(0.0, 10.0, 10_001)
    w = 2 * np.pi / 1.1
    amp = np.array([0.02, 0.01, 0.05, 0.4, 0.5, 0.2, 0.4, 0.5, 0.2])
    ph = np.linspace(0, np.pi, 9)
    q = amp * np.sin(w * t[:, None] + ph)
    q[:, 0] += 1.1 * t
    q[:, 1] += robot.standing_hip_height_m
    q[:, [4, 7]] -= 0.6  # knees flexed (negative)
    qd = amp * w * np.cos(w * t[:, None] + ph)
    qd[:, 0] += 1.1
    qdd = -amp * w * w * np.sin(w * t[:, None] + ph)
    ours = biped.inverse_dynamics(q, qd, qdd, robot=robot)
    theirs = np.array([pin.rnea(pmu, pdu, q[k], qd[k], qdd[k]) for k in range(len(t))])
    res["states"] = len(t)
    res["id_max_rel_diff"] = float(np.abs(ours - theirs).max() / np.abs(theirs).max())
    res["id_batch_s"] = best(lambda: biped.inverse_dynamics(q, qd, qdd, robot=robot), a.repeat, "id_batch_s")
    res["id_single_loop_s"] = best(lambda: [biped.inverse_dynamics(q[k], qd[k], qdd[k], robot=robot) for k in range(len(t))], 1, "id_single_loop_s")
    res["pin_rnea_loop_s"] = best(lambda: [pin.rnea(pmu, pdu, q[k], qd[k], qdd[k]) for k in range(len(t))], max(1, a.repeat // 2), "pin_rnea_loop_s")

    us = lambda s, k: s / k * 1e6  # noqa: E731
    print(f"machine: {res['machine']}, {res['cpus']} CPUs; Pinocchio {res['pinocchio']}, biped {res['biped']}")
    print(f"FK, {n} poses of the 7-joint leg (same pose: max |ΔT| = {res['fk_same_pose_max_abs_diff']:.1e}):")
    print(f"  biped.fk_many (one call)          {res['fk_many_s'] * 1e3:8.2f} ms  {us(res['fk_many_s'], n):7.3f} µs/pose")
    print(f"  biped.fk (one call per pose)      {res['fk_loop_s'] * 1e3:8.2f} ms  {us(res['fk_loop_s'], n):7.3f} µs/pose")
    print(f"  pinocchio.forwardKinematics loop  {res['pin_fk_loop_s'] * 1e3:8.2f} ms  {us(res['pin_fk_loop_s'], n):7.3f} µs/pose")
    print(f"  speed-up of fk_many over Pinocchio per pose: {res['pin_fk_loop_s'] / res['fk_many_s']:.1f}x")
    k = k_states = res["states"]
    print(f"inverse dynamics, 10 s at 1 kHz = {k} states (max rel. diff to rnea {res['id_max_rel_diff']:.1e}):")
    print(f"  biped.inverse_dynamics (n, 9)     {res['id_batch_s'] * 1e3:8.2f} ms  {us(res['id_batch_s'], k):7.3f} µs/state")
    print(f"  biped.inverse_dynamics per state  {res['id_single_loop_s'] * 1e3:8.2f} ms  {us(res['id_single_loop_s'], k):7.3f} µs/state")
    print(f"  pinocchio.rnea loop               {res['pin_rnea_loop_s'] * 1e3:8.2f} ms  {us(res['pin_rnea_loop_s'], k):7.3f} µs/state")
    print(f"  speed-up of the batch over Pinocchio per state: {res['pin_rnea_loop_s'] / res['id_batch_s']:.1f}x")
    print("CPU time (all threads; robust to other load): " + ", ".join(
        f"{k} {us(v, n if k.startswith(('fk', 'pin_fk')) else k_states):.3f} µs" for k, v in CPU.items()))
    res["cpu_s"] = CPU
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
