#!/usr/bin/env python3
"""The report's kinematics example (§2.1, eq. 2.4) from Python — a notebook as a script.

Needs: the `biped` package (`pip install ./crates/py`) and numpy.
Optional: matplotlib, for `--plot` only (`pip install matplotlib`); without it `--plot` is
skipped with a one-line message and everything else runs.

Run from the repository root:

    python examples/kinematics_example.py [--plot workspace.png]

1. The worked example: q = [0, π/3, 0, 0, π/3, 0, 0] on the corrected Table 2.1 with the
   example's lengths (a5 = −10, d2 = −5, d4 = 10; fixtures/report_chain.json) gives the
   report's T (eq. 2.4), printed here beside ours. The table as printed
   (fixtures/report_chain_printed.json) does not (docs/errata.md, erratum 11).
2. The same example is outside the joint limits (erratum 12): `check_limits=True` says so.
3. The default robot's leg: the Monte Carlo workspace of eq. 2.6 (30 000 samples, as the
   report), and the batch FK of the same poses, optionally drawn with matplotlib.
"""

import argparse
import json
import os

import numpy as np

import biped

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def report_number(key):
    with open(os.path.join(ROOT, "fixtures", "report_numbers.json")) as f:
        return next(n["value"] for n in json.load(f) if n["id"] == key)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plot", help="save the workspace scatter (x-z and y-z) to this PNG")
    a = ap.parse_args()
    np.set_printoptions(precision=4, suppress=True)

    corrected = biped.Chain.load(os.path.join(ROOT, "fixtures", "report_chain.json"))
    printed = biped.Chain.load(os.path.join(ROOT, "fixtures", "report_chain_printed.json"))
    q = np.array(report_number("fk.q_rad"))
    T_report = np.array(report_number("fk.pose"))
    T = biped.fk(corrected, q)
    print("eq. 2.4, the report's T:\n", T_report)
    print("ours (corrected Table 2.1):\n", T)
    print(f"max |ΔT| = {np.abs(T - T_report).max():.2e} (the report rounds 5√3 to 8.66)")
    print(f"Table 2.1 as printed: max |ΔT| = {np.abs(biped.fk(printed, q) - T_report).max():.3f}")
    try:
        biped.fk(corrected, q, check_limits=True)
    except ValueError as e:
        print("with limits enforced:", e)

    robot = biped.Robot.default()
    leg = robot.leg_chain
    ws = biped.workspace(robot, 30_000, 1, keep_points=True)
    print(f"leg workspace (30 000 samples, seed 1): min {np.round(ws['min'], 4)} m, max {np.round(ws['max'], 4)} m, "
          f"volume {ws['volume']:.4f} m³ ({ws['occupied_voxels']} voxels of {ws['voxel'] * 1e3:.1f} mm)")
    rng = np.random.default_rng(1)
    Q = rng.uniform(leg.limits[:, 0], leg.limits[:, 1], size=(30_000, 7))
    P = biped.fk_many(leg, Q)[:, :3, 3]
    print(f"fk_many of 30 000 random poses: ankle z from {P[:, 2].min():.3f} to {P[:, 2].max():.3f} m")
    if a.plot:
        try:
            import matplotlib
        except ImportError:
            print(f"matplotlib is not installed: no figure ({a.plot}); pip install matplotlib to draw it")
            return
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        pts = ws["points"]
        fig, ax = plt.subplots(1, 2, figsize=(9, 4.5))
        ax[0].scatter(pts[:, 0], pts[:, 2], s=0.3, alpha=0.3)
        ax[0].set(xlabel="x (m)", ylabel="z (m)", title="leg workspace, side view", aspect="equal")
        ax[1].scatter(pts[:, 1], pts[:, 2], s=0.3, alpha=0.3)
        ax[1].set(xlabel="y (m)", ylabel="z (m)", title="front view", aspect="equal")
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)
        print("wrote", a.plot)


if __name__ == "__main__":
    main()
