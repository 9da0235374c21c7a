#!/usr/bin/env python3
"""The default balance controller walking the exported MJCF in MuJoCo, fed only MuJoCo's sensors
(issue 23; docs/mujoco.md, "The controller in MuJoCo: tools/mujoco_walk.py").

One loop runs on either simulator: `sensors = plant.sensors()`, `tau = biped.Controller.step(sensors)`,
`plant.step(tau)`, at the controller's rate (10 kHz: one `mj_step` of MuJoCo's 0.1 ms per control
cycle, the torques into `data.ctrl`). The plant is MuJoCo (`MujocoPlant` below: MuJoCo's sensordata
converted to the controller's sensors dict) or our own simulator (`biped.Plant`).

- The start: our plant's start state (`biped.Plant().reset(); .state()`, the walk's start at phase
  0.2 of a right stance, moving) copied into MuJoCo's qpos/qvel by joint name (qpos = q in the
  report's order and signs, docs/mujoco.md). No keyframe is needed.
- MuJoCo's step is split: `mj_step1` (positions, velocities, their sensors) → read the sensors →
  controller → `data.ctrl`, `data.xfrc_applied` → `mj_step2` (forces, acceleration-stage sensors,
  integration). Joint encoders, IMU orientation and gyro are those of the current state; the
  accelerometer and the sole force/torque sensors (acceleration stage: MuJoCo's contact forces come
  out of its constraint solve with the torques applied) are those of the previous step, 0.1 ms old,
  as our plant's accelerometer is (its contact forces are a function of the state, read at it).
- Fall: |pitch| > 60° or the hip below half its standing height (or MuJoCo's bad-acceleration
  reset, or a reading the controller refuses); the walk stops there.
- Heel strike: a foot's sensed normal force rising above 30 N after at least 0.1 s at or below it.
  Stride time: mean interval between strikes of the same foot after 2 s. Mean speed: hip distance
  from 2 s to the end over that time.
- RMS against the human reference: the controller's gait clock is not visible from Python; it is
  reconstructed from the heel strikes (the controller re-phases at each strike: right → phase 0,
  left → its left phase; in between it runs with time) and the reference is the library's own
  (`biped.walk(mode="supported")`'s `ref_*` columns, one stride, as a function of the phase). On
  our plant this gives `walk()`'s `rms_deg` within 0.01° (--compare prints both). Window: after
  `walk()`'s settling time, min(2 s, half the walk), or up to the fall; torque peaks the same.
- Stance slip: the tangential speed of each penetrating sphere of a foot sensed above 30 N
  (`biped.contact_forces(q, q̇)["slip_mps"]`, kinematic, the same for both simulators).

Usage (from the repository root; `pip install mujoco numpy` and the biped wheel; matplotlib
optional):

    python tools/mujoco_walk.py [--seconds 10] [--push F@T[:D]]... [--out DIR] [--json]
        [--compare] [--push-scan [N]] [--scan-impulse 30] [--jobs 2]
        [--robot FILE] [--params FILE] [--mjcf FILE] [--record-every 10] [--joint-stops]
        [--contact-solref "TAU ZETA"] [--friction-solref "TAU ZETA"] [--contact-solimp "D0 D1 W M P"]

`--push F@T[:D]`: a force of F N (+ forward) on the trunk at its COM (`data.xfrc_applied`) from T
s for D s (default 0.1). `--compare`: the same loop on `biped.Plant` too, and a side-by-side table.
`--push-scan N`: N ≥ 1 pushes of `--scan-impulse` N·s over 0.1 s at 4 s + (k + ½)·T/N (T the
stride time of that simulator's unpushed walk), each from the start; survived = no fall within 4 s
after the push's end; in both simulators with --compare (ours needs `biped.Plant.step(tau, push)`).
`--contact-solref`, `--friction-solref "TAU ZETA"`, `--contact-solimp "DMIN DMAX WIDTH MID POWER"`:
diagnostics, not the exported model: the exported sphere-floor `<pair>`s with their `solref` /
`solreffriction` / `solimp` replaced.
`--joint-stops`: our plant (`--compare`, and `walk()`) with the leg joints' stops at the robot's ranges, as
the exported MJCF limits them (`biped.Plant(joint_stops=True)`, `walk --joint-stops`): both simulators then
simulate the same robot. Off by default (the committed sets were tuned without the stops).
`--out DIR`: the series (CSV), the summary (JSON), the table (Markdown) and the figures (PNG).

Bad input (a malformed --push, a negative or zero duration, --seconds outside (0, 3600], any
argparse error): one line on stderr, exit 2.
"""

import argparse
import inspect
import json
import math
import os
import re
import shlex
import sys
import time

import numpy as np

NAMES = ["q1_x", "q2_z", "q3_pitch", "q4_hip_r", "q5_knee_r", "q6_ankle_r", "q7_hip_l", "q8_knee_l", "q9_ankle_l"]
COORDS = ["x_UB", "y_UB", "q_UB", "q_rh", "q_rk", "q_ra", "q_lh", "q_lk", "q_la"]
LEGS = ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"]
SIDES = ["r", "l"]
FALL_PITCH_RAD = math.radians(60.0)
STRIKE_N = 30.0
STRIKE_QUIET_S = 0.1
METRICS_AFTER_S = 2.0
DEFAULT_PUSH_S = 0.1
SCAN_START_S = 4.0
SCAN_AFTER_S = 4.0


class Bad(Exception):
    """Bad input: one line, exit 2."""


