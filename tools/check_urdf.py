#!/usr/bin/env python3
"""Cross-check biped-dyn's planar model against Pinocchio and MuJoCo through the URDF export.

Exports the URDF (`cargo xtask export-urdf`), loads it in Pinocchio (`pip install pin`) and
MuJoCo (`pip install mujoco`), and at a few configurations compares the mass matrix D(q)
(Pinocchio CRBA, MuJoCo mj_fullM) and the bias forces C(q, q̇)q̇ + G(q) (Pinocchio
`nonLinearEffects`, MuJoCo `qfrc_bias`) with `cargo xtask dyn --json`. Prints the largest
differences; exit code 1 if any exceeds 1e-9 (relative to the largest entry).

Usage: python tools/check_urdf.py [--xtask PATH_TO_XTASK_BINARY]
(default: `cargo xtask`, run from the repository root).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

BOUND = 1e-9  # kg and kg·m² floor for MuJoCo's massless carrier links
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CONFIGS = [
    ([0.0, 0.7, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0] * 9),
    ([0.1, 0.7, 0.1, 0.2, -0.3, 0.1, -0.2, -0.5, 0.05], [0.1, 0.0, 0.5, 1.0, -1.0, 0.5, 0.2, 0.3, -0.4]),
    ([-0.3, 0.9, -0.4, 1.2, -1.1, 0.6, -0.7, -0.2, -0.5], [0.5, -0.3, -1.0, 2.0, 1.5, -3.0, -1.0, 2.5, 1.0]),
    ([0.2, 0.5, 0.8, -0.6, -1.4, 0.9, 1.0, -2.0, -0.8], [-0.2, 1.0, 2.0, -1.5, 3.0, 1.0, 0.5, -2.0, 2.5]),
]


def xtask(cmd, args):
    base = cmd.split() if cmd else ["cargo", "xtask"]
    out = subprocess.run(base + args, cwd=ROOT, check=True, capture_output=True, text=True)
    return out.stdout


def ours(cmd, q, v):
    txt = xtask(cmd, ["dyn", "--q", ",".join(map(str, q)), "--qd", ",".join(map(str, v)), "--json"])
    d = json.loads(txt)
    return d["gravity"], np.array(d["D"]), np.array(d["Cqd"]) + np.array(d["G"]), np.array(d["qdd"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--xtask", default=os.environ.get("XTASK"), help="xtask binary (default: cargo xtask)")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp()
    urdf = os.path.join(tmp, "biped.urdf")
    xtask(a.xtask, ["export-urdf", "--out", urdf])
    worst = {}
    import pinocchio as pin

    pm = pin.buildModelFromUrdf(urdf)
    names = [pm.names[i] for i in range(1, pm.njoints)]
    print("Pinocchio", pin.__version__, "joints:", names, "nq", pm.nq, "nv", pm.nv)
    assert pm.nq == 9 and pm.nv == 9, "expected 9 coordinates"
    pd = pm.createData()
    try:
        import mujoco

        # MuJoCo refuses massless moving bodies (the two carriers of the prismatic joints).
        # Give them a floor mass with MuJoCo's own compiler option and subtract its exact
        # contribution below: base_x (x only) and base_z (x and z) each get BOUND kg.
        text = open(urdf).read()
        text = text.replace("<link name=\"world\"/>", f"<mujoco><compiler boundmass=\"{BOUND}\" boundinertia=\"{BOUND}\"/></mujoco>\n  <link name=\"world\"/>", 1)
        mj_urdf = os.path.join(tmp, "biped_mujoco.urdf")
        open(mj_urdf, "w").write(text)
        mm = mujoco.MjModel.from_xml_path(mj_urdf)
        md = mujoco.MjData(mm)
        mj_names = [mujoco.mj_id2name(mm, mujoco.mjtObj.mjOBJ_JOINT, i) for i in range(mm.njnt)]
        print("MuJoCo", mujoco.__version__, "joints:", mj_names, "nv", mm.nv)
    except Exception as e:  # report and continue with Pinocchio only
        print("MuJoCo could not load the URDF:", e)
        mm = None
    for q, v in CONFIGS:
        g, D, b, qdd = ours(a.xtask, q, v)
        pm.gravity.linear = np.array([0.0, 0.0, -g])
        qa, va = np.array(q), np.array(v)
        M = pin.crba(pm, pd, qa)
        M = np.triu(M) + np.triu(M, 1).T
        nle = pin.nonLinearEffects(pm, pd, qa, va)
        # ABA's q̈ (no torque) against our forward dynamics.
        aba = pin.aba(pm, pd, qa, va, np.zeros(9))
        res = {"pin D": np.abs(M - D).max(), "pin Cqd+G": np.abs(nle - b).max(), "pin qdd (ABA)": np.abs(aba - qdd).max()}
        if mm is not None:
            mm.opt.gravity[:] = [0.0, 0.0, -g]
            md.qpos[:] = qa
            md.qvel[:] = va
            mujoco.mj_forward(mm, md)
            Mj = np.zeros((mm.nv, mm.nv))
            try:
                mujoco.mj_fullM(mm, md, Mj)  # MuJoCo ≥ 3.3 signature
            except TypeError:
                mujoco.mj_fullM(mm, Mj, md.qM)
            Mj[0, 0] -= 2 * BOUND
            Mj[1, 1] -= BOUND
            bias = md.qfrc_bias.copy()
            bias[1] -= BOUND * g
            res["mujoco D"] = np.abs(Mj - D).max()
            res["mujoco Cqd+G"] = np.abs(bias - b).max()
        scale = max(np.abs(D).max(), np.abs(b).max())
        print("q =", q)
        for k, val in res.items():
            print(f"   max |{k} ours - theirs| = {val:.3e}  (relative {val / scale:.2e})")
            worst[k] = max(worst.get(k, 0.0), val / scale)
    print("worst relative differences:", {k: f"{val:.2e}" for k, val in worst.items()})
    sys.exit(0 if all(val < 1e-9 for val in worst.values()) else 1)


if __name__ == "__main__":
    main()
