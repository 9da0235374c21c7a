//! Planar forward kinematics of one leg for event detection (report §3.2 conventions):
//! with the trunk pitch θ_p, thigh angle θ_t = θ_p + q_h, shank θ_s = θ_t + q_k, foot
//! θ_f = θ_s + q_a (counter-clockwise positive, zero = hanging straight down), the ankle
//! relative to the hip is r_a = L_t (sin θ_t, −cos θ_t) + L_s (sin θ_s, −cos θ_s) and a
//! point p of the foot frame is r_a + R(θ_f) p. The same equations hold for OpenSim's
//! `pelvis_tilt`, `hip_flexion`, `knee_angle`, `ankle_angle` (identical signs).

use biped_model::Robot;

/// Thigh and shank lengths (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegLengths {
    /// Hip to knee (m).
    pub thigh_m: f64,
    /// Knee to ankle (m).
    pub shank_m: f64,
}

impl LegLengths {
    /// The robot's leg.
    pub fn from_robot(robot: &Robot) -> Self {
        LegLengths {
            thigh_m: robot.thigh_length_m(),
            shank_m: robot.shank_length_m(),
        }
    }

    /// OpenSim subject01 (`planar/subject01.osim`): femur 0.455 m (knee translation spline
    /// −0.3966 m × scale 1.14724 at 0 rad), tibia 0.42507 m (ankle in the tibia frame).
    pub fn subject01() -> Self {
        LegLengths {
            thigh_m: 0.3966 * 1.14724,
            shank_m: 0.425065,
        }
    }

    /// Ankle position relative to the hip centre, world frame (m).
    pub fn ankle_from_hip(&self, pitch: f64, hip: f64, knee: f64) -> [f64; 2] {
        let t = pitch + hip;
        let s = t + knee;
        [
            self.thigh_m * t.sin() + self.shank_m * s.sin(),
            -self.thigh_m * t.cos() - self.shank_m * s.cos(),
        ]
    }

    /// A point `p` (foot frame, from the ankle) relative to the hip centre, world frame (m).
    pub fn foot_point_from_hip(
        &self,
        pitch: f64,
        [hip, knee, ankle]: [f64; 3],
        p: [f64; 2],
    ) -> [f64; 2] {
        let a = self.ankle_from_hip(pitch, hip, knee);
        let f = pitch + hip + knee + ankle;
        let (s, c) = f.sin_cos();
        [a[0] + c * p[0] - s * p[1], a[1] + s * p[0] + c * p[1]]
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn straight_leg_hangs_down_and_flexion_moves_forward() {
        let l = LegLengths {
            thigh_m: 0.4,
            shank_m: 0.3,
        };
        let a = l.ankle_from_hip(0.0, 0.0, 0.0);
        assert_relative_eq!(a[0], 0.0);
        assert_relative_eq!(a[1], -0.7);
        // Hip flexion +90°: the straight leg points forward (+x).
        let a = l.ankle_from_hip(0.0, std::f64::consts::FRAC_PI_2, 0.0);
        assert_relative_eq!(a[0], 0.7, epsilon = 1e-12);
        // Knee −90° (flexion) with the thigh vertical: the ankle goes backward.
        let a = l.ankle_from_hip(0.0, 0.0, -std::f64::consts::FRAC_PI_2);
        assert_relative_eq!(a[0], -0.3, epsilon = 1e-12);
        assert_relative_eq!(a[1], -0.4, epsilon = 1e-12);
        // Dorsiflexion raises a toe point (foot frame x forward).
        let toe = l.foot_point_from_hip(0.0, [0.0, 0.0, 0.2], [0.1, 0.0]);
        assert!(toe[1] > -0.7);
    }
}
