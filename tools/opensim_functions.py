#!/usr/bin/env python3
"""OpenSim 4.6's own values of its function types -> fixtures/opensim/rajagopal/opensim_functions.json.

Reference data for `crates/sizing/tests/osim_functions.rs` (issue 25). Each case is an XML
element as it appears in an .osim file (PolynomialFunction, LinearFunction, Constant,
SimmSpline, NaturalCubicSpline, PiecewiseLinearFunction, GCVSpline of degree 1/3/5/7,
MultiplierFunction wrapping others), with coefficients chosen for the test (not taken from any
model). OpenSim reads each element itself (`OpenSimObject.makeObjectFromFile`, so its own XML
reading and type renames apply: a `NaturalCubicSpline` element becomes a `SimmSpline`) and
evaluates value, first and second derivative (`Function.calcValue`, `calcDerivative` with
derivative components [0] and [0, 0]) at sample points inside and outside the knot range.

With --model (the prepared rajagopal_walk.osim, see tools/opensim_id_rajagopal.py) it also
evaluates the model's own walker-knee and patellofemoral TransformAxis functions and its
CoordinateCouplerConstraint functions (values only, under "model_functions"; the test reads
their coefficients from the model when the data folder is present).

Usage: target/venv-osim/bin/python tools/opensim_functions.py [--model FILE] [--out FILE]
"""

import argparse
import json
import os
import tempfile

import numpy as np
import opensim as osim

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
osim.Logger.removeFileSink()  # no opensim.log in the working directory

KNOTS_X = "-0.8 -0.35 0.1 0.42 0.9 1.3 1.95 2.4"
KNOTS_Y = "0.012 -0.004 0.021 0.035 0.018 -0.010 0.006 0.030"
CASES = [
    ("polynomial_quartic", '<PolynomialFunction name="function"><coefficients>0.013 -0.031 '
     '-0.027 0.083 0.002</coefficients></PolynomialFunction>', (-0.5, 2.6)),
    ("polynomial_constant", '<PolynomialFunction name="function"><coefficients>2.5'
     '</coefficients></PolynomialFunction>', (-1.0, 1.0)),
    ("linear", '<LinearFunction name="function"><coefficients> 1.7 -0.3</coefficients>'
     '</LinearFunction>', (-1.0, 1.0)),
    ("constant", '<Constant name="function"><value>0.0042</value></Constant>', (-1.0, 1.0)),
    ("simm_spline", f'<SimmSpline name="function"><x>{KNOTS_X}</x><y>{KNOTS_Y}</y></SimmSpline>',
     None),
    ("natural_cubic_spline", f'<NaturalCubicSpline name="function"><x>{KNOTS_X}</x>'
     f'<y>{KNOTS_Y}</y></NaturalCubicSpline>', None),
    ("piecewise_linear", f'<PiecewiseLinearFunction name="function"><x>{KNOTS_X}</x>'
     f'<y>{KNOTS_Y}</y></PiecewiseLinearFunction>', None),
    ("gcv_degree1", f'<GCVSpline name="function"><half_order>1</half_order><x>{KNOTS_X}</x>'
     f'<y>{KNOTS_Y}</y></GCVSpline>', None),
    ("gcv_degree3", f'<GCVSpline name="function"><half_order>2</half_order><x>{KNOTS_X}</x>'
     f'<y>{KNOTS_Y}</y></GCVSpline>', None),
    ("gcv_degree5", f'<GCVSpline name="function"><half_order>3</half_order><x>{KNOTS_X}</x>'
     f'<y>{KNOTS_Y}</y></GCVSpline>', None),
    ("gcv_degree7", f'<GCVSpline name="function"><half_order>4</half_order><x>{KNOTS_X}</x>'
     f'<y>{KNOTS_Y}</y></GCVSpline>', None),
    ("multiplier_polynomial", '<MultiplierFunction name="function"><function>'
     '<PolynomialFunction name="function"><coefficients>0.00016 -0.00102 0.00182 2.6e-05 0'
     '</coefficients></PolynomialFunction></function><scale>1.0487</scale></MultiplierFunction>',
     (-0.2, 2.6)),
    ("multiplier_gcv", '<MultiplierFunction name="function"><function><GCVSpline '
     f'name="function"><half_order>3</half_order><x>{KNOTS_X}</x><y>{KNOTS_Y}</y></GCVSpline>'
     '</function><scale>-0.93</scale></MultiplierFunction>', None),
    ("multiplier_multiplier", '<MultiplierFunction name="function"><function>'
     '<MultiplierFunction name="function"><function><SimmSpline name="function">'
     f'<x>{KNOTS_X}</x><y>{KNOTS_Y}</y></SimmSpline></function><scale>1.2</scale>'
     '</MultiplierFunction></function><scale>0.5</scale></MultiplierFunction>', None),
]


