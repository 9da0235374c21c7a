//! What the robot tracks: the six joint angles of the scaled human reference (report §4.2,
//! `biped-gait`'s [`ReferenceTrajectory`]) and, for the supported mode and the initial pose,
//! a trunk path (x_UB, y_UB, q_UB of eq. 3.1).
//!
//! The trunk path takes x and the pitch from the reference's pelvis, but **not** its height:
//! a human hip height on a robot of other proportions leaves the feet in the air or buried
//! (`../shared/reference/contact-control-pso.md` §5: 0.71 × `pelvis_ty` leaves them 4–7 cm
//! up). The height is instead the one at which the lowest of the four foot spheres just
//! touches flat ground at y = 0, for the reference pitch and joint angles at that instant:
//!
//! y_touch(t) = R − min_s y_s(t; x = y = 0), s ∈ {right heel, right toe, left heel, left toe},
//!
//! sampled on one stride and interpolated by a C² periodic spline (the stride is periodic),
//! minus an optional sink (m) that presses the feet into the ground.

use biped_dyn::{Body, Data, Model, kinematics, point_position};
use biped_gait::{JointState, PeriodicSpline, ReferenceTrajectory};

use crate::error::SimError;

/// Default number of samples of y_touch per stride.
pub const TOUCH_SAMPLES: usize = 400;

/// The joint reference plus the trunk path.
#[derive(Debug, Clone)]
pub struct Target {
    reference: ReferenceTrajectory,
    touch: PeriodicSpline,
    sink_m: f64,
    stretch: f64,
}

/// Lowest foot-sphere centre height (m) with the hip at the origin, for trunk pitch `pitch`
/// and joint angles `joints` (report order).
pub fn lowest_sphere_centre(model: &Model, data: &mut Data, pitch: f64, joints: &[f64; 6]) -> f64 {
    let mut q = [0.0; 9];
    q[2] = pitch;
    q[3..].copy_from_slice(joints);
    kinematics(model, data, &q, &[0.0; 9]);
    let mut low = f64::INFINITY;
    for body in [Body::RightFoot, Body::LeftFoot] {
        for p in [model.heel_m, model.toe_m] {
            low = low.min(point_position(model, data, body, p)[1]);
        }
    }
    low
}

impl Target {
    /// Builds the target from a reference (which must carry a pelvis path) for `model`,
    /// sinking the feet `sink_m` (≥ 0, m) into the ground.
    pub fn new(
        model: &Model,
        reference: ReferenceTrajectory,
        sink_m: f64,
    ) -> Result<Self, SimError> {
        if !(sink_m.is_finite() && (0.0..0.05).contains(&sink_m)) {
            return Err(SimError::BadSetting {
                field: "support.sink_m".into(),
                message: format!("must be in [0, 0.05) m, got {sink_m}"),
            });
        }
        if !reference.has_pelvis() {
            return Err(SimError::NoPelvisPath);
        }
        let period = reference.stride_time_s();
        let mut data = Data::new(model);
        let mut nodes = Vec::with_capacity(TOUCH_SAMPLES);
        for i in 0..TOUCH_SAMPLES {
            let t = period * i as f64 / TOUCH_SAMPLES as f64;
            let (qj, _, _) = reference.eval(t);
            let pitch = reference
                .pelvis(t)
                .map(|p| p.0[2])
                .ok_or(SimError::NoPelvisPath)?;
            let low = lowest_sphere_centre(model, &mut data, pitch, &qj);
            nodes.push(model.sphere_radius_m - low);
        }
        let touch = PeriodicSpline::new(&nodes)?;
        Ok(Target {
            reference,
            touch,
            sink_m,
            stretch: 1.0,
        })
    }

    /// The same target played `factor` (≥ 1) times slower: q(t/factor), q̇/factor,
    /// q̈/factor² (a slow reference for tests and checks).
    pub fn slowed(mut self, factor: f64) -> Result<Self, SimError> {
        if !(factor.is_finite() && factor >= 1.0) {
            return Err(SimError::BadSetting {
                field: "target.slowdown".into(),
                message: format!("must be a finite number >= 1, got {factor}"),
            });
        }
        self.stretch = factor;
        Ok(self)
    }

    /// The underlying joint reference.
    pub fn reference(&self) -> &ReferenceTrajectory {
        &self.reference
    }

