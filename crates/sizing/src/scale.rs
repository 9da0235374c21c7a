//! Geometric scaling of a body description (report §1.3: the robot as a scaled human):
//! lengths × l = H_new / H_old, masses × k = m_new / m_old, inertias (sagittal and 3-D) × k·l²
//! (same shape, same density distribution). `fixtures/robot.json` is subject01 scaled by
//! l = 1.28 / 1.8034, k = 60 / 72.6 (checked in `tests/osim.rs`).

use biped_model::{ContactGeometry, Robot, Segment, Segments};

use crate::error::SizingError;

/// The same body at another size: lengths × `height_m / robot.height_m`, masses ×
/// `mass_kg / robot.total_mass_kg`, inertias × mass ratio × length ratio² (geometric
/// similarity; how `fixtures/robot.json` was derived from subject01).
pub fn scale_body(robot: &Robot, height_m: f64, mass_kg: f64) -> Result<Robot, SizingError> {
    if !(height_m > 0.0 && mass_kg > 0.0 && height_m.is_finite() && mass_kg.is_finite()) {
        return Err(SizingError::invalid(
            "scale_body",
            format!("height {height_m} m and mass {mass_kg} kg must be finite and > 0"),
        ));
    }
    let l = height_m / robot.height_m;
    let k = mass_kg / robot.total_mass_kg;
    let seg = |s: &Segment| Segment {
        mass_kg: s.mass_kg * k,
        com_m: [s.com_m[0] * l, s.com_m[1] * l],
        inertia_kgm2: s.inertia_kgm2 * k * l * l,
        length_m: s.length_m.map(|v| v * l),
        inertia_3d_kgm2: s.inertia_3d_kgm2.map(|i| i.map(|v| v * k * l * l)),
    };
    let mut out = robot.clone();
    let s = &robot.segments;
    out.segments = Segments {
        trunk: seg(&s.trunk),
        thigh: seg(&s.thigh),
        shank: seg(&s.shank),
        foot: seg(&s.foot),
    };
    out.height_m = height_m;
    out.total_mass_kg = mass_kg;
    out.hip_half_width_m *= l;
    let c = &robot.contact;
    out.contact = ContactGeometry {
        radius_m: c.radius_m * l,
        heel_m: [c.heel_m[0] * l, c.heel_m[1] * l],
        toe_m: [c.toe_m[0] * l, c.toe_m[1] * l],
    };
    for j in &mut out.leg_chain.joints {
        j.a *= l;
        j.d *= l;
    }
    out.validate()?;
    Ok(out)
}
