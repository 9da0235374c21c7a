//! The joint PD law of report eq. 4.1, τ_j = K_P,j e_j(t) + K_D,j ė_j(t), j = 1…6 (right hip,
//! knee, ankle, left hip, knee, ankle), with e_j = q_j,ref − q_j, each torque clipped to the
//! motor limit (default the report's 100 N·m motor, §1.3).
//!
//! ė comes either from a backward finite difference of the error, as the report does
//! (ė_k = (e_k − e_{k−1})/h), or from the measured joint velocity (ė = q̇_ref − q̇).
//! With explicit Euler the finite difference is the velocity one step late, which halves the
//! step at which the loop becomes unstable (dt < I/K_D instead of 2I/K_D; see
//! `../shared/reference/contact-control-pso.md` §2).
//!
//! The twelve gains are one vector in Table 4.1's order: six K_P then six K_D.

use crate::error::SimError;

/// Number of tracked joints (report eq. 4.1, errata 5).
pub const NJOINT: usize = 6;
/// Number of gains: six K_P then six K_D (report Table 4.1, D = 12).
pub const NGAIN: usize = 2 * NJOINT;
/// Names of the tracked joints in the report's order.
pub const JOINT_NAMES: [&str; NJOINT] =
    ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"];
/// Default torque limit of every joint, N·m (the report's 100 N·m motor, §1.3).
pub const DEFAULT_TORQUE_LIMIT_NM: f64 = biped_model::REPORT_TORQUE_LIMIT_NM;
/// Gain bounds of the swarm, report §4.1: every gain in [0, 120].
pub const GAIN_BOUNDS: (f64, f64) = (0.0, 120.0);

/// How the controller obtains ė.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Derivative {
    /// Backward difference of the error, (e_k − e_{k−1})/h: the report's choice (§4.1).
    FiniteDifference,
    /// From the measured joint velocity: ė = q̇_ref − q̇.
    Measured,
}

impl Derivative {
    /// Short name for outputs (`finite-difference`, `measured`).
    pub fn name(self) -> &'static str {
        match self {
            Derivative::FiniteDifference => "finite-difference",
            Derivative::Measured => "measured",
        }
    }
}

/// The twelve PD gains: K_P (N·m/rad) and K_D (N·m·s/rad) of the six joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Proportional gains, report order.
    pub kp: [f64; NJOINT],
    /// Derivative gains, report order.
    pub kd: [f64; NJOINT],
}

impl Gains {
    /// The same K_P and K_D on every joint.
    pub fn uniform(kp: f64, kd: f64) -> Self {
        Gains {
            kp: [kp; NJOINT],
            kd: [kd; NJOINT],
        }
    }

    /// From a 12-vector (six K_P then six K_D, Table 4.1); errors on a wrong length or a
    /// negative or non-finite gain.
    pub fn from_slice(x: &[f64]) -> Result<Self, SimError> {
        if x.len() != NGAIN {
            return Err(SimError::WrongLength {
                what: "gains (6 K_P then 6 K_D)",
                got: x.len(),
                expected: NGAIN,
            });
        }
        if let Some(i) = x.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(SimError::BadSetting {
                field: format!("gains[{i}]"),
                message: format!("must be a finite number >= 0, got {}", x[i]),
            });
        }
        let mut g = Gains::uniform(0.0, 0.0);
        g.kp.copy_from_slice(&x[..NJOINT]);
        g.kd.copy_from_slice(&x[NJOINT..]);
        Ok(g)
    }

    /// As a 12-vector (six K_P then six K_D).
    pub fn to_array(&self) -> [f64; NGAIN] {
        let mut out = [0.0; NGAIN];
        out[..NJOINT].copy_from_slice(&self.kp);
        out[NJOINT..].copy_from_slice(&self.kd);
        out
    }
}

/// Controller settings besides the gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdConfig {
    /// Source of ė.
    pub derivative: Derivative,
    /// Symmetric torque limit per joint, N·m (> 0).
    pub torque_limit_nm: [f64; NJOINT],
}

impl Default for PdConfig {
    /// The report's controller: finite-difference derivative, 100 N·m on every joint.
    fn default() -> Self {
        PdConfig {
            derivative: Derivative::FiniteDifference,
            torque_limit_nm: [DEFAULT_TORQUE_LIMIT_NM; NJOINT],
        }
    }
}

impl PdConfig {
    /// Checks the torque limits (finite, > 0).
    pub fn validate(&self) -> Result<(), SimError> {
        validate_torque_limits(&self.torque_limit_nm)
    }
}

/// Checks six torque limits (finite, > 0 N·m), naming the joint of a bad one.
pub(crate) fn validate_torque_limits(limits: &[f64; NJOINT]) -> Result<(), SimError> {
    for (i, l) in limits.iter().enumerate() {
        if !(l.is_finite() && *l > 0.0) {
            return Err(SimError::BadSetting {
                field: format!("torque_limit_nm[{i}] ({})", JOINT_NAMES[i]),
                message: format!("must be a finite number > 0 N·m, got {l}"),
            });
        }
    }
    Ok(())
}