    /// q, q̇, q̈ of the six joints at `t`.
    #[inline]
    pub fn joints(&self, t: f64) -> JointState {
        if self.stretch == 1.0 {
            return self.reference.eval(t);
        }
        let k = 1.0 / self.stretch;
        let (q, qd, qdd) = self.reference.eval(t * k);
        (q, qd.map(|v| v * k), qdd.map(|v| v * k * k))
    }

    /// Trunk path (x_UB, y_UB, q_UB) and its rate at `t`: x and pitch of the reference's
    /// pelvis, y the touch height minus the sink.
    #[inline]
    pub fn trunk(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let k = 1.0 / self.stretch;
        let t = t * k;
        let inv = 1.0 / self.reference.stride_time_s();
        let [y, yd, _] = self.touch.eval(t * inv);
        let (p, pd, _) = self
            .reference
            .pelvis(t)
            .unwrap_or(([0.0; 3], [0.0; 3], [0.0; 3]));
        (
            [p[0], y - self.sink_m, p[2]],
            [pd[0] * k, yd * inv * k, pd[2] * k],
        )
    }

    /// The sink of the feet into the ground, m.
    pub fn sink_m(&self) -> f64 {
        self.sink_m
    }

    /// The full state (q, q̇) of eq. 3.1 on the reference at `t`.
    pub fn state(&self, t: f64) -> ([f64; 9], [f64; 9]) {
        let (qj, qdj, _) = self.joints(t);
        let (b, bd) = self.trunk(t);
        let mut q = [0.0; 9];
        let mut qd = [0.0; 9];
        q[..3].copy_from_slice(&b);
        qd[..3].copy_from_slice(&bd);
        q[3..].copy_from_slice(&qj);
        qd[3..].copy_from_slice(&qdj);
        (q, qd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use biped_contact::{ContactData, ContactModel, ContactParams, Ground, contact_forces};

    /// Deepest penetration of the four spheres at (q, 0), from `biped-contact` (an
    /// independent evaluation of the sphere depths).
    fn deepest(model: &Model, data: &mut Data, cm: &ContactModel, q: &[f64; 9]) -> f64 {
        kinematics(model, data, q, &[0.0; 9]);
        let mut out = ContactData::default();
        let mut qf = [0.0; 9];
        contact_forces(cm, model, data, &mut out, &mut qf);
        out.spheres
            .iter()
            .map(|s| s.depth_m)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    #[test]
    fn trunk_path_keeps_the_lowest_sphere_touching_the_ground() {
        let robot = biped_model::Robot::default_robot().expect("robot");
        let model = Model::new(&robot).expect("model");
        let reference = ReferenceTrajectory::default_robot().expect("reference");
        let period = reference.stride_time_s();
        let target = Target::new(&model, reference, 0.0).expect("target");
        let cm = ContactModel::new(&model, ContactParams::scone_h0918m(), Ground::flat())
            .expect("contact");
        let mut data = Data::new(&model);
        // At the spline's nodes the deepest sphere is exactly at the ground (depth 0); in
        // between, the spline through a min() of four curves may miss by a little: bound
        // 0.5 mm from a run (measured below 0.1 mm).
        let mut worst_between: f64 = 0.0;
        for i in 0..TOUCH_SAMPLES {
            for frac in [0.0, 0.5] {
                let t = period * (i as f64 + frac) / TOUCH_SAMPLES as f64;
                let (q, _) = target.state(t);
                let d = deepest(&model, &mut data, &cm, &q);
                if frac == 0.0 {
                    approx::assert_abs_diff_eq!(d, 0.0, epsilon = 1e-9);
                } else {
                    worst_between = worst_between.max(d.abs());
                }
            }
        }
        eprintln!("touch spline between nodes: {worst_between:.2e} m");
        assert!(worst_between < 5e-4, "between nodes: {worst_between} m");
        // A sink presses the feet in by exactly that much at the nodes.
        let reference = ReferenceTrajectory::default_robot().expect("reference");
        let sunk = Target::new(&model, reference, 0.002).expect("sunk");
        let (q, _) = sunk.state(0.0);
        approx::assert_abs_diff_eq!(deepest(&model, &mut data, &cm, &q), 0.002, epsilon = 1e-9);
        assert!(
            Target::new(
                &model,
                ReferenceTrajectory::default_robot().expect("r"),
                -1.0
            )
            .is_err()
        );
    }
}
