#!/usr/bin/env python3
"""A walk of the default robot from Python, its figures drawn with matplotlib from the
returned arrays — a notebook as a script.

Needs: the `biped` package (`pip install ./crates/py`) and numpy.
Optional: matplotlib, for the figure (`pip install matplotlib`); without it the results are
printed and the figure is skipped with a one-line message.

Run from the repository root:

    python examples/walk_example.py [--mode balanced] [--seconds 3] [--out walk.png]

`biped.walk` runs biped-sim's walking simulation in one of `biped.walk_modes()`. This
example uses `balanced`, which is also walk()'s default: the free robot walking on its own
(computed-torque balance controller, swarm-tuned; no support, no residual; docs/walking.md).
`--mode supported` runs the report's experiment instead (ch. 4: PD tracking of the scaled
human gait, gains tuned online by the report's swarm), the trunk held on the reference path
by residual spring-dampers.
"""

import argparse

import numpy as np

import biped


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mode", default="balanced", choices=biped.walk_modes())
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="walk.png")
    a = ap.parse_args()
    r = biped.walk(mode=a.mode, seconds=a.seconds, seed=a.seed)
    s, x = r.summary, r.series
    print(f"{s['mode']} mode: {'fell at %.2f s' % s['fall_time_s'] if s['fell'] else 'no fall'}, "
          f"{s['distance_m']:.2f} m at {(s['mean_speed_mps'] or float('nan')):.3f} m/s (reference {s['reference_speed_mps']:.3f} m/s)")
    print("RMS tracking error (deg):", {k: round(v, 2) for k, v in s["rms_deg"].items()})

    try:
        import matplotlib
    except ImportError:
        print(f"matplotlib is not installed: no figure ({a.out}); pip install matplotlib to draw it")
        return
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = x["time"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for j, name in enumerate(["hip_l", "knee_l", "ankle_l"]):
        coord = ["q_lh", "q_lk", "q_la"][j]
        line = ax[0, 0].plot(t, np.degrees(x[coord]), label=name)[0]
        ax[0, 0].plot(t, np.degrees(x["ref_" + name]), "--", color=line.get_color(), lw=0.8)
    ax[0, 0].set(ylabel="angle (deg)", title="left leg: ours (solid) and reference (dashed), Fig. 4.3")
    ax[0, 0].legend()
    for name in biped.JOINT_NAMES:
        ax[0, 1].plot(t, x[f"tau_{name}_Nm"], label=name, lw=0.8)
    ax[0, 1].set(ylabel="torque (N·m)", title="joint torques")
    ax[0, 1].legend(ncol=2, fontsize=8)
    ax[1, 0].plot(t, x["grf_r_y_N"], label="right foot")
    ax[1, 0].plot(t, x["grf_l_y_N"], label="left foot")
    ax[1, 0].set(xlabel="t (s)", ylabel="vertical GRF (N)", title="ground reaction force")
    ax[1, 0].legend()
    if "kp_hip_l" in x:
        ax[1, 1].plot(t, x["kp_hip_l"], label="K_P left hip")
        ax[1, 1].plot(t, x["kd_hip_l"], label="K_D left hip")
        ax[1, 1].set(xlabel="t (s)", ylabel="gain", title="gains in force (swarm), Fig. 4.4")
    else:
        ax[1, 1].plot(t, np.degrees(x["q_UB"]), label="trunk pitch")
        ax[1, 1].plot(t, np.degrees(x["ref_q_UB"]), "--", label="reference pitch")
        ax[1, 1].set(xlabel="t (s)", ylabel="deg", title="trunk pitch (held through the stance hip)")
    ax[1, 1].legend()
    fig.suptitle(f"biped.walk(mode={a.mode!r}, seconds={a.seconds}, seed={a.seed})")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