class Parser(argparse.ArgumentParser):
    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(2)


def parse_push(text):
    """`F@T[:D]` → (force N, start s, duration s)."""
    m = re.fullmatch(r"\s*([^@:]+)@([^@:]+)(?::([^@:]+))?\s*", text)
    if not m:
        raise Bad(f"--push {text!r}: expected F@T[:D] (force N, + forward, @ start s, optional : duration s), e.g. 300@4.2:0.1")
    try:
        vals = [float(v) for v in m.groups() if v is not None]
    except ValueError:
        raise Bad(f"--push {text!r}: F, T and D must be numbers (F@T[:D], e.g. 300@4.2:0.1)") from None
    if len(vals) == 2:
        vals.append(DEFAULT_PUSH_S)
    f, t, d = vals
    if not all(math.isfinite(v) for v in vals):
        raise Bad(f"--push {text!r}: F, T and D must be finite")
    if t < 0 or d <= 0:
        raise Bad(f"--push {text!r}: the start must be >= 0 s and the duration > 0 s (got T = {t:g}, D = {d:g})")
    return (f, t, d)


def push_force(pushes, t):
    fx = 0.0
    for f, t0, dur in pushes:
        if t0 <= t < t0 + dur:
            fx += f
    return fx


# --------------------------------------------------------------------------------------------
# MuJoCo's sensors → the controller's sensors dict


def _rot(mujoco, quat):
    r = np.zeros(9)
    mujoco.mju_quat2Mat(r, np.asarray(quat, dtype=float))
    return r.reshape(3, 3)


def _cross2(a, b):
    """Planar cross product, (x, z) as our (x, y): our moment axis is MuJoCo's −y."""
    return a[0] * b[1] - a[1] * b[0]


class SensorLayout:
    """Where each reading sits in `sensordata`, and each sole's frame as ours defines it
    (biped_sim::balance::sensors::sole_frame) in the sole site's frame: the point o below the
    ankle at the sole's depth, u along the sole heel → toe, n normal to it."""

    def __init__(self, mujoco, m):
        def adr(name):
            s = m.sensor(name)
            return int(s.adr[0]), int(s.dim[0])

        self.jq = np.array([adr(f"joint_q_{j}")[0] for j in LEGS])
        self.jv = np.array([adr(f"joint_qd_{j}")[0] for j in LEGS])
        self.quat = adr("imu_quat")[0]
        self.gyro = adr("imu_gyro")[0]
        self.acc = adr("imu_acc")[0]
        self.force = [adr(f"sole_force_{s}")[0] for s in SIDES]
        self.torque = [adr(f"sole_torque_{s}")[0] for s in SIDES]
        self.o, self.u, self.n = [], [], []
        for s in SIDES:
            site = m.site(f"sole_{s}")
            body = int(m.site_bodyid[site.id])
            r_site, p_site = _rot(mujoco, m.site_quat[site.id]), m.site_pos[site.id]
            r_body, p_body = _rot(mujoco, m.body_quat[body]), m.body_pos[body]  # sole in the foot

            def in_site(p_foot):  # a point of the foot frame in the sole site's frame
                return r_site.T @ (r_body.T @ (np.asarray(p_foot) - p_body) - p_site)

            heel, toe = m.geom(f"{s}_heel"), m.geom(f"{s}_toe")
            radius = float(m.geom_size[heel.id][0])
            h_foot = p_body + r_body @ m.geom_pos[heel.id]
            t_foot = p_body + r_body @ m.geom_pos[toe.id]
            h, t = in_site(h_foot), in_site(t_foot)
            du = np.array([t[0] - h[0], t[2] - h[2]])
            u = du / np.hypot(*du)
            o = in_site([0.0, 0.0, h_foot[2] - radius])
            self.u.append(u)
            self.n.append(np.array([-u[1], u[0]]))
            self.o.append(np.array([o[0], o[2]]))


def convert(layout, sd, t):
    """The controller's sensors dict from MuJoCo's `sensordata` (docs/mujoco.md, Sensors):
    jointpos/jointvel are q4…q9 and their rates; pitch q3 = −2·atan2(y, w) of the IMU site's
    quaternion; pitch rate q̇3 = −gyro_y (our pitch turns about −y); specific force (x, z) of the
    accelerometer = (forward, up) of the trunk frame; per sole, the sensors read minus the ground's
    force f and torque t on the foot about the sole site, so the ground's force is G = −(f_x, f_z)
    and its moment about the site, about our axis −y, is +t_y; moved to o: m_o = t_y − o × G;
    along = G·u, normal = G·n, CoP = m_o / (u × G) (0 when the foot carries nothing)."""
    w, y = sd[layout.quat], sd[layout.quat + 2]
    ff = np.zeros((2, 2))
    cop = np.zeros(2)
    for k in range(2):
        f = layout.force[k]
        g = np.array([-sd[f], -sd[f + 2]])
        m_o = sd[layout.torque[k] + 1] - _cross2(layout.o[k], g)
        u, n = layout.u[k], layout.n[k]
        ff[k] = (g @ u, g @ n)
        uxg = _cross2(u, g)
        cop[k] = m_o / uxg if abs(uxg) > 1e-9 else 0.0
    return {
        "t": float(t),
        "joint_q": sd[layout.jq].copy(),
        "joint_qd": sd[layout.jv].copy(),
        "imu_pitch": float(-2.0 * math.atan2(y, w)),
        "imu_pitch_rate": float(-sd[layout.gyro + 1]),
        "imu_acc": np.array([sd[layout.acc], sd[layout.acc + 2]]),
        "foot_force": ff,
        "foot_cop": cop,
    }