/// Tracking error e = q_ref − q of the six joints; `q` is the full 9-vector (eq. 3.1).
#[inline]
pub fn tracking_error(q_ref: &[f64; NJOINT], q: &[f64; 9]) -> [f64; NJOINT] {
    let mut e = [0.0; NJOINT];
    for j in 0..NJOINT {
        e[j] = q_ref[j] - q[3 + j];
    }
    e
}

/// ė by the backward difference (e − e_prev)/h (the report's).
#[inline]
pub fn error_rate_finite_difference(
    e: &[f64; NJOINT],
    e_prev: &[f64; NJOINT],
    h: f64,
) -> [f64; NJOINT] {
    let mut ed = [0.0; NJOINT];
    for j in 0..NJOINT {
        ed[j] = (e[j] - e_prev[j]) / h;
    }
    ed
}

/// ė = q̇_ref − q̇ from the measured velocity (`qd` the full 9-vector).
#[inline]
pub fn error_rate_measured(qd_ref: &[f64; NJOINT], qd: &[f64; 9]) -> [f64; NJOINT] {
    tracking_error(qd_ref, qd)
}

/// PD torques of eq. 4.1, each clipped to ±limit. Returns the torques and how many were
/// clipped.
#[inline]
pub fn pd_torque(
    gains: &Gains,
    e: &[f64; NJOINT],
    ed: &[f64; NJOINT],
    limit_nm: &[f64; NJOINT],
) -> ([f64; NJOINT], usize) {
    let mut tau = [0.0; NJOINT];
    let mut clipped = 0;
    for j in 0..NJOINT {
        let raw = gains.kp[j] * e[j] + gains.kd[j] * ed[j];
        let l = limit_nm[j];
        if raw.abs() > l {
            clipped += 1;
        }
        tau[j] = raw.clamp(-l, l);
    }
    (tau, clipped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn pd_law_on_a_hand_computed_case() {
        // Hand computation of eq. 4.1: hip_r: 50·0.1 + 2·(−0.5) = 4; knee_r: 80·(−0.2) +
        // 10·1 = −6; ankle_r: 120·1 + 120·1 = 240 → clipped to 100; the rest zero error.
        let mut g = Gains::uniform(0.0, 0.0);
        g.kp[..3].copy_from_slice(&[50.0, 80.0, 120.0]);
        g.kd[..3].copy_from_slice(&[2.0, 10.0, 120.0]);
        let e = [0.1, -0.2, 1.0, 0.0, 0.0, 0.0];
        let ed = [-0.5, 1.0, 1.0, 0.0, 0.0, 0.0];
        let (tau, clipped) = pd_torque(&g, &e, &ed, &[100.0; 6]);
        assert_relative_eq!(tau[0], 4.0, epsilon = 1e-12);
        assert_relative_eq!(tau[1], -6.0, epsilon = 1e-12);
        assert_relative_eq!(tau[2], 100.0);
        assert_eq!(clipped, 1);
        let (tau, _) = pd_torque(&g, &e.map(|x| -x), &ed.map(|x| -x), &[100.0; 6]);
        assert_relative_eq!(tau[2], -100.0);
    }

    #[test]
    fn error_and_its_two_derivatives() {
        // e = q_ref − q on coordinates 3..9; finite difference (0.3 − 0.1)/1e-4 = 2000.
        let mut q = [0.0; 9];
        q[3] = 0.2;
        q[8] = -0.1;
        let e = tracking_error(&[0.5, 0.0, 0.0, 0.0, 0.0, 0.0], &q);
        assert_relative_eq!(e[0], 0.3, epsilon = 1e-15);
        assert_relative_eq!(e[5], 0.1, epsilon = 1e-15);
        let ed = error_rate_finite_difference(&[0.3; 6], &[0.1; 6], 1e-4);
        assert_relative_eq!(ed[2], 2000.0, epsilon = 1e-9);
        let mut qd = [0.0; 9];
        qd[4] = 1.5;
        let ed = error_rate_measured(&[0.0, 2.0, 0.0, 0.0, 0.0, 0.0], &qd);
        assert_relative_eq!(ed[1], 0.5, epsilon = 1e-15);
    }

    #[test]
    fn gains_vector_order_is_kp_then_kd() {
        let x: Vec<f64> = (0..12).map(f64::from).collect();
        let g = Gains::from_slice(&x).expect("valid");
        assert_eq!(g.kp, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(g.kd, [6.0, 7.0, 8.0, 9.0, 10.0, 11.0]);
        assert_eq!(g.to_array().to_vec(), x);
        assert!(matches!(
            Gains::from_slice(&x[..11]),
            Err(SimError::WrongLength { got: 11, .. })
        ));
        let mut bad = x.clone();
        bad[4] = -1.0;
        assert!(matches!(
            Gains::from_slice(&bad),
            Err(SimError::BadSetting { .. })
        ));
        let mut cfg = PdConfig::default();
        cfg.torque_limit_nm[2] = 0.0;
        assert!(cfg.validate().is_err());
    }
}
