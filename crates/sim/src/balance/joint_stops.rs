//! The plant's joint stops (issue 23): each leg joint limited to the robot's range
//! (`leg_chain`'s `hip_flexion`, `knee`, `ankle_flexion`, the ranges the exported MJCF and
//! URDF carry, `biped_dyn::leg_joint_limits`) by a one-sided spring–damper acting only beyond
//! the range: τ = −k (q − q_max) − c q̇ above it, −k (q − q_min) − c q̇ below it, 0 within.
//! k = [`STOP_STIFFNESS_NM_PER_RAD`], c = [`STOP_DAMPING_NMS_PER_RAD`]: for a leg segment's
//! ≈ 0.3 kg·m² about its joint a natural frequency of ≈ 580 rad/s and a damping ratio of
//! ≈ 0.9, close to MuJoCo's limit constraint the MJCF sets (`solreflimit` 0.002 s, 1) and
//! stable at our 0.1 ms step (ω h ≈ 0.06). A stop is the robot's mechanics, not the
//! controller's: its torque is not a motor's and is not counted in the motor check.

use crate::pd::NJOINT;

/// Stiffness of a joint stop, N·m/rad.
pub const STOP_STIFFNESS_NM_PER_RAD: f64 = 1.0e5;
/// Damping of a joint stop, N·m·s/rad.
pub const STOP_DAMPING_NMS_PER_RAD: f64 = 300.0;

/// The stops' torques at joint angles `q` and rates `qd` for `ranges` (min, max), N·m.
pub fn stop_torques(
    ranges: &[(f64, f64); NJOINT],
    q: &[f64; NJOINT],
    qd: &[f64; NJOINT],
) -> [f64; NJOINT] {
    let mut tau = [0.0; NJOINT];
    for j in 0..NJOINT {
        let (lo, hi) = ranges[j];
        let over = if q[j] > hi {
            q[j] - hi
        } else if q[j] < lo {
            q[j] - lo
        } else {
            continue;
        };
        tau[j] = -STOP_STIFFNESS_NM_PER_RAD * over - STOP_DAMPING_NMS_PER_RAD * qd[j];
    }
    tau
}

/// Both legs' ranges of a robot (hip, knee, ankle right, then left).
pub fn leg_ranges(robot: &biped_model::Robot) -> [(f64, f64); NJOINT] {
    let [h, k, a] = biped_dyn::leg_joint_limits(robot);
    [h, k, a, h, k, a]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stop_acts_only_beyond_its_range_as_a_spring_damper() {
        let r = [(-1.0, 1.0); NJOINT];
        let q = [0.5, 1.01, -1.02, 1.0, -1.0, 0.0];
        let qd = [3.0, 2.0, -1.0, 5.0, -5.0, 0.0];
        let t = stop_torques(&r, &q, &qd);
        // Within the range (and at its edge): nothing.
        assert_eq!([t[0], t[3], t[4], t[5]], [0.0; 4]);
        // Closed form beyond: −k·0.01 − c·2 and −k·(−0.02) − c·(−1).
        approx::assert_relative_eq!(t[1], -1.0e5 * 0.01 - 300.0 * 2.0, max_relative = 1e-9);
        approx::assert_relative_eq!(t[2], 1.0e5 * 0.02 + 300.0, max_relative = 1e-9);
    }
}
