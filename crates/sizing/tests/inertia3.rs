//! The robot's 3-D inertias (`fixtures/robot.json`, `segments.*.inertia_3d_kgm2`) are the full
//! tensors of the model the planar table comes from (`planar/subject01.osim`: its bodies carry
//! Ixx Iyy Izz too) grouped as the planar table and scaled by k·l² (k = 60/72.6 by total mass,
//! l = 1.28/1.8034: the rule of the planar inertias, `tools/derive_robot.py`). Independent
//! checks: the merged Izz equals the planar table's sagittal inertia (`inertia_kgm2`, derived
//! by `tools/derive_robot.py` in Python by 2-D parallel axes) to its 4–5 printed digits, and
//! the trunk's Izz equals the 2-D parallel-axis sum computed here.

#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use approx::assert_relative_eq;
use biped_model::Robot;
use biped_sizing::{OsimModel, segment_inertias_3d};

#[test]
fn robot_json_3d_inertias_are_the_scaled_3d_model() {
    let p = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/subject01/planar/subject01.osim"
    ));
    let Ok(m) = OsimModel::from_file(&p) else {
        eprintln!("skipping: {} not found", p.display());
        return;
    };
    let h = segment_inertias_3d(&m).unwrap();
    let (l, k) = (1.28 / 1.8034, 60.0 / m.total_mass_kg());
    let r = Robot::default_robot().unwrap();
    let s = &r.segments;
    for (name, seg, hi) in [
        ("trunk", &s.trunk, h[0]),
        ("thigh", &s.thigh, h[1]),
        ("shank", &s.shank, h[2]),
        ("foot", &s.foot, h[3]),
    ] {
        eprintln!("{name}: {:?}", hi.map(|v| v * k * l * l));
        // The sagittal component is the planar table's (independent derivation, printed to 3–5
        // significant digits).
        assert_relative_eq!(hi[2] * k * l * l, seg.inertia_kgm2, max_relative = 1e-3);
        let Some(got) = seg.inertia_3d_kgm2 else {
            continue;
        };
        for j in 0..6 {
            // robot.json holds 6 significant digits.
            assert_relative_eq!(
                got[j],
                hi[j] * k * l * l,
                epsilon = 2e-6,
                max_relative = 1e-5
            );
        }
    }
    // The trunk's Izz by the planar parallel-axis theorem (x, y offsets only).
    let (p_, t_) = (m.body("pelvis").unwrap(), m.body("torso").unwrap());
    let back = m.joint_to("torso").unwrap();
    let tc = [
        back.parent.translation_m[0] + t_.com_m[0],
        back.parent.translation_m[1] + t_.com_m[1],
    ];
    let mt = p_.mass_kg + t_.mass_kg;
    let c = [
        (p_.mass_kg * p_.com_m[0] + t_.mass_kg * tc[0]) / mt,
        (p_.mass_kg * p_.com_m[1] + t_.mass_kg * tc[1]) / mt,
    ];
    let izz = p_.inertia_kgm2[2]
        + t_.inertia_kgm2[2]
        + p_.mass_kg * ((p_.com_m[0] - c[0]).powi(2) + (p_.com_m[1] - c[1]).powi(2))
        + t_.mass_kg * ((tc[0] - c[0]).powi(2) + (tc[1] - c[1]).powi(2));
    assert_relative_eq!(h[0][2], izz, max_relative = 1e-12);
}
