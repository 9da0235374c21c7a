#!/usr/bin/env python3
"""Writes issue 22's user-robot variants of the default robot (fixtures/robot.json) into
fixtures/robots/: the trunk's mass ±15 % and the shanks' length ±5 %, committed *before* any
tuning on them (docs/walking.md, "Your own robot: four variants").

- trunk mass × f: `mass_kg` and both inertias × f (the same shape, denser), the COM unchanged,
  `total_mass_kg` the new segment sum (both legs counted twice).
- shank length × r: as `biped_scenario::sweep::set_length` does it — `length_m`, the COM × r,
  the inertias × r² (the mass unchanged), `height_m` + Δl, and the leg chain's
  `ankle_abduction` row's `a` = −l (the chain's length unit is metres).

Usage: python3 tools/make_robot_variants.py  (from the repository root; stdlib only)
"""

import copy
import json
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def segment_sum(r):
    s = r["segments"]
    return s["trunk"]["mass_kg"] + 2 * (s["thigh"]["mass_kg"] + s["shank"]["mass_kg"] + s["foot"]["mass_kg"])


def trunk_mass(base, f):
    r = copy.deepcopy(base)
    t = r["segments"]["trunk"]
    t["mass_kg"] = round(t["mass_kg"] * f, 6)
    t["inertia_kgm2"] = round(t["inertia_kgm2"] * f, 8)
    t["inertia_3d_kgm2"] = [round(x * f, 8) for x in t["inertia_3d_kgm2"]]
    r["total_mass_kg"] = round(segment_sum(r), 6)
    return r


def shank_length(base, ratio):
    r = copy.deepcopy(base)
    s = r["segments"]["shank"]
    old = s["length_m"]
    new = round(old * ratio, 6)
    k = new / old
    s["length_m"] = new
    s["com_m"] = [round(c * k, 8) for c in s["com_m"]]
    s["inertia_kgm2"] = round(s["inertia_kgm2"] * k * k, 8)
    s["inertia_3d_kgm2"] = [round(x * k * k, 10) for x in s["inertia_3d_kgm2"]]
    r["height_m"] = round(r["height_m"] + new - old, 6)
    assert r["leg_chain"]["length_unit"] == "m"
    (j,) = [j for j in r["leg_chain"]["joints"] if j["name"] == "ankle_abduction"]
    j["a"] = -new
    return r


def main():
    with open(os.path.join(ROOT, "fixtures", "robot.json")) as f:
        base = json.load(f)
    out = os.path.join(ROOT, "fixtures", "robots")
    os.makedirs(out, exist_ok=True)
    for name, make, what in [
        ("trunk_plus15", lambda: trunk_mass(base, 1.15), "trunk mass +15 %"),
        ("trunk_minus15", lambda: trunk_mass(base, 0.85), "trunk mass -15 %"),
        ("shank_plus5", lambda: shank_length(base, 1.05), "shank length +5 %"),
        ("shank_minus5", lambda: shank_length(base, 0.95), "shank length -5 %"),
    ]:
        r = make()
        r["name"] = f"biped-default-{name.replace('_', '-')}"
        r["note"] = f"The default robot with its {what} (tools/make_robot_variants.py; issue 22's user-robot variants). " + base["note"]
        with open(os.path.join(out, name + ".json"), "w") as f:
            json.dump(r, f, indent=1, ensure_ascii=False)
            f.write("\n")
        print(name, r["total_mass_kg"], r["height_m"])


if __name__ == "__main__":
    main()
