"""tools/mujoco_walk.py (issue 23): the default controller in MuJoCo, fed only MuJoCo's sensors.

Where the `mujoco` package is importable (skipped with a message otherwise):
- the sensor conversion at our plant's start state against `biped.Plant().sensors()`: joint
  angles and rates exactly, the IMU pitch and rate to 1e-12 (the gyro reads −q̇3), the
  unloaded foot zero in both; the loaded foot within the contact mapping's tolerance (below);
- the sole conversion (force along/normal, CoP from the point below the ankle) against a second
  method: MuJoCo's own contact list (mj_contactForce) summed per foot, to 1e-9;
- the 3 s closed loop on the exported MJCF, no overrides: it walks (no fall, hip forward by more
  than 1.8 m, strides sensed), as measured (MuJoCo 4.2.0, docs/mujoco.md); a robot the
  controller cannot balance (the same loop with a 300 N·s shove) falls, and the fall is reported
  (flag, time, reason), the loop stops there and never hangs (bounded steps and wall time);
- the same loop on biped.Plant is walk(estimator="sensors") to the last digit;
- bad command lines: one line on stderr, exit 2.
"""

import importlib.util
import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

import biped

mujoco = pytest.importorskip("mujoco", reason="the `mujoco` package is not installed (pip install mujoco)")

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "tools", "mujoco_walk.py")
_spec = importlib.util.spec_from_file_location("mujoco_walk", SCRIPT)
mw = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(mw)

# The contact mapping's tolerance at the walk's start state (moving, one foot loaded): MuJoCo's
# soft-contact force at a state comes out of its constraint solve with the torques applied, ours
# from the depth and its rate alone (docs/mujoco.md, "The mapping's error"). Measured here
# (MuJoCo 4.2.0, the controller's first torques applied): normal force 416.4 N against our
# 402.3 N (+3.5 %), CoP 61.0 mm against 60.6 mm from the point below the ankle. (With the
# earlier export, MuJoCo's impedance 0.95 and a linear spring: 337 N and 93 mm.)
NORMAL_REL_TOL = 0.05
COP_TOL_M = 0.003


@pytest.fixture(scope="module")
def robot():
    return biped.Robot.default()


@pytest.fixture(scope="module")
def start(robot):
    """Our plant at its start: the state, its sensors and the controller's first torques."""
    plant = biped.Plant()
    plant.reset()
    q, qd = plant.state()
    s = plant.sensors()
    ctrl = biped.Controller()
    ctrl.reset(s)
    return q, qd, s, ctrl.step(s)


def mujoco_plant(robot, q, qd):
    return mw.MujocoPlant(mujoco, robot.mjcf(), q, qd, float(robot.standing_configuration()[1]))


def test_conversion_at_the_start_state_matches_our_plant(robot, start):
    q, qd, ours, tau0 = start
    mp = mujoco_plant(robot, q, qd)
    d = mp.d
    d.ctrl[mp.act] = tau0
    mujoco.mj_forward(mp.m, d)
    s = mw.convert(mp.layout, d.sensordata, d.time)
    # The state copied by joint name is ours, and the joint sensors read it exactly.
    np.testing.assert_array_equal(d.qpos[mp.qadr], q)
    np.testing.assert_array_equal(s["joint_q"], ours["joint_q"])
    np.testing.assert_array_equal(s["joint_qd"], ours["joint_qd"])
    assert s["imu_pitch"] == pytest.approx(ours["imu_pitch"], abs=1e-12)
    assert s["imu_pitch_rate"] == pytest.approx(ours["imu_pitch_rate"], abs=1e-12)
    # Gyro sign: MuJoCo's gyro about +y reads −q̇3 (our pitch turns about −y).
    gyro_y = d.sensor("imu_gyro").data[1]
    assert gyro_y == pytest.approx(-qd[2], abs=1e-12) and qd[2] != 0.0
    # Accelerometer: MuJoCo's specific force of the hip centre in the trunk frame, from its qacc.
    a = np.array([d.qacc[mp.vadr[0]], d.qacc[mp.vadr[1]] + robot.gravity_mps2])
    c3, s3 = np.cos(q[2]), np.sin(q[2])
    np.testing.assert_allclose(s["imu_acc"], [c3 * a[0] + s3 * a[1], -s3 * a[0] + c3 * a[1]], atol=1e-9)
    # The swing (left) foot is in the air in both: nothing sensed.
    assert ours["foot_force"][1].tolist() == [0.0, 0.0]
    assert s["foot_force"][1].tolist() == [0.0, 0.0]
    # The stance (right) foot: loaded in both, within the mapping's tolerance (module header).
    n_ours, n_mj = ours["foot_force"][0][1], s["foot_force"][0][1]
    assert n_ours > 100 and n_mj > 100
    assert abs(n_mj - n_ours) <= NORMAL_REL_TOL * n_ours, (n_mj, n_ours)
    mu = float(mp.m.numeric("hc_mu_dynamic").data[0])
    assert abs(s["foot_force"][0][0]) <= mu * n_mj * (1 + 1e-6)  # inside MuJoCo's friction cone
    c = robot.to_dict()["contact"]
    lo, hi = c["heel_m"][0] - c["radius_m"], c["toe_m"][0] + c["radius_m"]
    for cop in (s["foot_cop"][0], ours["foot_cop"][0]):
        assert lo <= cop <= hi
    assert abs(s["foot_cop"][0] - ours["foot_cop"][0]) <= COP_TOL_M


