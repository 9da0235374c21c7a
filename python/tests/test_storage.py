"""OpenSim Storage files: read the embedded gait fixture, write and read back."""

import numpy as np
import pytest

import biped
from conftest import fixture_path


def test_read_mean_stride():
    s = biped.read_storage(fixture_path("gait", "mean_stride.sto"))
    cols = s["columns"]
    # Independent: count the labels line of the file by hand.
    with open(fixture_path("gait", "mean_stride.sto")) as f:
        lines = f.read().splitlines()
    labels = lines[lines.index("endheader") + 1].split("\t")
    assert list(cols) == labels
    assert all(len(v) == len(cols[s["time_label"]]) for v in cols.values())
    header = {ln.split("=", 1)[0]: ln.split("=", 1)[1] for ln in lines[: lines.index("endheader")] if "=" in ln}
    for k, v in header.items():
        if k not in ("nRows", "nColumns", "version", "inDegrees"):
            assert s["header"].get(k) == v


def test_write_read_round_trip(tmp_path):
    t = np.linspace(0, 1, 11)
    cols = {"time": t, "knee_angle_r": np.radians(np.linspace(-60, 0, 11)), "pelvis_tx": 0.5 * t}
    p = str(tmp_path / "x.sto")
    biped.write_storage(p, cols, decimals=None, header={"note": "test"})
    back = biped.read_storage(p)
    assert back["kinds"] == {"knee_angle_r": "angle", "pelvis_tx": "translation"}
    assert back["header"]["note"] == "test"
    assert back["header"]["inDegrees"] == "yes"
    # Degrees in the file, radians back (shortest round-trip text: equal to 1 ulp of the conversion).
    np.testing.assert_allclose(back["columns"]["knee_angle_r"], cols["knee_angle_r"], rtol=1e-15, atol=1e-15)
    np.testing.assert_array_equal(back["columns"]["pelvis_tx"], cols["pelvis_tx"])


def test_bad_input(tmp_path):
    p = str(tmp_path / "y.sto")
    with pytest.raises(ValueError, match="no time column"):
        biped.write_storage(p, {"t": [0, 1]})
    with pytest.raises(ValueError, match=r"expected shape \(2,\)"):
        biped.write_storage(p, {"time": [0, 1], "a": [1, 2, 3]})
    with pytest.raises(ValueError, match="increasing"):
        biped.write_storage(p, {"time": [1, 0], "a": [1, 2]})
    with pytest.raises(FileNotFoundError):
        biped.read_storage(str(tmp_path / "missing.sto"))
