//! A static standing pose for contact tests and the drop-and-stand scenario: feet flat on
//! flat ground with the spheres just touching, knees and hips straight, the body leaning
//! about the ankles by φ so that the whole-body COM lies above the middle of the heel and
//! toe spheres (the centre of the support). Found by bisection on φ using `biped-dyn`'s
//! kinematics (report §3.3, eq. 3.5).
//!
//! Why lean: the default robot's trunk COM is 3.3 cm behind the hip, so the upright pose has
//! its COM 9 mm in front of the heel spheres — a statically admissible but fragile stance.

use biped_dyn::{Data, Model, NQ, center_of_mass, kinematics};

/// The pose with lean φ (rad, positive = forward): ankles dorsiflexed by φ, trunk pitch −φ,
/// hips and knees zero, feet flat with the spheres touching ground at `ground_m`, ankles
/// at x = 0.
pub fn leaning_pose(model: &Model, lean_rad: f64, ground_m: f64) -> [f64; NQ] {
    let leg = -model.joint_offset_m[1][1] - model.joint_offset_m[2][1];
    let ankle_y = ground_m + model.sphere_radius_m - model.heel_m[1].min(model.toe_m[1]);
    let mut q = [0.0; NQ];
    q[0] = leg * lean_rad.sin();
    q[1] = ankle_y + leg * lean_rad.cos();
    q[2] = -lean_rad;
    q[5] = lean_rad;
    q[8] = lean_rad;
    q
}

/// The lean φ (rad) that puts the whole-body COM above the midpoint of the heel and toe
/// sphere centres, and the pose (see [`leaning_pose`]). Bisection on [−0.5, 0.5] rad.
pub fn balanced_stance(model: &Model, data: &mut Data, ground_m: f64) -> (f64, [f64; NQ]) {
    let target = 0.5 * (model.heel_m[0] + model.toe_m[0]);
    let offset = |phi: f64, data: &mut Data| {
        let q = leaning_pose(model, phi, ground_m);
        kinematics(model, data, &q, &[0.0; NQ]);
        center_of_mass(model, data)[0] - data.joint_pos_m[2][0] - target
    };
    let (mut lo, mut hi) = (-0.5, 0.5);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if offset(mid, data) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let phi = 0.5 * (lo + hi);
    (phi, leaning_pose(model, phi, ground_m))
}
