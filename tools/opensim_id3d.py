#!/usr/bin/env python3
"""OpenSim's own 3-D inverse dynamics of subject01's walk -> fixtures/opensim/.

Reference data for `crates/sizing` (issue 11, 3-D leg inverse dynamics). Runs OpenSim 4.6's
InverseDynamicsTool (PyPI package `opensim`) on ../shared/data/subject01/long/ with the same
setup as tools/opensim_id.py uses for the planar check:
  model      subject01_simbody.osim (3-D 23-DOF gait2392-type model, 72.6 kg)
  kinematics subject01_walk1_ik.mot (3-D IK, 0.5-4.0 s, 60 Hz, degrees)
  loads      subject01_walk1_grf.xml (ExternalLoads: right -> calcn_r, `l_` -> calcn_l) with
             subject01_walk1_grf.mot (600 Hz, 15 s)
  time       0.5 .. 4.0 s
  filter     lowpass_cutoff_frequency_for_coordinates = 6 Hz
  excluded   Muscles
Writes fixtures/opensim/subject01_3d_id.sto (OpenSim's own .sto writer), prints the
first complete right stride's (0.618-1.853 s) peaks of the leg moments and the wall time of
tool.run() (median of --repeat runs; docs/performance-sizing.md).

Usage:  python3 -m venv target/venv-osim && target/venv-osim/bin/pip install opensim==4.6 numpy
        target/venv-osim/bin/python tools/opensim_id3d.py [--data DIR] [--out FILE] [--repeat N]
Never called from cargo; the committed output is the reference.
"""

import argparse
import os
import shutil
import statistics
import tempfile
import time

import opensim as osim

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FILES = ("subject01_simbody.osim", "subject01_walk1_ik.mot", "subject01_walk1_grf.mot",
         "subject01_walk1_grf.xml")


def run_id(data_dir: str, out_file: str, repeat: int) -> list:
    """Runs InverseDynamicsTool `repeat` times, copies the result to out_file, returns times."""
    long = os.path.join(data_dir, "subject01", "long")
    work = tempfile.mkdtemp(prefix="opensim_id3d_")
    # The ExternalLoads' <datafile> is relative: copy the inputs beside each other.
    for f in FILES:
        shutil.copy(os.path.join(long, f), work)
    walls = []
    for _ in range(max(1, repeat)):
        model = osim.Model(os.path.join(work, "subject01_simbody.osim"))
        model.initSystem()
        tool = osim.InverseDynamicsTool()
        tool.setModel(model)
        tool.setName("subject01_3d")
        tool.setCoordinatesFileName(os.path.join(work, "subject01_walk1_ik.mot"))
        tool.setExternalLoadsFileName(os.path.join(work, "subject01_walk1_grf.xml"))
        tool.setLowpassCutoffFrequency(6.0)
        tool.setStartTime(0.5)
        tool.setEndTime(4.0)
        excl = osim.ArrayStr()
        excl.append("Muscles")
        tool.setExcludedForces(excl)
        tool.setResultsDir(work)
        tool.setOutputGenForceFileName("id.sto")
        t0 = time.perf_counter()
        ok = tool.run()
        walls.append(time.perf_counter() - t0)
        if not ok:
            raise SystemExit("InverseDynamicsTool failed")
    os.makedirs(os.path.dirname(out_file), exist_ok=True)
    shutil.copy(os.path.join(work, "id.sto"), out_file)
    shutil.rmtree(work, ignore_errors=True)
    return walls


def peaks(sto: str) -> None:
    """Prints min/max of the leg moments over the first complete right stride."""
    table = osim.TimeSeriesTable(sto)
    t = list(table.getIndependentColumn())
    t0, t1 = 0.618, 1.853
    idx = [i for i, ti in enumerate(t) if t0 <= ti <= t1]
    for c in ("hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r",
              "ankle_angle_r", "subtalar_angle_r"):
        col = table.getDependentColumn(f"{c}_moment").to_numpy()
        seg = [col[i] for i in idx]
        print(f"{c}: min {min(seg):8.2f} N·m, max {max(seg):8.2f} N·m")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(ROOT, "fixtures", "opensim",
                                                  "subject01_3d_id.sto"))
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    walls = run_id(os.path.abspath(a.data), os.path.abspath(a.out), a.repeat)
    print(f"wrote {a.out}")
    print(f"InverseDynamicsTool.run(): median {1e3 * statistics.median(walls):.1f} ms over "
          f"{len(walls)} runs (min {1e3 * min(walls):.1f} ms), opensim {osim.__version__}")
    peaks(a.out)


if __name__ == "__main__":
    main()
