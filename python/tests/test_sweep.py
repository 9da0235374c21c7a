"""Design sweeps from Python against the CLI's results on the same spec."""

import json
import os
import re

import pytest

import biped

from conftest import ROOT, fixture_path

LEGS = fixture_path("sweeps", "legs.json")


def test_sweep_rows_equal_the_cli(tmp_path, cli_run):
    out = tmp_path / "legs"
    cli_run("sweep", "--spec", LEGS, "--out", str(out))
    with open(out / "results.jsonl") as f:
        cli_rows = [json.loads(line) for line in f]
    rows = biped.sweep(LEGS)
    assert len(rows) == 25 == len(cli_rows)
    # Same code, same text: every row equal to the CLI's.
    assert rows == cli_rows


def test_sweep_shard_and_variants():
    vs = biped.sweep_variants(LEGS)
    assert [v["index"] for v in vs] == list(range(25))
    # Grid, first parameter slowest; the levels end on min and max as written.
    assert vs[0]["params"] == {"thigh_length_m": 0.2583, "shank_length_m": 0.2414}
    assert vs[24]["params"] == {"thigh_length_m": 0.3875, "shank_length_m": 0.362}
    # Shard 1 of 4 holds the indices i with i mod 4 = 1 (docs/sweeps.md).
    part = biped.sweep(LEGS, shard="1/4")
    assert [r["index"] for r in part] == [1, 5, 9, 13, 17, 21]


def test_sweep_nearest_default_equals_sizing():
    # Second method: the variant with the default robot's lengths (v000012) sizes exactly as
    # biped.sizing() of the default robot (the same function).
    row = biped.sweep(LEGS, shard="12/25")[0]
    s = biped.sizing()
    peak = max(j["peak_nm"] for j in s["joints"])
    assert row["metrics"]["sizing.peak_max_nm"] == pytest.approx(peak, rel=1e-12)


def test_sweep_bad_input(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"name": "x", "design": {"method": "grid"}, "parameters": [], "analyses": {"sizing": {}}}')
    with pytest.raises(ValueError, match="parameters"):
        biped.sweep(str(bad))
    with pytest.raises(ValueError, match="--shard"):
        biped.sweep(LEGS, shard="4/4")
    # A missing spec is FileNotFoundError naming the argument and the path (issue 24).
    missing = os.path.join(ROOT, "no", "such.json")
    with pytest.raises(FileNotFoundError, match=f"^spec: cannot read {re.escape(missing)}: "):
        biped.sweep(missing)
