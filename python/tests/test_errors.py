"""Bad input through every kind of argument (issue 24): a missing file is FileNotFoundError
naming the path, a bad value ValueError naming the argument, a non-real or missing array a
ValueError/TypeError naming the argument — the same everywhere.

walk() has its own tests (test_sizing_walk.py)."""

import os
import pathlib
import re

import numpy as np
import pytest

import biped
from conftest import fixture_path

LEGS = fixture_path("sweeps", "legs.json")


def missing(tmp_path, name):
    p = tmp_path / "no" / "such" / name
    assert not p.exists()
    return str(p)


# ---- files -------------------------------------------------------------------------------


def path_calls(tmp_path):
    """Every function that reads a file, given a path that does not exist."""
    return [
        ("Robot.load", "path", missing(tmp_path, "robot.json"), lambda p: biped.Robot.load(p)),
        ("Chain.load", "path", missing(tmp_path, "chain.json"), lambda p: biped.Chain.load(p)),
        ("read_storage", "path", missing(tmp_path, "x.sto"), lambda p: biped.read_storage(p)),
        ("sizing", "motors", missing(tmp_path, "motors.json"), lambda p: biped.sizing(motors=p)),
        ("sweep", "spec", missing(tmp_path, "spec.json"), lambda p: biped.sweep(p)),
        ("sweep_variants", "spec", missing(tmp_path, "spec.json"), lambda p: biped.sweep_variants(p)),
    ]


@pytest.mark.parametrize("i", range(6))
def test_a_missing_file_is_file_not_found_naming_the_path(tmp_path, i):
    what, arg, path, call = path_calls(tmp_path)[i]
    with pytest.raises(FileNotFoundError) as e:
        call(path)
    msg = str(e.value)
    assert path in msg, (what, msg)
    assert msg.startswith(f"{arg}: cannot read "), (what, msg)
    # A pathlib.Path is read the same way.
    with pytest.raises(FileNotFoundError, match="cannot read"):
        call(pathlib.Path(path))


def test_a_directory_is_not_a_file(tmp_path):
    with pytest.raises(IsADirectoryError, match=rf"^path: cannot read {re.escape(str(tmp_path))}: is a directory"):
        biped.Robot.load(str(tmp_path))
    with pytest.raises(IsADirectoryError, match="spec: cannot read"):
        biped.sweep(str(tmp_path))


def test_writing_into_a_missing_directory_is_file_not_found(tmp_path):
    p = missing(tmp_path, "out.sto")
    with pytest.raises(FileNotFoundError) as e:
        biped.write_storage(p, {"time": [0.0, 1.0], "a": [1.0, 2.0]})
    assert p in str(e.value)


def test_an_existing_file_still_reads():
    # The check before reading lets a real file through (and the error of a bad one is the
    # library's ValueError, not an OSError).
    assert biped.Robot.load(fixture_path("robot.json")).total_mass_kg == 60.0
    assert len(biped.sweep_variants(LEGS)) == 25


# ---- integers ----------------------------------------------------------------------------


def int_calls(robot):
    """(argument, call taking the value) for every integer argument."""
    leg = robot.leg_chain
    return [
        ("seed", lambda v: biped.workspace(leg, 10, v)),
        ("samples", lambda v: biped.workspace(leg, v, 1)),
        ("seed", lambda v: biped.minimize("sphere", dim=2, iters=2, seed=v)),
        ("particles", lambda v: biped.minimize("sphere", dim=2, iters=2, particles=v)),
        ("iters", lambda v: biped.minimize("sphere", dim=2, iters=v)),
        ("dim", lambda v: biped.minimize("sphere", dim=v, iters=2)),
        ("strides", lambda v: biped.sizing(robot, strides=v)),
    ]


@pytest.mark.parametrize("i", range(7))
def test_a_negative_integer_is_a_value_error_naming_the_argument(robot, i):
    arg, call = int_calls(robot)[i]
    with pytest.raises(ValueError, match=rf"^{arg}=-1: must be a non-negative integer"):
        call(-1)
    # Beyond 64 bits: a ValueError too, not an OverflowError.
    with pytest.raises(ValueError, match=rf"^{arg}=\d+: must be "):
        call(2**70)
    # Not an integer: TypeError naming the argument.
    with pytest.raises(TypeError, match=rf"^{arg}: expected an integer, got float"):
        call(1.5)
    with pytest.raises(TypeError, match=rf"^{arg}: expected an integer, got str"):
        call("3")


