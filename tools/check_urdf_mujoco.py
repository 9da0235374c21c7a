#!/usr/bin/env python3
"""Load the URDF of `cargo xtask export-urdf` in MuJoCo *as exported* and compare its mass
matrix and bias forces with ours (biped-dyn, report eq. 3.26-3.27) at seeded random states.

The exported URDF gives the two intermediate links of the planar base (base_x, base_z) a
negligible mass of 1e-9 kg (crates/dyn/src/urdf.rs, BASE_LINK_MASS_KG) so that MuJoCo accepts
them ("mass and inertia of moving bodies must be larger than mjMINVAL"); nothing is patched
here. Their 2e-9 kg stays in MuJoCo's D[0][0] and D[1][1] (3e-11 relative to 60 kg).

Ours: the `biped` Python package (crates/py). Needs `pip install mujoco numpy` and the package
in the same environment (docs/mujoco.md). Exit code 1 if a relative difference exceeds 1e-9.

Usage: python tools/check_urdf_mujoco.py [--states N] [--seed S] [--xtask "cargo xtask"]
"""

import argparse
import os
import shlex
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOL = 1e-9


def random_states(robot, n, seed):
    """Seeded states: trunk anywhere in the air, joints within the leg chain's limits."""
    rng = np.random.default_rng(seed)
    lim = robot.leg_chain.limits  # waist, hip abd., hip flex., hip rot., knee, ankle abd., ankle flex.
    planar = lim[[2, 4, 6]]
    out = []
    for _ in range(n):
        q = np.empty(9)
        q[0] = rng.uniform(-1, 1)
        q[1] = rng.uniform(0.6, 1.2)
        q[2] = rng.uniform(-0.6, 0.6)
        for leg in (3, 6):
            q[leg : leg + 3] = rng.uniform(planar[:, 0], planar[:, 1])
        out.append((q, rng.uniform(-3, 3, 9)))
    return out


def full_m(mujoco, m, d, out):
    """Dense M: mj_fullM(m, d, dst) since MuJoCo 3.3, mj_fullM(m, dst, qM) before."""
    try:
        mujoco.mj_fullM(m, d, out)
    except TypeError:
        mujoco.mj_fullM(m, out, d.qM)


def mujoco_terms(mujoco, m, d, adr, q, qd):
    d.qpos[:] = 0
    d.qvel[:] = 0
    d.qpos[adr] = q
    d.qvel[adr] = qd
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    full_m(mujoco, m, d, M)
    return M[np.ix_(adr, adr)], d.qfrc_bias[adr].copy()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=20)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--xtask", default="cargo xtask", help="command that runs xtask")
    a = ap.parse_args()
    import mujoco

    import biped

    robot = biped.Robot.default()
    urdf = os.path.join(tempfile.mkdtemp(), "biped.urdf")
    subprocess.run(shlex.split(a.xtask) + ["export-urdf", "--out", urdf], cwd=ROOT, check=True)
    m = mujoco.MjModel.from_xml_path(urdf)  # the file as exported: this used to fail
    d = mujoco.MjData(m)
    m.opt.gravity[:] = [0.0, 0.0, -robot.gravity_mps2]
    names = ["q1_x", "q2_z", "q3_pitch", "q4_hip_r", "q5_knee_r", "q6_ankle_r", "q7_hip_l", "q8_knee_l", "q9_ankle_l"]
    adr = np.array([m.jnt_dofadr[m.joint(n).id] for n in names])
    print(f"MuJoCo {mujoco.__version__} loaded {urdf}: nq = {m.nq}, nv = {m.nv}, bodies = {m.nbody}")
    worst_d = worst_b = 0.0
    for q, qd in random_states(robot, a.states, a.seed):
        Mj, bj = mujoco_terms(mujoco, m, d, adr, q, qd)
        D = biped.mass_matrix(q, robot=robot)
        cqd, g = biped.bias(q, qd, robot=robot)
        b = cqd + g
        worst_d = max(worst_d, np.abs(Mj - D).max() / np.abs(D).max())
        worst_b = max(worst_b, np.abs(bj - b).max() / np.abs(b).max())
    print(f"{a.states} random states (seed {a.seed}):")
    print(f"  mass matrix  max |D_mujoco - D_ours| / max |D_ours|         = {worst_d:.2e}")
    print(f"  bias forces  max |qfrc_bias - (Cq̇ + G)| / max |Cq̇ + G|      = {worst_b:.2e}")
    ok = worst_d <= TOL and worst_b <= TOL
    print("PASS" if ok else f"FAIL (tolerance {TOL:g})")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
