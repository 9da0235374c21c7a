"""Kinematics: fk against the report's eq. 2.4 and the CLI, fk_many against fk, workspace
against the CLI, and bad input."""

import numpy as np
import pytest

import biped
from conftest import fixture_path, report_number


@pytest.fixture(scope="module")
def report_chain():
    return biped.Chain.load(fixture_path("report_chain.json"))


def test_fk_reproduces_eq_2_4(report_chain):
    # Independent source: the report's printed T (eq. 2.4), rounded to 8.66 ≈ 5√3.
    q = report_number("fk.q_rad")
    expected = np.array(report_number("fk.pose"))
    T = biped.fk(report_chain, q)
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T, expected, atol=5e-3)


def test_fk_equals_cli(report_chain, cli):
    q = [0.1, 0.5, -0.3, 0.2, 0.7, -0.1, 0.4]
    out = cli("fk", "--chain", fixture_path("report_chain.json"), "--q", ",".join(map(str, q)), "--json")
    np.testing.assert_allclose(biped.fk(report_chain, q), np.array(out["pose"]), rtol=0, atol=1e-12)


def test_fk_closed_form_single_joint():
    # One modified-DH joint with a = 2, α = 0, d = 0.5: T = Tx(a)·Rz(q)·Tz(d) (Craig).
    c = biped.Chain.from_dict({"name": "one", "convention": "modified", "length_unit": "m", "joints": [
        {"name": "j", "a": 2.0, "alpha_rad": 0.0, "d": 0.5, "offset_rad": 0.0, "min_rad": -3, "max_rad": 3}]})
    q = 0.7
    T = biped.fk(c, [q])
    expected = np.array([[np.cos(q), -np.sin(q), 0, 2.0], [np.sin(q), np.cos(q), 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]])
    np.testing.assert_allclose(T, expected, atol=1e-15)


def test_fk_many_equals_fk(robot):
    leg = robot.leg_chain
    rng = np.random.default_rng(3)
    lim = leg.limits
    Q = rng.uniform(lim[:, 0], lim[:, 1], size=(1000, 7))
    Ts = biped.fk_many(leg, Q)
    assert Ts.shape == (1000, 4, 4)
    for i in (0, 1, 511, 512, 999):
        np.testing.assert_array_equal(Ts[i], biped.fk(leg, Q[i]))
    assert biped.fk_many(leg, np.zeros((0, 7))).shape == (0, 4, 4)


def test_workspace_equals_cli(robot, cli):
    out = cli("workspace", "--robot", fixture_path("robot.json"), "--samples", "5000", "--seed", "11", "--json")
    ws = biped.workspace(robot, 5000, 11)
    for k in ("min", "max"):
        np.testing.assert_array_equal(ws[k], out[k])
    assert ws["occupied_voxels"] == out["occupied_voxels"]
    assert ws["volume"] == out["volume"]
    pts = biped.workspace(robot.leg_chain, 5000, 11, keep_points=True)["points"]
    assert pts.shape == (5000, 3)
    np.testing.assert_array_equal(pts.min(axis=0), ws["min"])


def test_bad_input(report_chain):
    with pytest.raises(ValueError, match=r"q: expected shape \(7,\)"):
        biped.fk(report_chain, [0.0] * 6)
    with pytest.raises(ValueError, match="q: value at flat index 2 is not finite"):
        biped.fk(report_chain, [0, 0, np.nan, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="expected an array of numbers"):
        biped.fk(report_chain, ["a"] * 7)
    with pytest.raises(ValueError, match=r"Q: expected shape \(n, 7\)"):
        biped.fk_many(report_chain, np.zeros((5, 6)))
    with pytest.raises(ValueError, match=r"outside its range"):
        biped.fk(report_chain, [3.0, 0, 0, 0, 0, 0, 0], check_limits=True)
    with pytest.raises(TypeError, match="unexpected keyword argument 'chek_limits'"):
        biped.fk(report_chain, [0.0] * 7, chek_limits=True)
    with pytest.raises(ValueError, match="samples must be at least 1"):
        biped.workspace(report_chain, 0, 1)
    with pytest.raises(ValueError, match="expected a biped.Robot or a biped.Chain"):
        biped.workspace("leg", 10, 1)