def test_integers_of_any_integer_type_are_accepted(robot):
    a = biped.workspace(robot, 200, 3)
    b = biped.workspace(robot, np.int32(200), np.uint64(3))
    assert a["volume"] == b["volume"] and b["seed"] == 3
    # The full u64 range of seeds (the CLI's --seed) is accepted.
    assert biped.workspace(robot, 10, 2**64 - 1)["seed"] == 2**64 - 1
    r = biped.minimize("sphere", dim=np.int64(2), iters=np.int16(3), particles=5, seed=np.uint8(1))
    assert r["iterations"] == 3 and r["best_x"].shape == (2,)


def test_upper_bounds_name_the_argument(tmp_path, robot):
    with pytest.raises(ValueError, match=r"^particles=100000, dim=1000: the swarm would hold"):
        biped.minimize("sphere", dim=1000, particles=100_000)
    with pytest.raises(ValueError, match=r"^particles=\d+, dim=1000000000000000: the swarm would hold"):
        biped.minimize("sphere", dim=10**15)
    with pytest.raises(ValueError, match=r"^strides=101: must be at most 100"):
        biped.sizing(robot, strides=101)
    with pytest.raises(ValueError, match=r"^sample_hz=1000000: must be at most 10000 Hz"):
        biped.sizing(robot, sample_hz=1e6)
    out = str(tmp_path / "unused.sto")
    with pytest.raises(ValueError, match=r"^decimals=-1: must be a non-negative integer"):
        biped.write_storage(out, {"time": [0.0, 1.0]}, decimals=-1)
    with pytest.raises(ValueError, match=r"^decimals=21: must be at most 20"):
        biped.write_storage(out, {"time": [0.0, 1.0]}, decimals=21)
    assert not os.path.exists(out)


# ---- floats ------------------------------------------------------------------------------


def test_a_non_finite_number_names_the_argument(robot):
    with pytest.raises(ValueError, match=r"^safety_factor=NaN: must be a finite number$"):
        biped.sizing(robot, safety_factor=float("nan"))
    with pytest.raises(ValueError, match=r"^ankle_share=inf: must be a finite number$"):
        biped.sizing(robot, ankle_share=float("inf"))
    with pytest.raises(ValueError, match=r"^target_cost=NaN: must be a finite number$"):
        biped.minimize("sphere", dim=2, target_cost=float("nan"))
    with pytest.raises(ValueError, match="ground_m"):
        robot.standing_configuration(float("nan"))
    with pytest.raises(ValueError, match=r"^ground_height_m=NaN: must be a finite number$"):
        biped.contact_forces(np.zeros(9), ground_height_m=float("nan"))
    with pytest.raises(ValueError, match=r"^ground_slope_rad=inf: must be a finite number$"):
        biped.contact_forces(np.zeros(9), ground_slope_rad=float("inf"))
    with pytest.raises(ValueError, match=r"^ground_height_m=0, ground_slope_rad=2: .*between"):
        biped.contact_forces(np.zeros(9), ground_slope_rad=2.0)


# ---- arrays ------------------------------------------------------------------------------


def test_none_for_an_array_is_a_type_error_naming_the_argument(robot):
    leg = robot.leg_chain
    # numpy reads None as NaN; the message must say None and name the argument.
    with pytest.raises(TypeError, match=r"^q: expected an array of numbers, got None$"):
        biped.fk(leg, None)
    with pytest.raises(TypeError, match=r"^Q: expected an array of numbers, got None$"):
        biped.fk_many(leg, None)
    with pytest.raises(TypeError, match=r"^q: expected an array of numbers, got None$"):
        biped.mass_matrix(None)
    with pytest.raises(TypeError, match=r"^qdd: expected an array of numbers, got None$"):
        biped.inverse_dynamics(np.zeros(9), np.zeros(9), None)
    with pytest.raises(TypeError, match=r"^X: expected an array of numbers, got None$"):
        biped.test_function("sphere", None)
    # None inside a list: the index, not a NaN.
    with pytest.raises(ValueError, match=r"^q: value at flat index 2 is None"):
        biped.fk(leg, [0, 0, None, 0, 0, 0, 0])
    # Optional arrays keep None as "not given".
    assert biped.bias(np.zeros(9), None)[0].shape == (9,)


