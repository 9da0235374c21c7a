//! Fall and divergence detection.
//!
//! A fall (issue 7): the trunk pitch q_UB beyond ±60°, or the hip centre's height above the
//! ground below half of its standing height (the robot is sitting or lying). The height is
//! the hip centre's distance from the ground plane (`Ground::height_above`), so that on a
//! slope it is measured from the slope under the robot, not from y = 0: a downhill walk at
//! −2° has descended 0.28 m after 8 m, and an absolute y_UB would call that a fall. A numerical divergence: a
//! non-finite state or force, or a kinetic-energy runaway (reported by `biped-dyn`'s step),
//! or a joint rate beyond a limit no motor reaches (here 200 rad/s by default, ≈ 1900 rpm,
//! against the ≤ 10 rad/s of human gait).

use biped_contact::Ground;

use crate::error::SimError;

/// Why the robot counts as fallen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FallReason {
    /// |q_UB| exceeded the pitch limit (rad, the value found).
    TrunkPitch(f64),
    /// y_UB fell below the height limit (m, the value found).
    HipHeight(f64),
}

impl FallReason {
    /// A short description for outputs.
    pub fn describe(&self) -> String {
        match self {
            FallReason::TrunkPitch(p) => format!("trunk pitch {:.1} deg", p.to_degrees()),
            FallReason::HipHeight(y) => format!("hip height {y:.3} m"),
        }
    }
}

/// Thresholds of the fall test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FallCriteria {
    /// Largest |trunk pitch|, rad (default 60°).
    pub max_pitch_rad: f64,
    /// Lowest hip-centre height above the ground, m (default ½ standing hip height).
    pub min_hip_height_m: f64,
}

impl FallCriteria {
    /// The criteria for a robot whose standing hip height is `standing_hip_m`.
    pub fn for_standing_height(standing_hip_m: f64) -> Self {
        FallCriteria {
            max_pitch_rad: 60f64.to_radians(),
            min_hip_height_m: 0.5 * standing_hip_m,
        }
    }

    /// Checks both thresholds are finite and positive.
    pub fn validate(&self) -> Result<(), SimError> {
        for (field, v) in [
            ("fall.max_pitch_rad", self.max_pitch_rad),
            ("fall.min_hip_height_m", self.min_hip_height_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(SimError::BadSetting {
                    field: field.into(),
                    message: format!("must be a finite number > 0, got {v}"),
                });
            }
        }
        Ok(())
    }
}

/// `Some(reason)` if the configuration `q` (eq. 3.1 order) on `ground` counts as fallen.
#[inline]
pub fn detect_fall(c: &FallCriteria, q: &[f64; 9], ground: &Ground) -> Option<FallReason> {
    let height = ground.height_above([q[0], q[1]]);
    if q[2].abs() > c.max_pitch_rad {
        Some(FallReason::TrunkPitch(q[2]))
    } else if height < c.min_hip_height_m {
        Some(FallReason::HipHeight(height))
    } else {
        None
    }
}

/// Default largest joint rate before a state counts as diverged, rad/s.
pub const DEFAULT_MAX_JOINT_RATE_RADPS: f64 = 200.0;

/// Whether any of the six joint rates (q̇[3..9]) exceeds `limit` (or is not finite).
#[inline]
pub fn joint_rate_runaway(qd: &[f64; 9], limit: f64) -> bool {
    qd[3..].iter().any(|v| v.is_nan() || v.abs() > limit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fall_thresholds() {
        // Standing hip height 0.8 m → 0.4 m limit; pitch 60° = 1.0472 rad.
        let c = FallCriteria::for_standing_height(0.8);
        let flat = Ground::flat();
        let mut q = [0.0; 9];
        q[1] = 0.79;
        q[2] = 1.04;
        assert_eq!(detect_fall(&c, &q, &flat), None);
        q[2] = -1.05;
        assert!(matches!(
            detect_fall(&c, &q, &flat),
            Some(FallReason::TrunkPitch(_))
        ));
        q[2] = 0.0;
        q[1] = 0.39;
        assert!(matches!(
            detect_fall(&c, &q, &flat),
            Some(FallReason::HipHeight(_))
        ));
        // On a −2° slope, 8 m on, the ground is 8 tan 2° = 0.2794 m below y = 0: a hip at
        // y = 0.39 stands 0.39 + 0.2794 = 0.669 m above the ground along the vertical,
        // (0.39 + 0.2794) cos 2° = 0.6690 m from the plane — walking, not fallen; at
        // y = −0.2 it is (−0.2 + 0.2794) cos 2° = 0.0794 m from it — fallen.
        let down = Ground::new(0.0, (-2f64).to_radians()).expect("slope");
        q[0] = 8.0;
        assert_eq!(detect_fall(&c, &q, &down), None);
        q[1] = -0.2;
        match detect_fall(&c, &q, &down) {
            Some(FallReason::HipHeight(h)) => {
                let want = (-0.2 + 8.0 * 2f64.to_radians().tan()) * 2f64.to_radians().cos();
                assert!((h - want).abs() < 1e-12, "{h} vs {want}");
            }
            other => panic!("expected a hip-height fall, got {other:?}"),
        }
        let mut qd = [0.0; 9];
        qd[0] = 1e6; // trunk translation is not a joint rate
        assert!(!joint_rate_runaway(&qd, 200.0));
        qd[8] = f64::NAN;
        assert!(joint_rate_runaway(&qd, 200.0));
        assert!(
            FallCriteria {
                max_pitch_rad: 0.0,
                min_hip_height_m: 0.4
            }
            .validate()
            .is_err()
        );
    }
}