def with_pair_overrides(xml, solreffriction=None, solref=None, solimp=None):
    """The MJCF with the `solref`, `solreffriction` and/or `solimp` of its sphere-floor <pair>s
    replaced — a diagnostic, not the exported model."""
    pairs = re.findall(r"<pair [^>]*/>", xml)
    if not pairs:
        raise Bad("--contact-solref/--friction-solref/--contact-solimp: the MJCF has no sphere-floor <pair>s")
    for p in pairs:
        new = p
        for k, v in (("solref", solref), ("solreffriction", solreffriction), ("solimp", solimp)):
            if v is not None:
                new, n = re.subn(rf' {k}="[^"]*"', f' {k}="{v}"', new)
                if n != 1:
                    raise Bad(f"--contact-solref/--friction-solref/--contact-solimp: a <pair> has no {k}")
        xml = xml.replace(p, new, 1)
    return xml


class MujocoPlant:
    """MuJoCo with biped.Plant's interface: reset(), sensors() once per step, step(tau, push_n)."""

    name = "MuJoCo"

    def __init__(self, mujoco, xml, q0, qd0, standing_hip_m):
        self.mj = mujoco
        self.m = mujoco.MjModel.from_xml_string(xml)
        self.d = mujoco.MjData(self.m)
        m = self.m
        self.qadr = np.array([m.jnt_qposadr[m.joint(n).id] for n in NAMES])
        self.vadr = np.array([m.jnt_dofadr[m.joint(n).id] for n in NAMES])
        self.act = np.array([m.actuator(f"tau_{j}").id for j in LEGS])
        self.trunk = m.body("trunk").id
        self.layout = SensorLayout(mujoco, m)
        self.q0, self.qd0 = np.asarray(q0, float), np.asarray(qd0, float)
        self.standing_hip_m = standing_hip_m
        self.badqacc = int(mujoco.mjtWarning.mjWARN_BADQACC)
        self.reset()

    def reset(self):
        mj, m, d = self.mj, self.m, self.d
        mj.mj_resetData(m, d)
        d.qpos[self.qadr] = self.q0
        d.qvel[self.vadr] = self.qd0
        mj.mj_forward(m, d)  # every sensor at the start state (no torque yet)
        self.fresh = True
        self.fell = None

    def sensors(self):
        if not self.fresh:
            self.mj.mj_step1(self.m, self.d)
            self.fresh = True
        return convert(self.layout, self.d.sensordata, self.d.time)

    def step(self, tau, push_n=0.0):
        if self.fell:
            return False
        mj, m, d = self.mj, self.m, self.d
        if not self.fresh:
            mj.mj_step1(m, d)
        t = d.time
        d.ctrl[self.act] = tau
        d.xfrc_applied[self.trunk, 0] = push_n
        mj.mj_step2(m, d)
        self.fresh = False
        if d.warning[self.badqacc].number > 0:
            self.fell = (t, "MuJoCo diverged (bad acceleration: it reset the state)")
            return False
        q = d.qpos[self.qadr]
        reason = fall_reason(q, self.standing_hip_m)
        if reason:
            self.fell = (d.time, reason)
            return False
        return True

    @property
    def t(self):
        return self.d.time

    @property
    def distance_m(self):
        return self.d.qpos[self.qadr[0]] - self.q0[0]

    def state(self):
        return self.d.qpos[self.qadr].copy(), self.d.qvel[self.vadr].copy()


def fall_reason(q, standing_hip_m):
    if abs(q[2]) > FALL_PITCH_RAD:
        return f"trunk pitch {math.degrees(q[2]):+.1f} deg beyond ±60 deg"
    if q[1] < 0.5 * standing_hip_m:
        return f"hip at {q[1] * 1e3:.0f} mm, below half its standing height ({standing_hip_m * 1e3:.0f} mm)"
    return None


class OurPlant:
    """biped.Plant with the same fall rule as MujocoPlant (its own fall detection kept too)."""

    name = "ours"

    def __init__(self, biped, robot, params, standing_hip_m, joint_stops=False):
        # The joint stops only where asked: a wheel without them builds the plant as before.
        stops = {"joint_stops": True} if joint_stops else {}
        self.p = biped.Plant(robot=robot, params=params, **stops)
        self.standing_hip_m = standing_hip_m
        self.has_push = "push" in (inspect.signature(self.p.step).parameters if _has_sig(self.p.step) else {})
        self.reset()

    def reset(self):
        self.p.reset()
        self.fell = None

    def sensors(self):
        return self.p.sensors()

    def step(self, tau, push_n=0.0):
        if self.fell:
            return False
        if push_n != 0.0 and not self.has_push:
            raise Bad("a push on our plant needs biped.Plant.step(tau, push=(fx, fy)), which this biped wheel lacks")
        ok = self.p.step(tau, push=(push_n, 0.0)) if self.has_push else self.p.step(tau)
        if not ok:
            self.fell = self.p.fell or (self.p.t, "biped.Plant stopped")
            return False
        q, _ = self.p.state()
        reason = fall_reason(q, self.standing_hip_m)
        if reason:
            self.fell = (self.p.t, reason)
            return False
        return True

    @property
    def t(self):
        return self.p.t

    @property
    def distance_m(self):
        return self.p.distance_m

    def state(self):
        return self.p.state()