@pytest.mark.parametrize("dtype", [np.complex64, np.complex128])
def test_a_complex_array_is_refused_naming_the_argument(tmp_path, robot, dtype):
    leg = robot.leg_chain
    q = np.zeros(7, dtype=dtype)
    # Even with a zero imaginary part: the dtype says the values are not real numbers.
    with pytest.raises(ValueError, match=r"^q: complex values \(dtype complex(64|128)\) are not accepted"):
        biped.fk(leg, q)
    with pytest.raises(ValueError, match=r"^Q: complex values"):
        biped.fk_many(leg, np.zeros((3, 7), dtype=dtype))
    with pytest.raises(ValueError, match=r"^qd: complex values"):
        biped.bias(np.zeros(9), np.zeros(9, dtype=dtype))
    with pytest.raises(ValueError, match=r"^tau: complex values"):
        biped.forward_dynamics(np.zeros(9), None, np.zeros(6, dtype=dtype))
    with pytest.raises(ValueError, match=r"^bounds: complex values"):
        biped.minimize(lambda X: X.sum(1), np.array([[0, 0], [1, 1]], dtype=dtype))
    with pytest.raises(ValueError, match=r'^columns\["a"\]: complex values'):
        biped.write_storage(str(tmp_path / "c.sto"), {"time": [0.0, 1.0], "a": np.ones(2, dtype=dtype)})
    assert not any(tmp_path.iterdir())


def test_complex_values_in_a_list_are_refused():
    leg = biped.Robot.default().leg_chain
    with pytest.raises(ValueError, match=r"^q: complex values"):
        biped.fk(leg, [0, 1j, 0, 0, 0, 0, 0])
    # A complex Python object among numbers (an object array): its index.
    with pytest.raises(ValueError, match=r"^q: value at flat index 1 is complex"):
        biped.fk(leg, np.array([0, 1 + 0j, 0, 0, 0, 0, 0], dtype=object))


def test_a_cost_function_returning_complex_costs_is_refused():
    with pytest.raises(ValueError, match=r"^f: must return 10 costs as real numbers \(f\(X\): complex"):
        biped.minimize(lambda X: (X * X).sum(1) + 0j, ([0, 0], [1, 1]), particles=10, iters=2)
    # Non-finite costs are still allowed (they count as the worst).
    r = biped.minimize(lambda X: np.where(X[:, 0] > 0.5, np.nan, X[:, 0]), ([0], [1]), particles=10, iters=3)
    assert r["nonfinite_costs"] > 0 and np.isfinite(r["best_cost"])


def test_other_non_numbers_are_refused(robot):
    leg = robot.leg_chain
    for bad, what in [("0.5", "str"), (b"0", "bytes"), (np.zeros(7, dtype=bool), "ndarray of dtype bool"),
                      (np.array(["0"] * 7), "ndarray of dtype <U1")]:
        with pytest.raises(ValueError, match=rf"^q: expected an array of numbers, got {what}"):
            biped.fk(leg, bad)
    with pytest.raises(ValueError, match=r"^q: expected an array of numbers, got list"):
        biped.fk(leg, [[0, 0], [0]])  # ragged


def test_real_arrays_of_every_real_dtype_are_accepted(robot):
    leg = robot.leg_chain
    T = biped.fk(leg, np.zeros(7))
    for dtype in (np.float32, np.float16, np.int8, np.int64, np.uint16):
        np.testing.assert_array_equal(biped.fk(leg, np.zeros(7, dtype=dtype)), T)
    np.testing.assert_array_equal(biped.fk(leg, [0] * 7), T)
    np.testing.assert_array_equal(biped.fk(leg, np.zeros(14)[::2]), T)  # not contiguous