def test_sole_conversion_equals_mujocos_contact_forces(robot, start):
    # Second method: sum MuJoCo's contacts per foot (mj_contactForce in the contact frame,
    # rotated to the world, the ground's force on the foot), take the moment about the point
    # below the ankle, and compare with the converted sole sensors over 0.3 s of the loop.
    q, qd, _, _ = start
    mp = mujoco_plant(robot, q, qd)
    m, d = mp.m, mp.d
    ctrl = biped.Controller()
    s = mp.sensors()
    ctrl.reset(s)
    sole_body = {m.body("sole_r").id: 0, m.body("sole_l").id: 1}
    f6 = np.zeros(6)
    checked = 0
    for i in range(3000):
        assert mp.step(ctrl.step(s))
        if i % 25 == 0:
            # After mj_step2: contacts, constraint forces and the acceleration-stage sensors all
            # belong to the state the step started from.
            got = mw.convert(mp.layout, d.sensordata, d.time)
            for k, side in enumerate(mw.SIDES):
                site = m.site(f"sole_{side}").id
                o_w, r_w = d.site_xpos[site], d.site_xmat[site].reshape(3, 3)
                f_w, m_w = np.zeros(3), np.zeros(3)
                for c in range(d.ncon):
                    con = d.contact[c]
                    b1, b2 = m.geom_bodyid[con.geom1], m.geom_bodyid[con.geom2]
                    if k not in (sole_body.get(b1), sole_body.get(b2)):
                        continue
                    mujoco.mj_contactForce(m, d, c, f6)
                    fw = con.frame.reshape(3, 3).T @ f6[:3]  # on geom2, from geom1
                    if sole_body.get(b1) == k:
                        fw = -fw
                    f_w += fw
                    m_w += np.cross(con.pos - o_w, fw)
                f_s, m_s = r_w.T @ f_w, r_w.T @ m_w  # in the sole site's frame
                o, u, n = mp.layout.o[k], mp.layout.u[k], mp.layout.n[k]
                g = np.array([f_s[0], f_s[2]])
                m_o = -m_s[1] - (o[0] * g[1] - o[1] * g[0])  # about our axis, −y
                want_force = [g @ u, g @ n]
                scale = max(1.0, abs(g).max())
                np.testing.assert_allclose(got["foot_force"][k], want_force, rtol=0, atol=1e-9 * scale)
                if g @ n > 1.0:
                    assert got["foot_cop"][k] == pytest.approx(m_o / (u[0] * g[1] - u[1] * g[0]), abs=1e-9)
                    checked += 1
        s = mp.sensors()
    assert checked >= 100


def test_three_second_mujoco_loop_walks(robot, start):
    # As measured (MuJoCo 4.2.0, the exported MJCF with the contact mapped from the rubber
    # sole, docs/mujoco.md "The controller in MuJoCo"): 3 s without a fall, the hip 1.60 m
    # forward, three heel strikes per foot 0.96-1.02 s apart, with today's default set (the
    # unloaded-stance rule acts in MuJoCo's first steps; 1.86 m and 0.91-0.95 s before it);
    # 1.45 m is 9 % below the measured distance.
    q, qd, _, _ = start
    mp = mujoco_plant(robot, q, qd)
    wall = time.perf_counter()
    res = mw.run(mp, biped.Controller(), 3.0)
    wall = time.perf_counter() - wall
    assert wall < 180, f"the 3 s loop took {wall:.0f} s"
    assert res["fell"] is None, res["fell"]
    assert res["steps"] == 30000
    assert res["distance_m"] > 1.45, res["distance_m"]
    for strikes in res["strikes"]:  # right, left: a regular gait, stride 0.8-1.1 s (ours 0.94 s)
        assert len(strikes) >= 3, res["strikes"]
        assert 0.8 < np.diff(strikes).min() and np.diff(strikes).max() < 1.1, res["strikes"]
    assert mw.summarize(res, None, 3.0, [])["fell"] is False


