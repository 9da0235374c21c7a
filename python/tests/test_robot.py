"""Robot and Chain: loading, dicts, validation errors with the CLI's messages."""

import json

import pytest

import biped
from conftest import fixture_path


def test_default_robot_is_fixtures_robot_json(robot):
    # Independent source: the JSON file itself, read by Python's json module.
    with open(fixture_path("robot.json")) as f:
        d = json.load(f)
    ours = robot.to_dict()["segments"]
    for seg, v in d["segments"].items():
        for k in ("mass_kg", "com_m", "inertia_kgm2", "length_m"):
            assert ours[seg][k] == v[k], (seg, k)
    assert robot.total_mass_kg == d["total_mass_kg"] == 60.0
    assert robot.gravity_mps2 == d["gravity_mps2"]
    assert biped.Robot.load(fixture_path("robot.json")).to_dict() == robot.to_dict()


def test_from_dict_round_trip_and_standing_height(robot):
    r2 = biped.Robot.from_dict(robot.to_dict())
    assert r2.to_dict() == robot.to_dict()
    d = robot.to_dict()
    s, c = d["segments"], d["contact"]
    # Closed form: thigh + shank − (lowest sphere centre − radius).
    lowest = min(c["heel_m"][1], c["toe_m"][1]) - c["radius_m"]
    assert robot.standing_hip_height_m == pytest.approx(s["thigh"]["length_m"] + s["shank"]["length_m"] - lowest, rel=1e-15)
    q = robot.standing_configuration(0.25)
    assert list(q) == [0.0, 0.25 + robot.standing_hip_height_m] + [0.0] * 7


def test_bad_field_raises_value_error_naming_the_field(robot):
    d = robot.to_dict()
    d["segments"]["thigh"]["mass_kg"] = -1.0
    with pytest.raises(ValueError, match=r"segments\.thigh\.mass_kg: must be > 0"):
        biped.Robot.from_dict(d)
    d = robot.to_dict()
    d["segments"]["thigh"]["masss_kg"] = 1.0
    with pytest.raises(ValueError, match="unknown field `masss_kg`"):
        biped.Robot.from_dict(d)
    with pytest.raises(ValueError, match="expected a dict"):
        biped.Robot.from_dict([1, 2])


def test_same_message_as_the_cli(tmp_path, robot, cli_error):
    d = robot.to_dict()
    d["segments"]["shank"]["inertia_kgm2"] = 0.0
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(d, indent=2))
    code, line = cli_error("dyn", "--robot", str(p), "--q", "0,1,0,0,0,0,0,0,0", "--json")
    assert code == 2
    with pytest.raises(ValueError) as e:
        biped.Robot.load(str(p))
    assert str(e.value) in line  # the CLI prints the same message (maybe with context)


def test_missing_file():
    with pytest.raises(FileNotFoundError, match="cannot read"):
        biped.Robot.load("/nonexistent/robot.json")
    with pytest.raises(FileNotFoundError):
        biped.Chain.load("/nonexistent/chain.json")


def test_chain_properties(robot):
    c = biped.Chain.load(fixture_path("report_chain.json"))
    assert c.dof == 7 and c.length_unit == "unitless"
    leg = robot.leg_chain
    assert leg.joint_names[4] == "knee"
    assert leg.limits.shape == (7, 2)
    assert list(leg.limits[4]) == [-3.141592653589793, 0.0]  # knee range of fixtures/robot.json
    assert biped.Chain.from_dict(leg.to_dict()).to_dict() == leg.to_dict()


def test_urdf_text_equals_export_urdf(tmp_path, robot, cli_error):
    p = tmp_path / "r.urdf"
    code, _ = cli_error("export-urdf", "--out", str(p))
    assert code == 0
    assert robot.urdf() == p.read_text()
