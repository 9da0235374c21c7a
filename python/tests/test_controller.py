"""biped.Controller and biped.Plant (issue 23): the sensor-only controller per control cycle,
fed by our plant's sensor model from a Python loop, walks exactly as walk(estimator="sensors")
(one path: the same distance and steps to the last digit); bad sensor dicts are ValueErrors
naming the key; a step before reset is refused."""

import numpy as np
import pytest

import biped


def run_loop(seconds, **plant_kw):
    plant = biped.Plant(**plant_kw)
    ctrl = biped.Controller()
    plant.reset()
    s = plant.sensors()
    ctrl.reset(s)
    n = int(round(seconds * ctrl.rate_hz))
    for _ in range(n):
        tau = ctrl.step(s)
        if not plant.step(tau):
            break
        s = plant.sensors()
    return plant


def test_the_python_loop_is_walk_with_the_sensor_estimator():
    # Second method: the Rust loop of walk(estimator="sensors") (biped_sim::balance::sensed).
    plant = run_loop(1.0)
    w = biped.walk(seconds=1.0, estimator="sensors").summary
    assert plant.fell is None and w["fell"] is False
    assert plant.distance_m == w["distance_m"]
    assert round(plant.t / 1e-4) == w["steps"]
    q, qd = plant.state()
    assert q.shape == (9,) and np.isfinite(qd).all()


def test_the_loop_with_noise_and_delay_matches_too():
    plant = run_loop(0.5, noise_deg=0.5, delay_ms=0.5, seed=3)
    w = biped.walk(
        seconds=0.5, estimator="sensors", noise_deg=0.5, sensor_delay_ms=0.5, seed=3
    ).summary
    assert plant.distance_m == w["distance_m"]


def test_the_loop_with_joint_stops_is_walk_with_them():
    # Plant(joint_stops=True) simulates the robot the MJCF exports (limits active): the same
    # loop as walk(joint_stops=True), to the last digit, and not the unlimited plant's walk.
    plant = run_loop(1.0, joint_stops=True)
    w = biped.walk(seconds=1.0, estimator="sensors", joint_stops=True).summary
    assert plant.distance_m == w["distance_m"]
    free = biped.walk(seconds=1.0, estimator="sensors").summary
    assert w["distance_m"] != free["distance_m"]


def test_the_controller_reports_its_rate_and_estimate():
    ctrl = biped.Controller()
    assert ctrl.rate_hz == 10000.0
    plant = biped.Plant()
    plant.reset()
    s = plant.sensors()
    ctrl.reset(s)
    tau = ctrl.step(s)
    assert tau.shape == (6,) and np.isfinite(tau).all()
    q, qd = ctrl.estimate()
    q_true, qd_true = plant.state()
    # Joints and pitch are measured: the estimate is the truth there.
    np.testing.assert_array_equal(q[2:], q_true[2:])
    # The base velocity comes from the stance foot's kinematics: within 5 cm/s at the start.
    assert abs(qd[0] - qd_true[0]) < 0.05


def good_sensors():
    plant = biped.Plant()
    plant.reset()
    return plant.sensors()


def test_a_bad_sensors_dict_names_the_key():
    ctrl = biped.Controller()
    s = good_sensors()
    with pytest.raises(RuntimeError, match="before reset"):
        ctrl.step(s)
    for key in ["t", "joint_q", "imu_acc", "foot_force", "foot_cop"]:
        bad = dict(s)
        del bad[key]
        with pytest.raises(ValueError, match=key):
            ctrl.reset(bad)
    bad = dict(s, joint_q=np.zeros(5))
    with pytest.raises(ValueError, match="joint_q"):
        ctrl.reset(bad)
    bad = dict(s, imu_pitch=float("nan"))
    with pytest.raises(ValueError, match="imu_pitch"):
        ctrl.reset(bad)
    bad = dict(s, foot_force=np.full((2, 2), np.inf))
    with pytest.raises(ValueError, match="foot_force"):
        ctrl.reset(bad)
    bad = dict(s, imu_acc=np.array([1j, 2.0]))
    with pytest.raises(ValueError, match="imu_acc"):
        ctrl.reset(bad)
    # Six values in the wrong shape are no list of six joint angles.
    bad = dict(s, joint_q=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="joint_q"):
        ctrl.reset(bad)
    bad = dict(s, joint_q=[[0.0] * 3, [0.0] * 3])
    with pytest.raises(ValueError, match="joint_q"):
        ctrl.reset(bad)
    # The time must not go backwards between cycles.
    ctrl.reset(dict(s, t=1.0))
    ctrl.step(dict(s, t=1.0001))
    with pytest.raises(ValueError, match="backwards"):
        ctrl.step(dict(s, t=0.5))


def test_plant_arguments_are_checked():
    with pytest.raises(ValueError, match="delay_ms"):
        biped.Plant(delay_ms=50.0)
    with pytest.raises(FileNotFoundError, match="params"):
        biped.Plant(params="no/such/set.json")
    plant = biped.Plant()
    plant.reset()
    with pytest.raises(ValueError, match="tau"):
        plant.step(np.zeros(5))