def load(xml):
    with tempfile.NamedTemporaryFile("w", suffix=".xml", delete=False) as f:
        f.write('<?xml version="1.0" encoding="UTF-8" ?>\n<OpenSimDocument Version="40600">\n'
                f"{xml}\n</OpenSimDocument>\n")
        path = f.name
    obj = osim.OpenSimObject.makeObjectFromFile(path)
    os.unlink(path)
    return obj.getConcreteClassName(), osim.Function.safeDownCast(obj)


def evaluate(f, xs):
    d1, d2 = osim.StdVectorInt(), osim.StdVectorInt()
    d1.append(0)
    d2.append(0)
    d2.append(0)
    out = []
    for x in xs:
        v = osim.Vector(1, float(x))
        out.append([float(x), f.calcValue(v), f.calcDerivative(d1, v), f.calcDerivative(d2, v)])
    return out


def samples(lo, hi, n=29):
    # Evenly spaced, shifted off the knots by an irrational fraction of the step.
    step = (hi - lo) / (n - 1)
    return [lo + (i + 0.1234567) * step for i in range(n - 1)]


def model_functions(path):
    model = osim.Model(path)
    model.initSystem()
    out = []
    for jname in ("walker_knee_r", "patellofemoral_r", "walker_knee_l", "patellofemoral_l"):
        st = osim.CustomJoint.safeDownCast(model.getJointSet().get(jname)).getSpatialTransform()
        for i, axis in enumerate(("rotation1", "rotation2", "rotation3", "translation1",
                                  "translation2", "translation3")):
            f = st.getTransformAxis(i).get_function()
            out.append({"owner": jname, "axis": axis, "type": f.getConcreteClassName(),
                        "samples": evaluate(f, samples(-0.1, 2.3))})
    cs = model.getConstraintSet()
    for i in range(cs.getSize()):
        c = osim.CoordinateCouplerConstraint.safeDownCast(cs.get(i))
        f = c.getFunction()
        out.append({"owner": c.getName(), "axis": "coupled_coordinates_function",
                    "type": f.getConcreteClassName(), "samples": evaluate(f, samples(-0.1, 2.3))})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", help="the prepared rajagopal_walk.osim")
    ap.add_argument("--out", default=os.path.join(ROOT, "fixtures", "opensim", "rajagopal",
                                                  "opensim_functions.json"))
    a = ap.parse_args()
    kx = [float(v) for v in KNOTS_X.split()]
    cases = []
    for name, xml, span in CASES:
        kind, f = load(xml)
        lo, hi = span if span else (kx[0] - 0.3, kx[-1] + 0.3)
        cases.append({"name": name, "xml": xml, "opensim_type": kind,
                      "samples": evaluate(f, samples(lo, hi))})
        print(f"{name}: OpenSim reads it as {kind}")
    out = {"note": "x, f(x), f'(x), f''(x) computed by OpenSim " + osim.__version__ +
                   " (PyPI opensim) from each XML element; tools/opensim_functions.py",
           "columns": ["x", "value", "first_derivative", "second_derivative"],
           "cases": cases}
    if a.model:
        out["model"] = os.path.basename(a.model)
        out["model_functions"] = model_functions(a.model)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(out, f, indent=None, separators=(",", ":"))
        f.write("\n")
    print("wrote", a.out)


if __name__ == "__main__":
    main()
