#!/usr/bin/env python3
"""OpenSim 4.6's own SimmSpline values of subject01's knee translation functions.

Writes fixtures/opensim/knee_spline.json: the knots of knee_r's translation1 (x) and
translation2 (y) SimmSplines read from ../shared/data/subject01/planar/subject01.osim through
the OpenSim API, and OpenSim's value and first derivative at test angles (including two
outside the knot range). `crates/sizing/tests/osim.rs` checks our SimmSpline against it.
Usage: target/venv-osim/bin/python tools/opensim_knee_spline.py
"""
import json
import os

import opensim as osim

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
model = osim.Model(os.path.join(ROOT, "..", "shared", "data", "subject01", "planar",
                                "subject01.osim"))
knee = osim.CustomJoint.safeDownCast(model.getJointSet().get("knee_r"))
st = knee.getSpatialTransform()
angles = [-2.3, -2.0, -1.5, -1.0, -0.6, -0.3, -0.1745, 0.0, 0.1, 0.3, 1.0, 2.0, 2.2]
out = {"note": "OpenSim 4.6 SimmSpline of subject01.osim knee_r translation functions "
               "(inner spline, before the MultiplierFunction scale); tools/opensim_knee_spline.py",
       "angles_rad": angles}
for name, ax in (("translation1", st.get_translation1()), ("translation2", st.get_translation2())):
    mf = osim.MultiplierFunction.safeDownCast(ax.get_function())
    sp = osim.SimmSpline.safeDownCast(mf.getFunction())
    xs = [sp.getX(i) for i in range(sp.getSize())]
    ys = [sp.getY(i) for i in range(sp.getSize())]
    vals, ders = [], []
    for a in angles:
        v = osim.Vector(1, a)
        vals.append(sp.calcValue(v))
        d = osim.StdVectorInt()
        d.append(0)
        ders.append(sp.calcDerivative(d, v))
    out[name] = {"scale": mf.getScale(), "x": xs, "y": ys, "value": vals, "slope": ders}
path = os.path.join(ROOT, "fixtures", "opensim", "knee_spline.json")
with open(path, "w") as f:
    json.dump(out, f, indent=1)
print("wrote", path)
