#!/usr/bin/env python3
"""OpenSim's own inverse dynamics of subject01's planar walk -> fixtures/opensim/.

Reference data for `crates/sizing` (issue 6, "Validation against OpenSim"). Runs
OpenSim 4.6's InverseDynamicsTool (PyPI package `opensim`) on
../shared/data/subject01/planar/ with the setup OpenSim's own example uses for this trial:
  model      subject01.osim (planar 10-DOF Gait10dof18musc, 72.6 kg)
  kinematics subject01_walk_IK.mot (60 Hz, degrees)
  loads      subject01_walk_grf.xml (ExternalLoads: right -> calcn_r, `1_` -> calcn_l) with
             subject01_walk_grf.mot (600 Hz)
  time       0 .. 2.5 s
  filter     lowpass_cutoff_frequency_for_coordinates = 6 Hz
  excluded   Muscles
Writes fixtures/opensim/subject01_planar_id.sto (OpenSim's own .sto writer) and prints
the right/left-stride peaks of hip, knee and ankle moments for comparison with
../shared/reference/opensim-id-notes.md point 6.

Usage:  python3 -m venv target/venv-osim && target/venv-osim/bin/pip install opensim
        target/venv-osim/bin/python tools/opensim_id.py [--data DIR] [--out FILE]
Never called from cargo; the committed output is the reference.
"""

import argparse
import os
import shutil
import tempfile

import opensim as osim

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_id(data_dir: str, out_file: str) -> None:
    """Runs InverseDynamicsTool and copies its result to out_file."""
    planar = os.path.join(data_dir, "subject01", "planar")
    work = tempfile.mkdtemp(prefix="opensim_id_")
    # The ExternalLoads' <datafile> is relative: copy the inputs beside each other.
    for f in ("subject01.osim", "subject01_walk_IK.mot", "subject01_walk_grf.mot",
              "subject01_walk_grf.xml"):
        shutil.copy(os.path.join(planar, f), work)
    model = osim.Model(os.path.join(work, "subject01.osim"))
    model.initSystem()
    tool = osim.InverseDynamicsTool()
    tool.setModel(model)
    tool.setName("subject01_planar")
    tool.setCoordinatesFileName(os.path.join(work, "subject01_walk_IK.mot"))
    tool.setExternalLoadsFileName(os.path.join(work, "subject01_walk_grf.xml"))
    tool.setLowpassCutoffFrequency(6.0)
    tool.setStartTime(0.0)
    tool.setEndTime(2.5)
    excl = osim.ArrayStr()
    excl.append("Muscles")
    tool.setExcludedForces(excl)
    tool.setResultsDir(work)
    tool.setOutputGenForceFileName("id.sto")
    if not tool.run():
        raise SystemExit("InverseDynamicsTool failed")
    os.makedirs(os.path.dirname(out_file), exist_ok=True)
    shutil.copy(os.path.join(work, "id.sto"), out_file)
    shutil.rmtree(work, ignore_errors=True)


def peaks(sto: str) -> None:
    """Prints min/max of the sagittal moments over each leg's complete stride."""
    table = osim.TimeSeriesTable(sto)
    t = list(table.getIndependentColumn())
    for leg, (t0, t1) in (("r", (0.6183, 1.8533)), ("l", (1.2467, 2.4600))):
        idx = [i for i, ti in enumerate(t) if t0 <= ti <= t1]
        for joint in ("hip_flexion", "knee_angle", "ankle_angle"):
            col = table.getDependentColumn(f"{joint}_{leg}_moment").to_numpy()
            seg = [col[i] for i in idx]
            i_min = min(range(len(seg)), key=lambda k: seg[k])
            pct = 100.0 * (t[idx[i_min]] - t0) / (t1 - t0)
            print(f"{joint}_{leg}: min {min(seg):8.2f} N·m at {pct:5.1f} %, max {max(seg):8.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(ROOT, "fixtures", "opensim",
                                                  "subject01_planar_id.sto"))
    a = ap.parse_args()
    run_id(os.path.abspath(a.data), os.path.abspath(a.out))
    print(f"wrote {a.out}")
    peaks(a.out)


if __name__ == "__main__":
    main()
