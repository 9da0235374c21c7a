"""Sizing and the walking simulation against the CLI's JSON on the same inputs."""

import numpy as np
import pytest

import biped
from conftest import fixture_path


def test_sizing_equals_cli(robot, cli):
    out = cli("sizing", "--json")
    s = biped.sizing(robot)
    peaks = {j["joint"]: j["peak_nm"] for j in s["joints"]}
    for joint, v in out["peaks_nm"].items():
        if joint == "ankle_per_motor":
            assert s["ankle_per_motor_nm"] == pytest.approx(v, rel=1e-12)
        else:
            assert peaks[joint] == pytest.approx(v, rel=1e-12), joint
    assert s["robot_motor"]["motor"] == out["motor"]["name"]
    assert s["hip_bracket"]["stress_mpa"] == pytest.approx(out["bracket_stress_mpa"]["hip"], rel=1e-12)
    n = len(s["time"])
    assert s["generalised"].shape == (n, 9)
    # Second method: the peak knee torque is the largest |Q| of the knee columns (q_rk, q_lk).
    knee = max(peaks.get("knee_r", 0), peaks.get("knee_l", 0))
    assert knee <= np.abs(s["generalised"][:, [4, 7]]).max() + 1e-9


def test_sizing_bad_input(robot):
    with pytest.raises(ValueError, match="ankle_share"):
        biped.sizing(robot, ankle_share=2.0)


def test_walk_equals_cli(cli):
    out = cli("walk", "--mode", "supported", "--seconds", "0.25", "--seed", "3", "--json")
    r = biped.walk(mode="supported", seconds=0.25, seed=3)
    s = r.summary
    assert s["mode"] == "supported" and s["steps"] == out["steps"]
    assert s["distance_m"] == pytest.approx(out["distance_m"], rel=1e-12, abs=1e-15)
    for j, v in out["rms_deg"].items():
        assert s["rms_deg"][j] == pytest.approx(v, rel=1e-12), j
    assert s["final_gains"]["kp"] == pytest.approx(out["final_gains"]["kp"], rel=1e-12)
    t = r.series["time"]
    assert len(t) == len(r.series["q_rk"]) > 0
    # Closed form: the series rows are 10 steps of 0.1 ms apart.
    np.testing.assert_allclose(np.diff(t), 1e-3, rtol=1e-9)
    assert s["iterations"] == out["iterations"] == 1
    assert r.gains.shape == (1, 100, 12)


def test_walk_bad_input():
    assert "supported" in biped.walk_modes()
    with pytest.raises(ValueError, match=r"mode=\"walking\": expected one of"):
        biped.walk(mode="walking", seconds=0.1)
    with pytest.raises(ValueError, match="record_every"):
        biped.walk(mode="supported", seconds=0.1, record_every=0)
    with pytest.raises(TypeError):
        biped.walk("supported")  # keyword-only


def test_walk_with_an_explicit_robot_equals_the_default():
    # The default robot scaled "to itself" (1.28 m, 60 kg, same cadence) is the report's
    # scaling: a second path through Plant::new must give the very same walk.
    a = biped.walk(mode="supported", seconds=0.25, seed=5)
    b = biped.walk(mode="supported", seconds=0.25, seed=5, robot=biped.Robot.default())
    assert a.summary["distance_m"] == b.summary["distance_m"]
    np.testing.assert_array_equal(a.series["q_rk"], b.series["q_rk"])


def test_balanced_walk_equals_cli(cli):
    # Issue 10's free walk through Python: the same summary as the CLI, zero residual, and
    # rows that are 10 steps of 0.1 ms apart (closed form).
    out = cli("walk", "--mode", "balanced", "--seconds", "2", "--json")
    r = biped.walk(mode="balanced", seconds=2.0)
    s = r.summary
    assert s["mode"] == "balanced" and s["steps"] == out["steps"]
    assert s["fell"] is False and out["fell"] is False
    assert s["distance_m"] == pytest.approx(out["distance_m"], rel=1e-12)
    for j, v in out["rms_deg"].items():
        assert s["rms_deg"][j] == pytest.approx(v, rel=1e-12), j
    assert s["residual"]["rms"]["y_N"] == 0.0
    for j, v in s["commanded_over_limit_fraction"].items():
        assert v == 0.0, j
    np.testing.assert_allclose(np.diff(r.series["time"]), 1e-3, rtol=1e-9)
    assert "tau_ankle_r_Nm" in r.series and "q_la_ddot" in r.series


