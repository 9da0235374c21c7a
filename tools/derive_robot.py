#!/usr/bin/env python3
"""Derive the default robot's segment table (fixtures/robot.json) from OpenSim subject01.

Independent second route (plain xml.etree, no OpenSim, no Rust) to the numbers
`crates/sizing` builds with `HumanModel::from_osim` + `scale_body`:
  trunk = pelvis + torso (lumbar 0), COM from the hip centre, Izz by parallel axes;
  thigh = femur, knee hinge at the knee splines' tibia origin at -10 deg (a knot: x = -0.0031,
  y = -0.3966, x scale 1.14724); shank = tibia, length = ankle offset;
  foot = talus + calcn + toes about the ankle;
  then lengths x 1.28/1.8034, masses x 60/72.6, inertias x mass ratio x length ratio^2.
Usage: python3 tools/derive_robot.py [path/to/subject01.osim]
"""
import math
import os
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    ROOT, "..", "shared", "data", "subject01", "planar", "subject01.osim")
model = ET.parse(path).getroot().find("Model")
nums = lambda e: [float(v) for v in e.text.split()]
bodies = {b.get("name"): (nums(b.find("mass"))[0], nums(b.find("mass_center")), nums(b.find("inertia")))
          for b in model.find("BodySet/objects")}
frames = {}
for j in model.find("JointSet/objects"):
    for f in j.find("frames"):
        frames[(j.get("name"), f.get("name"))] = nums(f.find("translation"))
joint_parent = lambda j, fr: frames[(j, fr)]
hip = joint_parent("hip_r", "pelvis_offset")
back = joint_parent("back", "pelvis_offset")


def merge(parts):
    m = sum(p[0] for p in parts)
    cx = sum(p[0] * p[1][0] for p in parts) / m
    cy = sum(p[0] * p[1][1] for p in parts) / m
    i = sum(p[2] + p[0] * ((p[1][0] - cx) ** 2 + (p[1][1] - cy) ** 2) for p in parts)
    return m, (cx, cy), i


pm, pc, pi = bodies["pelvis"]
tm, tc, ti = bodies["torso"]
trunk = merge([(pm, (pc[0] - hip[0], pc[1] - hip[1]), pi[2]),
               (tm, (back[0] + tc[0] - hip[0], back[1] + tc[1] - hip[1]), ti[2])])
fm, fc, fi = bodies["femur_r"]
knee = (1.14724 * -0.0031, 1.14724 * -0.3966)  # knee_r splines at the -10 deg knot
thigh_len = math.hypot(*knee)
sm, sc, si = bodies["tibia_r"]
shank_len = -joint_parent("ankle_r", "tibia_r_offset")[1]
calcn_o = joint_parent("subtalar_r", "talus_r_offset")
toes_o = [calcn_o[k] + joint_parent("mtp_r", "calcn_r_offset")[k] for k in range(2)]
am, ac, ai = bodies["talus_r"]
cm, cc, ci = bodies["calcn_r"]
om, oc, oi = bodies["toes_r"]
foot = merge([(am, (ac[0], ac[1]), ai[2]),
              (cm, (calcn_o[0] + cc[0], calcn_o[1] + cc[1]), ci[2]),
              (om, (toes_o[0] + oc[0], toes_o[1] + oc[1]), oi[2])])
total = sum(b[0] for b in bodies.values())
l, k = 1.28 / 1.8034, 60.0 / total
print(f"human total mass {total:.4f} kg; scale l = {l:.6f}, k = {k:.6f}")
for name, (m, c, i), length in (("trunk", trunk, None), ("thigh", (fm, (fc[0], fc[1]), fi[2]), thigh_len),
                                ("shank", (sm, (sc[0], sc[1]), si[2]), shank_len), ("foot", foot, None)):
    ls = "" if length is None else f", length {length * l:.4f}"
    print(f"{name:6s} mass {m * k:.4f} kg, COM ({c[0] * l:.5f}, {c[1] * l:.5f}) m, Izz {i * k * l * l:.5f} kg m^2{ls}")