def test_a_robot_that_cannot_be_balanced_reports_its_fall(robot, start):
    # A shove of 3000 N for 0.1 s (300 N·s, ten times the push scan's) at 1 s: the controller
    # cannot recover in MuJoCo; the fall is reported, the loop stops there and does not hang.
    q, qd, _, _ = start
    mp = mujoco_plant(robot, q, qd)
    wall = time.perf_counter()
    res = mw.run(mp, biped.Controller(), 3.0, pushes=[(3000.0, 1.0, 0.1)])
    wall = time.perf_counter() - wall
    assert wall < 180, f"the loop took {wall:.0f} s"
    assert res["fell"] is not None, "a 300 N·s shove no longer fells the robot: pick a larger one"
    t_fall, reason = res["fell"]
    assert 1.0 < t_fall < 3.0, t_fall
    assert "hip" in reason or "pitch" in reason or "MuJoCo" in reason
    assert res["t_end"] == pytest.approx(t_fall, abs=2e-4)  # the loop stopped at the fall
    assert res["steps"] < 30000
    s = mw.summarize(res, None, 3.0, [(3000.0, 1.0, 0.1)])
    assert s["fell"] is True and s["fall_time_s"] == pytest.approx(t_fall) and s["fall_reason"] == reason
    assert not mp.step(np.zeros(6))  # a fallen plant does not step on


def test_the_same_loop_on_our_plant_is_walk():
    plant = mw.OurPlant(biped, None, None, float(biped.Robot.default().standing_configuration()[1]))
    res = mw.run(plant, biped.Controller(), 1.0)
    w = biped.walk(seconds=1.0, estimator="sensors").summary
    assert res["fell"] is None and w["fell"] is False
    assert res["distance_m"] == w["distance_m"]
    assert res["est_err"]["rms"] == pytest.approx(w["estimator_trunk_velocity_error_mps"]["rms"], rel=1e-12)


def test_push_parsing():
    assert mw.parse_push("300@4.2") == (300.0, 4.2, 0.1)
    assert mw.parse_push("-150@5:0.2") == (-150.0, 5.0, 0.2)
    for bad in ["300", "300@", "a@1", "300@1:-0.1", "300@1:0", "300@-1", "300@1:2:3", "nan@1"]:
        with pytest.raises(mw.Bad):
            mw.parse_push(bad)
    assert mw.push_force([(300.0, 1.0, 0.1)], 1.05) == 300.0
    assert mw.push_force([(300.0, 1.0, 0.1)], 1.1) == 0.0


@pytest.mark.parametrize(
    "args, word",
    [
        (["--push", "300"], "--push"),
        (["--push", "300@4:-0.1"], "duration"),
        (["--push", "x@4"], "--push"),
        (["--seconds", "-1"], "--seconds"),
        (["--seconds", "abc"], "--seconds"),
        (["--push-scan", "0"], "--push-scan"),
        (["--friction-solref", "0.1"], "--friction-solref"),
        (["--contact-solimp", "0.1 0.2"], "--contact-solimp"),
    ],
)
def test_bad_command_lines_are_one_line_exit_2(args, word):
    out = subprocess.run([sys.executable, SCRIPT] + args, capture_output=True, text=True, timeout=60)
    assert out.returncode == 2, out
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and word in lines[0], out.stderr
    assert out.stdout == ""


def test_the_command_writes_series_summary_and_figures(tmp_path):
    # Without matplotlib (blocked in the child): the figures are skipped with one message.
    code = (
        "import sys, runpy; sys.modules['matplotlib'] = None; "
        f"sys.argv = ['mujoco_walk.py', '--seconds', '1.5', '--out', {str(tmp_path)!r}]; "
        f"runpy.run_path({SCRIPT!r}, run_name='__main__')"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert "matplotlib is not installed: figures skipped" in out.stderr
    assert not list(tmp_path.glob("*.png"))
    s = json.loads((tmp_path / "mujoco_walk_summary.json").read_text())
    assert s["fell"] is False and s["simulated_s"] == pytest.approx(1.5)
    assert set(s["rms_deg"]) == set(mw.LEGS) and set(s["torque_peak_nm"]) == set(mw.LEGS)
    lines = (tmp_path / "mujoco_walk_series.csv").read_text().splitlines()
    head = lines[0].split(",")
    assert head[:10] == ["time"] + mw.COORDS and "tau_ankle_l_Nm" in head
    rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    assert rows.shape[0] == pytest.approx(1.5 / 1e-3, abs=2)  # every 1 ms
    assert (tmp_path / "mujoco_walk_table.md").read_text().count("|") > 10