def test_a_tuned_set_walks_as_the_cli(cli):
    # A tuned-parameter file through Python: the QP set (its plan, whole-body QP settings
    # and swing fade) gives the CLI's walk to the last digit, and every joint within issue
    # 10's 5 degrees RMS of the human (docs/walking-notebook.md item 19).
    path = fixture_path("walk", "balanced_qp.json")
    out = cli("walk", "--mode", "balanced", "--seconds", "4", "--params", path, "--json")
    s = biped.walk(mode="balanced", seconds=4.0, params=path).summary
    assert s["allocation"] == out["allocation"] == "whole-body QP (biped_sim::balance::wbc)"
    assert s["shape_swing_fade"] == {"hip": False, "knee": True, "ankle": True}
    assert s["params_source"] == out["params_source"]
    assert s["distance_m"] == pytest.approx(out["distance_m"], rel=1e-12)
    for j, v in out["rms_deg"].items():
        assert s["rms_deg"][j] == pytest.approx(v, rel=1e-12), j
        assert v <= 5.0, j


def test_a_tuned_set_walks_downhill_as_the_cli(cli):
    # On a -2 degree slope the QP set keeps its own plan (a plan's fit is checked on level
    # ground, docs/walking-notebook.md item 20) and Python walks the CLI's case to the last digit.
    path = fixture_path("walk", "balanced_qp.json")
    out = cli("walk", "--mode", "balanced", "--seconds", "3", "--params", path,
              "--slope-deg", "-2", "--json")
    s = biped.walk(mode="balanced", seconds=3.0, params=path, slope_deg=-2.0).summary
    assert s["settings"]["slope_deg"] == pytest.approx(-2.0, rel=1e-12)
    assert out["fell"] is False and s["fell"] is False
    assert s["distance_m"] == pytest.approx(out["distance_m"], rel=1e-12)
    with pytest.raises(ValueError, match="slope_deg"):
        biped.walk(mode="balanced", seconds=1.0, slope_deg=45.0)
    with pytest.raises(ValueError, match="balanced"):
        biped.walk(mode="report", seconds=1.0, slope_deg=1.0)


def test_a_bad_tuned_set_is_a_value_error(tmp_path):
    bad = tmp_path / "set.json"
    bad.write_text('{"robot": "x"')
    with pytest.raises(ValueError, match="line 1, column"):
        biped.walk(mode="balanced", seconds=1.0, params=str(bad))
    with pytest.raises(ValueError, match="balanced"):
        biped.walk(mode="report", seconds=1.0, params=str(bad))


def test_the_torque_rate_bound_and_step_timing_walk_as_the_cli(cli):
    # Issue 22's torque-rate bound and step timing as keywords: the CLI's walk to the last
    # digit, the settings echoed, every 1 ms torque change within 20 N.m (to round-off).
    out = cli("walk", "--seconds", "2", "--torque-rate-nm-per-ms", "20",
              "--step-timing", "8:2:0.1", "--json")
    s = biped.walk(seconds=2.0, torque_rate_nm_per_ms=20.0,
                   step_timing={"gain_per_m": 8.0, "max_rate": 2.0, "deadband_m": 0.1}).summary
    assert s["torque_rate_nm_per_ms"] == out["torque_rate_nm_per_ms"] == 20.0
    assert s["step_timing"] == out["step_timing"]
    assert s["distance_m"] == pytest.approx(out["distance_m"], rel=1e-12)
    for j, v in s["torque_change_max_nm_per_ms"].items():
        assert v <= 20.0 + 1e-9, j
    with pytest.raises(ValueError, match="step_timing"):
        biped.walk(seconds=1.0, step_timing={"gain_per_m": 8.0, "max_rate": 9.0, "deadband_m": 0.1})
    with pytest.raises(ValueError, match="torque_rate_nm_per_ms"):
        biped.walk(seconds=1.0, torque_rate_nm_per_ms=-1.0)


def test_the_unloaded_stance_rule_walks_as_the_cli(cli):
    # The default set carries the rule (fixtures/walk/balanced.json, stage r2); a request
    # field overrides it, as the CLI's --flight does, and a bad value names its field.
    default = biped.walk(seconds=1.0).summary
    assert default["flight"] == {"load_n": 10.0, "min_s": 0.01}
    out = cli("walk", "--seconds", "2", "--flight", "20:0.02", "--json")
    s = biped.walk(seconds=2.0, flight={"load_n": 20.0, "min_s": 0.02}).summary
    assert s["flight"] == out["flight"] == {"load_n": 20.0, "min_s": 0.02}
    assert s["distance_m"] == pytest.approx(out["distance_m"], rel=1e-12)
    with pytest.raises(ValueError, match="flight"):
        biped.walk(seconds=1.0, flight={"load_n": 10.0, "min_s": 5.0})