def _has_sig(f):
    try:
        inspect.signature(f)
        return True
    except (TypeError, ValueError):
        return False


# --------------------------------------------------------------------------------------------
# The loop


def run(plant, ctrl, seconds, pushes=(), record_every=10, slip=None):
    """The closed loop for `seconds` (or to the fall): the record (every `record_every` steps),
    the heel strikes, the estimator's error and the torque peaks and RMS (every step; after
    walk()'s settling time, else over the whole walk)."""
    settle = settle_s(seconds)
    slips, depth = [], 0.0
    plant.reset()
    s = plant.sensors()
    ctrl.reset(s)
    dt = 1.0 / ctrl.rate_hz
    n = int(round(seconds * ctrl.rate_hz))
    rows = n // record_every + 2
    rec = {
        "time": np.empty(rows),
        "q": np.empty((rows, 9)),
        "tau": np.empty((rows, 6)),
        "ff": np.empty((rows, 2, 2)),
        "cop": np.empty((rows, 2)),
        "vx": np.empty((rows, 2)),
    }
    r = 0
    strikes = [[], []]
    below = [0.0, 0.0]  # since when each foot has been unloaded (None: loaded)
    for k in range(2):
        below[k] = None if s["foot_force"][k][1] > STRIKE_N else -math.inf
    err2, errmax, nerr = np.zeros(2), np.zeros(2), 0
    peak_all, peak_settled = np.zeros(6), np.zeros(6)
    sq_all, sq_settled, n_settled = np.zeros(6), np.zeros(6), 0
    fell, ok = None, True
    wall = time.perf_counter()
    for i in range(n):
        t = s["t"]
        try:
            tau = ctrl.step(s)
        except ValueError as e:
            fell = (t, f"the controller refused the reading: {e}")
            break
        _, qd_true = plant.state()
        qd_est = ctrl.estimate()[1]
        e = np.abs(qd_est[:2] - qd_true[:2])
        err2 += e * e
        errmax = np.maximum(errmax, e)
        nerr += 1
        if i % record_every == 0:
            q, _ = plant.state()
            rec["time"][r] = t
            rec["q"][r] = q
            rec["tau"][r] = tau
            rec["ff"][r] = s["foot_force"]
            rec["cop"][r] = s["foot_cop"]
            rec["vx"][r] = (qd_true[0], qd_est[0])
            r += 1
            if slip is not None:
                c = slip(q, qd_true)
                depth = max(depth, float(np.max(c["depth_m"])))
                for k in range(4):
                    if c["depth_m"][k] > 0 and s["foot_force"][k // 2][1] > STRIKE_N:
                        slips.append(c["slip_mps"][k])
        peak_all = np.maximum(peak_all, np.abs(tau))
        sq_all += np.square(tau)
        if t >= settle:
            peak_settled = np.maximum(peak_settled, np.abs(tau))
            sq_settled += np.square(tau)
            n_settled += 1
        ok = plant.step(tau, push_force(pushes, t))
        if not ok:
            fell = plant.fell
            break
        s = plant.sensors()
        for k in range(2):
            loaded = s["foot_force"][k][1] > STRIKE_N
            if loaded and below[k] is not None:
                if s["t"] - below[k] >= STRIKE_QUIET_S:
                    strikes[k].append(s["t"])
                below[k] = None
            elif not loaded and below[k] is None:
                below[k] = s["t"]
    q_end, _ = plant.state()
    for key in rec:
        rec[key] = rec[key][:r]
    return {
        "record": rec,
        "strikes": strikes,
        "fell": fell,
        "t_end": plant.t,
        "distance_m": float(plant.distance_m),
        "x_end": float(q_end[0]),
        "steps": nerr,
        "dt": dt,
        "est_err": {"rms": list(np.sqrt(err2 / max(nerr, 1))), "max": list(errmax)},
        "max_depth_m": depth if slip is not None else None,
        "slip": {"rms": float(np.sqrt(np.mean(np.square(slips)))), "max": float(np.abs(slips).max()), "samples": len(slips)} if slips else None,
        "torque_peak": peak_settled if plant.t > settle else peak_all,
        "torque_rms": np.sqrt(sq_settled / n_settled) if plant.t > settle and n_settled else np.sqrt(sq_all / max(nerr, 1)),
        "wall_s": time.perf_counter() - wall,
    }


# --------------------------------------------------------------------------------------------
# The human reference at the reconstructed gait clock


class Reference:
    """The library's reference over one stride (supported walk's ref_* columns, by phase), the
    stride period and the left foot's strike phase (from a short balanced walk)."""

    def __init__(self, biped, robot, params):
        b = biped.walk(seconds=1.0, estimator="sensors", record_every=1, robot=robot, params=params)
        self.period = float(b.summary["reference_stride_time_s"])
        sr = b.series
        left = np.nonzero(sr["stance_leg"] > 0.5)[0]
        if len(left) == 0:
            raise RuntimeError("no left heel strike in the first second of our walk: no left phase")
        i = left[0]
        self.phase0 = float(sr["phase"][0])
        self.phi_l = float(sr["phase"][i])  # the row after the strike step: + 0.1 ms / T at most
        sup = biped.walk(mode="supported", seconds=self.period + 0.01, record_every=1, robot=robot).series
        ph = (sup["time"] / self.period) % 1.0
        o = np.argsort(ph)
        self.ph = ph[o]
        self.q = np.stack([sup[f"ref_{j}"][o] for j in LEGS], axis=1)

    def at(self, phase):
        return np.stack([np.interp(phase, self.ph, self.q[:, j], period=1.0) for j in range(6)], axis=1)

    def clock_phase(self, t, strikes):
        ev = sorted([(x, 0.0) for x in strikes[0]] + [(x, self.phi_l) for x in strikes[1]])
        ph = self.phase0 + t / self.period
        for x, p in ev:
            k = t >= x
            ph[k] = p + (t[k] - x) / self.period
        return ph % 1.0


# --------------------------------------------------------------------------------------------
# Summary


def settle_s(seconds):
    """walk()'s settling time (biped_sim::balance::RunOptions: min(2 s, half the walk))."""
    return min(2.0, 0.5 * seconds)


def summarize(res, ref, seconds, pushes):
    rec = res["record"]
    settle = settle_s(seconds)
    t, q = rec["time"], rec["q"]
    fell = res["fell"]
    out = {
        "seconds": seconds,
        "simulated_s": res["t_end"],
        "steps": res["steps"],
        "fell": fell is not None,
        "fall_time_s": None if fell is None else float(fell[0]),
        "fall_reason": None if fell is None else fell[1],
        "distance_m": res["distance_m"],
    }
    after = t >= METRICS_AFTER_S
    if res["t_end"] > METRICS_AFTER_S + 0.5 and after.any():
        x2 = float(np.interp(METRICS_AFTER_S, t, q[:, 0]))
        out["mean_speed_mps"] = (res["x_end"] - x2) / (res["t_end"] - METRICS_AFTER_S)
    else:
        out["mean_speed_mps"] = None
    gaps = []
    for k in range(2):
        st = [x for x in res["strikes"][k] if x >= METRICS_AFTER_S]
        gaps += list(np.diff(st))
    out["stride_time_s"] = float(np.mean(gaps)) if gaps else None
    out["strides_counted"] = len(gaps)
    out["heel_strikes"] = {"right": len(res["strikes"][0]), "left": len(res["strikes"][1])}
    out["metrics_window"] = f"speed and stride after {METRICS_AFTER_S:g} s; RMS and torque peaks after {settle:g} s"
    if ref is not None:
        w = t >= settle
        window = "after the settling time"
        if not w.any():
            w = np.ones_like(t, dtype=bool)
            window = "up to the fall (it fell before the settling time)"
        ph = ref.clock_phase(t, res["strikes"])
        e = ref.at(ph[w]) - q[w, 3:]
        out["rms_deg"] = {j: float(np.degrees(np.sqrt(np.mean(e[:, k] ** 2)))) for k, j in enumerate(LEGS)}
        out["rms_window"] = window
        out["rms_method"] = "against the human reference at the gait clock reconstructed from the heel strikes (tools/mujoco_walk.py header)"
    out["torque_peak_nm"] = {j: float(res["torque_peak"][k]) for k, j in enumerate(LEGS)}
    if "torque_rms" in res:
        out["torque_rms_nm"] = {j: float(res["torque_rms"][k]) for k, j in enumerate(LEGS)}
    out["estimator_trunk_velocity_error_mps"] = res["est_err"]
    out["stance_slip_mps"] = res["slip"]
    out["max_sphere_penetration_mm"] = None if res["max_depth_m"] is None else res["max_depth_m"] * 1e3
    out["pushes"] = [{"force_n": f, "start_s": t0, "duration_s": d} for f, t0, d in pushes]
    out["wall_s"] = res["wall_s"]
    return out


def write_series(path, rec):
    cols = ["time"] + COORDS + [f"tau_{j}_Nm" for j in LEGS]
    for s in SIDES:
        cols += [f"foot_{s}_along_N", f"foot_{s}_normal_N", f"foot_{s}_cop_m"]
    cols += ["x_UB_dot", "x_UB_dot_estimated"]
    n = len(rec["time"])
    data = np.column_stack(
        [rec["time"], rec["q"], rec["tau"]]
        + [np.column_stack([rec["ff"][:, k, 0], rec["ff"][:, k, 1], rec["cop"][:, k]]) for k in range(2)]
        + [rec["vx"]]
    ) if n else np.zeros((0, len(cols)))
    with open(path, "w") as f:
        f.write(",".join(cols) + "\n")
        for row in data:
            f.write(",".join(f"{v:.9g}" for v in row) + "\n")


def figures(out_dir, runs, ref):
    """Joint angles (with the reference at the reconstructed clock), torques, feet, trunk."""
    try:
        import matplotlib
    except ImportError:
        print("matplotlib is not installed: figures skipped (pip install matplotlib to draw them)", file=sys.stderr)
        return []
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    styles = {"MuJoCo": dict(lw=0.9, color="C0"), "ours": dict(lw=0.9, ls="--", color="C1")}

    def save(fig, stem):
        p = os.path.join(out_dir, f"{stem}.png")
        fig.tight_layout()
        fig.savefig(p, dpi=110)
        plt.close(fig)
        written.append(p)

    fig, ax = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    for name, res in runs.items():
        rec = res["record"]
        for k, j in enumerate(LEGS):
            a = ax[k // 3, k % 3]
            a.plot(rec["time"], np.degrees(rec["q"][:, 3 + k]), label=name, **styles.get(name, {}))
            if ref is not None and name == next(iter(runs)):
                ph = ref.clock_phase(rec["time"], res["strikes"])
                a.plot(rec["time"], np.degrees(ref.at(ph)[:, k]), color="0.6", lw=0.7, label="human reference (clock from strikes)")
            a.set(title=j, ylabel="deg")
    for a in ax[1]:
        a.set_xlabel("t (s)")
    ax[0, 0].legend(fontsize=7)
    fig.suptitle("joint angles: the default controller on its sensors")
    save(fig, "mujoco_walk_joints")

    fig, ax = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    for name, res in runs.items():
        rec = res["record"]
        for k, j in enumerate(LEGS):
            a = ax[k // 3, k % 3]
            a.plot(rec["time"], rec["tau"][:, k], label=name, **styles.get(name, {}))
            a.set(title=f"{j} torque", ylabel="N·m")
    for a in ax[1]:
        a.set_xlabel("t (s)")
    ax[0, 0].legend(fontsize=7)
    fig.suptitle("commanded joint torques")
    save(fig, "mujoco_walk_torques")

    fig, ax = plt.subplots(3, 2, figsize=(12, 8), sharex=True)
    for name, res in runs.items():
        rec = res["record"]
        for k, s in enumerate(SIDES):
            ax[0, k].plot(rec["time"], rec["ff"][:, k, 1], label=name, **styles.get(name, {}))
            ax[1, k].plot(rec["time"], rec["ff"][:, k, 0], label=name, **styles.get(name, {}))
            ax[2, k].plot(rec["time"], rec["cop"][:, k] * 1e3, label=name, **styles.get(name, {}))
            ax[0, k].set(title=f"foot {s}: normal force (sensed)", ylabel="N")
            ax[1, k].set(title=f"foot {s}: force along the sole", ylabel="N")
            ax[2, k].set(title=f"foot {s}: CoP from below the ankle", ylabel="mm", xlabel="t (s)")
    ax[0, 0].legend(fontsize=7)
    save(fig, "mujoco_walk_feet")

    fig, ax = plt.subplots(3, 1, figsize=(10, 7.5), sharex=True)
    for name, res in runs.items():
        rec = res["record"]
        ax[0].plot(rec["time"], rec["vx"][:, 0], label=f"{name}: true", **styles.get(name, {}))
        ax[0].plot(rec["time"], rec["vx"][:, 1], label=f"{name}: estimated", lw=0.7,
                   color={"MuJoCo": "C2", "ours": "C3"}.get(name))
        ax[1].plot(rec["time"], rec["q"][:, 1], label=name, **styles.get(name, {}))
        ax[2].plot(rec["time"], np.degrees(rec["q"][:, 2]), label=name, **styles.get(name, {}))
    ax[0].set(ylabel="m/s", title="hip forward speed and the controller's estimate")
    ax[1].set(ylabel="m", title="hip height")
    ax[2].set(ylabel="deg", title="trunk pitch", xlabel="t (s)")
    ax[0].legend(fontsize=7)
    save(fig, "mujoco_walk_trunk")
    return written


# --------------------------------------------------------------------------------------------
# Push scan (each run from the start: the controller holds state Python cannot copy)


def _scan_one(cfg):
    plant, ctrl = make_pair(cfg, cfg["sim"])
    f, t0, d = cfg["push"]
    res = run(plant, ctrl, t0 + d + SCAN_AFTER_S, [cfg["push"]], record_every=1000)
    fell = res["fell"]
    return {"push_s": t0, "survived": fell is None, "fall_time_s": None if fell is None else fell[0]}


def push_scan(cfg, sim, stride_s, n, impulse, jobs):
    f = impulse / DEFAULT_PUSH_S
    tasks = []
    for k in range(n):
        c = dict(cfg, sim=sim, push=(f, SCAN_START_S + (k + 0.5) * stride_s / n, DEFAULT_PUSH_S))
        tasks.append(c)
    if jobs > 1:
        import multiprocessing as mp

        with mp.get_context("fork").Pool(jobs) as pool:
            rows = pool.map(_scan_one, tasks)
    else:
        rows = [_scan_one(c) for c in tasks]
    ok = sum(r["survived"] for r in rows)
    return {"impulse_ns": impulse, "force_n": f, "duration_s": DEFAULT_PUSH_S, "stride_s": stride_s,
            "moments": n, "survived": ok, "share": ok / n, "runs": rows}


# --------------------------------------------------------------------------------------------


def make_pair(cfg, sim):
    import biped

    robot = biped.Robot.load(cfg["robot"]) if cfg["robot"] else None
    ctrl = biped.Controller(robot=robot, params=cfg["params"])
    if sim == "ours":
        return OurPlant(biped, robot, cfg["params"], cfg["standing_hip_m"], cfg["joint_stops"]), ctrl
    import mujoco

    return MujocoPlant(mujoco, cfg["xml"], cfg["q0"], cfg["qd0"], cfg["standing_hip_m"]), ctrl


def fmt(v, spec=".3f"):
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    return format(v, spec)


def table(cols):
    """Markdown table: one column per simulator (name → summary)."""
    names = list(cols)
    lines = ["| | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]

    def row(label, f):
        lines.append(f"| {label} | " + " | ".join(f(cols[n]) for n in names) + " |")

    row("fell (time, s)", lambda s: ("yes, at %.3f s" % s["fall_time_s"]) if s.get("fell") else "no")
    row("distance (m)", lambda s: fmt(s.get("distance_m")))
    row("mean speed after 2 s (m/s)", lambda s: fmt(s.get("mean_speed_mps")))
    row("stride time (s)", lambda s: fmt(s.get("stride_time_s")))
    def early(s):  # fell before the settling time: RMS and peaks are over the walk to the fall
        return " (to the fall)" if s.get("rms_window", "").startswith("up to") else ""

    if all("rms_deg" in cols[n] for n in names):
        row("RMS vs human, hip/knee/ankle R (deg)", lambda s: " / ".join(fmt(s["rms_deg"][j], ".2f") for j in LEGS[:3]) + early(s))
        row("RMS vs human, hip/knee/ankle L (deg)", lambda s: " / ".join(fmt(s["rms_deg"][j], ".2f") for j in LEGS[3:]) + early(s))
    if all("torque_peak_nm" in cols[n] for n in names):
        row("torque peak hip/knee/ankle R (N·m)", lambda s: " / ".join(fmt(s["torque_peak_nm"][j], ".1f") for j in LEGS[:3]) + early(s))
        row("torque peak hip/knee/ankle L (N·m)", lambda s: " / ".join(fmt(s["torque_peak_nm"][j], ".1f") for j in LEGS[3:]) + early(s))
    if any("torque_rms_nm" in cols[n] for n in names):
        for label, side in (("R", LEGS[:3]), ("L", LEGS[3:])):
            row(f"torque RMS hip/knee/ankle {label} (N·m)", lambda s, side=side: (
                " / ".join(fmt(s["torque_rms_nm"][j], ".1f") for j in side) + early(s)) if "torque_rms_nm" in s else "—")
    if all("estimator_trunk_velocity_error_mps" in cols[n] for n in names):
        row("estimator error v_x RMS / max (m/s)", lambda s: "%.3f / %.3f" % (
            s["estimator_trunk_velocity_error_mps"]["rms"][0], s["estimator_trunk_velocity_error_mps"]["max"][0]))
    if any(cols[n].get("max_sphere_penetration_mm") is not None for n in names):
        row("deepest sphere penetration (mm)", lambda s: fmt(s.get("max_sphere_penetration_mm"), ".2f"))
    if any(cols[n].get("stance_slip_mps") for n in names):
        row("stance slip RMS / max (m/s)", lambda s: "%.3f / %.3f" % (s["stance_slip_mps"]["rms"], s["stance_slip_mps"]["max"])
            if s.get("stance_slip_mps") else "—")
    if any(cols[n].get("push_scan") or cols[n].get("push_scan_note") for n in names):
        row("push scan survived", lambda s: ("%d / %d (%.0f %%)" % (s["push_scan"]["survived"], s["push_scan"]["moments"],
                                                                  100 * s["push_scan"]["share"])) if s.get("push_scan") else (s.get("push_scan_note") or "—"))
    return "\n".join(lines)


def main(argv=None):
    ap = Parser(prog="mujoco_walk.py", description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--push", action="append", default=[], metavar="F@T[:D]")
    ap.add_argument("--out", metavar="DIR")
    ap.add_argument("--json", action="store_true", help="print the summary as JSON")
    ap.add_argument("--compare", action="store_true", help="run biped.Plant too; a side-by-side table")
    ap.add_argument("--push-scan", type=int, nargs="?", const=24, metavar="N")
    ap.add_argument("--scan-impulse", type=float, default=30.0, metavar="NS")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--robot", metavar="FILE")
    ap.add_argument("--params", metavar="FILE")
    ap.add_argument("--mjcf", metavar="FILE", help="an exported MJCF instead of Robot.mjcf()")
    ap.add_argument("--friction-solref", metavar='"TAU ZETA"', help="diagnostic: the sphere-floor pairs' solreffriction replaced")
    ap.add_argument("--contact-solref", metavar='"TAU ZETA"', help="diagnostic: the sphere-floor pairs' solref (normal) replaced")
    ap.add_argument("--contact-solimp", metavar='"DMIN DMAX WIDTH MID POWER"', help="diagnostic: the sphere-floor pairs' solimp replaced")
    ap.add_argument("--record-every", type=int, default=10, metavar="STEPS")
    ap.add_argument("--joint-stops", action="store_true",
                    help="with --compare: our plant with the leg joints' stops, as the MJCF limits them")
    a = ap.parse_args(argv)
    try:
        pushes = [parse_push(p) for p in a.push]
        if not (math.isfinite(a.seconds) and 0 < a.seconds <= 3600):
            raise Bad(f"--seconds {a.seconds:g}: must be in (0, 3600]")
        if a.push_scan is not None and not 1 <= a.push_scan <= 200:
            raise Bad(f"--push-scan {a.push_scan}: must be in 1..200")
        if not math.isfinite(a.scan_impulse):
            raise Bad("--scan-impulse: must be finite")
        if a.record_every < 1 or a.jobs < 1:
            raise Bad("--record-every and --jobs must be >= 1")
        for flag, v, n in (("--friction-solref", a.friction_solref, 2), ("--contact-solref", a.contact_solref, 2),
                           ("--contact-solimp", a.contact_solimp, 5)):
            if v is None:
                continue
            try:
                fs = [float(x) for x in v.split()]
            except ValueError:
                fs = []
            if len(fs) != n or not all(math.isfinite(x) for x in fs):
                raise Bad(f"{flag} {v!r}: expected {n} numbers" + (' "TAU ZETA"' if n == 2 else ' "DMIN DMAX WIDTH MID POWER"'))
        for flag, p in (("--robot", a.robot), ("--params", a.params), ("--mjcf", a.mjcf)):
            if p is not None and not os.path.isfile(p):
                raise Bad(f"{flag} {p}: no such file")
        try:
            import mujoco
        except ImportError:
            raise Bad("mujoco is not installed (pip install mujoco)") from None
        import biped

        robot = biped.Robot.load(a.robot) if a.robot else None
        xml = open(a.mjcf).read() if a.mjcf else (robot or biped.Robot.default()).mjcf()
        overrides = a.friction_solref or a.contact_solref or a.contact_solimp
        if overrides:
            xml = with_pair_overrides(xml, a.friction_solref, a.contact_solref, a.contact_solimp)
        start = biped.Plant(robot=robot, params=a.params)
        start.reset()
        q0, qd0 = start.state()
        standing = float((robot or biped.Robot.default()).standing_configuration()[1])
        cfg = {"robot": a.robot, "params": a.params, "xml": xml, "q0": q0, "qd0": qd0, "standing_hip_m": standing,
               "joint_stops": a.joint_stops}
        if a.compare and pushes and not OurPlant(biped, robot, a.params, standing).has_push:
            raise Bad("--push with --compare: biped.Plant.step(tau) of this biped wheel takes no push")
        ref = Reference(biped, robot, a.params)
        sims = ["MuJoCo"] + (["ours"] if a.compare else [])
        runs, summaries = {}, {}
        for sim in sims:
            plant, ctrl = make_pair(cfg, sim)
            res = run(plant, ctrl, a.seconds, pushes, a.record_every,
                      slip=lambda q, qd: biped.contact_forces(q, qd, robot=robot))
            runs[sim] = res
            s = summarize(res, ref, a.seconds, pushes)
            s["simulator"] = f"MuJoCo {mujoco.__version__}" if sim == "MuJoCo" else "biped.Plant (ours)"
            if sim == "MuJoCo":
                s["model"] = a.mjcf or "Robot.mjcf()"
                if overrides:
                    s["model"] += (f" with the sphere-floor pairs' solref = {a.contact_solref or 'as exported'}, "
                                   f"solreffriction = {a.friction_solref or 'as exported'}, "
                                   f"solimp = {a.contact_solimp or 'as exported'} (diagnostic)")
            summaries[sim] = s
            print(f"{sim}: {'fell at %.3f s (%s)' % (s['fall_time_s'], s['fall_reason']) if s['fell'] else 'no fall in %g s' % a.seconds}; "
                  f"{s['distance_m']:.3f} m, mean speed after 2 s {fmt(s['mean_speed_mps'])} m/s, stride {fmt(s['stride_time_s'])} s "
                  f"({res['steps']} steps, {res['wall_s']:.1f} s wall)", file=sys.stderr)
        if a.compare:
            stops = {"joint_stops": True} if a.joint_stops else {}
            w = biped.walk(seconds=a.seconds, estimator="sensors", robot=robot, params=a.params, **stops).summary
            summaries["walk()"] = {
                "fell": w["fell"], "fall_time_s": w["fall_time_s"], "distance_m": w["distance_m"],
                "mean_speed_mps": w["mean_speed_mps"], "stride_time_s": w["stride_time_s"],
                "rms_deg": w["rms_deg"], "torque_peak_nm": w["torque_peak_nm"],
                "max_sphere_penetration_mm": w["max_penetration_mm"],
                "estimator_trunk_velocity_error_mps": {
                    "rms": w["estimator_trunk_velocity_error_mps"]["rms"], "max": w["estimator_trunk_velocity_error_mps"]["max"]},
                "note": "biped.walk(estimator='sensors'): its own definitions (strikes of its clock, speed between strikes, windows after settle_s)",
            }
        if a.push_scan:
            for sim in sims:
                s = summaries[sim]
                if s["fell"] or s["stride_time_s"] is None or s["simulated_s"] < SCAN_START_S:
                    s["push_scan_note"] = "not run: the unpushed walk falls before the first push"
                    s["push_scan"] = None
                    continue
                if sim == "ours" and not OurPlant(biped, robot, a.params, standing).has_push:
                    s["push_scan_note"] = "not run: biped.Plant.step has no push argument"
                    s["push_scan"] = None
                    continue
                s["push_scan"] = push_scan(cfg, sim, s["stride_time_s"], a.push_scan, a.scan_impulse, a.jobs)
        md = table(summaries)
        if not a.json:
            print(md)
        if a.out:
            os.makedirs(a.out, exist_ok=True)
            for sim, res in runs.items():
                stem = "mujoco_walk" if sim == "MuJoCo" else "ours_walk"
                write_series(os.path.join(a.out, f"{stem}_series.csv"), res["record"])
            with open(os.path.join(a.out, "mujoco_walk_summary.json"), "w") as f:
                json.dump(summaries if a.compare else summaries["MuJoCo"], f, indent=2)
            with open(os.path.join(a.out, "mujoco_walk_table.md"), "w") as f:
                cmd = shlex.join(["python", "tools/mujoco_walk.py"] + list(argv if argv is not None else sys.argv[1:]))
                f.write(f"`{cmd}` (MuJoCo {mujoco.__version__})\n\n{md}\n")
            for p in figures(a.out, runs, ref):
                print("wrote", p, file=sys.stderr)
        if a.json:
            print(json.dumps(summaries if a.compare else summaries["MuJoCo"], indent=2))
        return summaries
    except Bad as e:
        print(f"mujoco_walk.py: error: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
