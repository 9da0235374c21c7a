//! The balanced walk's parameters: the vector the swarm tunes ([`BalanceParams`]: twelve
//! joint gains, six balance parameters and twelve coefficients reshaping the human
//! reference, module [`crate::balance::shape`]) and the fixed settings ([`BalanceSettings`]).
//!
//! Joint gains are *acceleration* gains of the computed-torque law (module
//! [`crate::balance::control`]): q̈_d = q̈_ref + kp (q_ref − q) + kd (q̇_ref − q̇), kp in
//! 1/s², kd in 1/s; the torque follows from the model (ω = √kp is the closed-loop natural
//! frequency). The trunk pitch has its own pair; the swing-foot placement feedback is
//! SIMBICON's θ_d = θ_d0 + c_d·d + c_v·v (Yin et al. 2007), here on the deviations of the
//! COM position d (from the stance ankle) and velocity v from their reference values; the
//! lean is an offset on the trunk-pitch target (SIMBICON's speed knob).

use serde::{Deserialize, Serialize};

use crate::balance::shape::NSHAPE;
use crate::error::SimError;
use crate::pd::{JOINT_NAMES, NJOINT};

/// Number of tuned parameters.
pub const NPARAM: usize = 2 * NJOINT + 6 + NSHAPE;

/// Names of the tuned parameters, in vector order.
pub const PARAM_NAMES: [&str; NPARAM] = [
    "kp_right_hip",
    "kp_right_knee",
    "kp_right_ankle",
    "kp_left_hip",
    "kp_left_knee",
    "kp_left_ankle",
    "kd_right_hip",
    "kd_right_knee",
    "kd_right_ankle",
    "kd_left_hip",
    "kd_left_knee",
    "kd_left_ankle",
    "trunk_kp",
    "trunk_kd",
    "c_d",
    "c_v",
    "lean_rad",
    "foot_gain",
    "shape_hip_a1",
    "shape_hip_b1",
    "shape_hip_a2",
    "shape_hip_b2",
    "shape_knee_a1",
    "shape_knee_b1",
    "shape_knee_a2",
    "shape_knee_b2",
    "shape_ankle_a1",
    "shape_ankle_b1",
    "shape_ankle_a2",
    "shape_ankle_b2",
];

/// Search box of each parameter (the swarm's bounds), in vector order.
pub const PARAM_BOUNDS: [(f64, f64); NPARAM] = [
    (25.0, 2500.0),
    (25.0, 2500.0),
    (25.0, 2500.0),
    (25.0, 2500.0),
    (25.0, 2500.0),
    (25.0, 2500.0),
    (2.0, 100.0),
    (2.0, 100.0),
    (2.0, 100.0),
    (2.0, 100.0),
    (2.0, 100.0),
    (2.0, 100.0),
    (25.0, 2500.0),
    (2.0, 100.0),
    (-1.5, 1.5),
    (-1.0, 1.0),
    (-0.08, 0.08),
    (0.0, 1.5),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
    (-0.2, 0.2),
];

/// The tuned vector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BalanceParams {
    /// Joint stiffness (acceleration gain), 1/s², report joint order.
    pub kp: [f64; NJOINT],
    /// Joint damping (acceleration gain), 1/s, report joint order.
    pub kd: [f64; NJOINT],
    /// Trunk-pitch stiffness, 1/s².
    pub trunk_kp: f64,
    /// Trunk-pitch damping, 1/s.
    pub trunk_kd: f64,
    /// Foot placement: swing-thigh target per metre of COM position error, rad/m.
    pub c_d: f64,
    /// Foot placement: swing-thigh target per m/s of COM velocity error, rad·s/m.
    pub c_v: f64,
    /// Trunk lean added to the reference pitch, rad (negative = forward).
    pub lean_rad: f64,
    /// Stance-foot orientation feedback: the stance ankle's target moves by this much per
    /// radian of the foot's world-angle error (keeps the foot on its reference rollover).
    pub foot_gain: f64,
    /// Reshaping of the human reference: Fourier coefficients of a periodic offset per
    /// joint kind, rad (module [`crate::balance::shape`]; absent in a file: zero, the pure
    /// human reference).
    #[serde(default)]
    pub shape: [f64; NSHAPE],
}

impl Default for BalanceParams {
    /// A hand-set start (ω = 20 rad/s, ζ = 1 on the joints; ω = 15 rad/s on the trunk;
    /// SIMBICON-like placement gains), the swarm's first particle.
    fn default() -> Self {
        BalanceParams {
            kp: [400.0; NJOINT],
            kd: [40.0; NJOINT],
            trunk_kp: 225.0,
            trunk_kd: 30.0,
            c_d: 0.5,
            c_v: 0.2,
            lean_rad: 0.0,
            foot_gain: 0.5,
            shape: [0.0; NSHAPE],
        }
    }
}

impl BalanceParams {
    /// The vector form, in [`PARAM_NAMES`] order.
    pub fn to_array(&self) -> [f64; NPARAM] {
        let mut v = [0.0; NPARAM];
        v[..NJOINT].copy_from_slice(&self.kp);
        v[NJOINT..2 * NJOINT].copy_from_slice(&self.kd);
        v[12] = self.trunk_kp;
        v[13] = self.trunk_kd;
        v[14] = self.c_d;
        v[15] = self.c_v;
        v[16] = self.lean_rad;
        v[17] = self.foot_gain;
        v[18..18 + NSHAPE].copy_from_slice(&self.shape);
        v
    }

    /// From the vector form (length [`NPARAM`]), validated.
    pub fn from_slice(x: &[f64]) -> Result<Self, SimError> {
        if x.len() != NPARAM {
            return Err(SimError::WrongLength {
                what: "balance parameters",
                got: x.len(),
                expected: NPARAM,
            });
        }
        let mut kp = [0.0; NJOINT];
        let mut kd = [0.0; NJOINT];
        kp.copy_from_slice(&x[..NJOINT]);
        kd.copy_from_slice(&x[NJOINT..2 * NJOINT]);
        let mut shape = [0.0; NSHAPE];
        shape.copy_from_slice(&x[18..18 + NSHAPE]);
        let p = BalanceParams {
            kp,
            kd,
            trunk_kp: x[12],
            trunk_kd: x[13],
            c_d: x[14],
            c_v: x[15],
            lean_rad: x[16],
            foot_gain: x[17],
            shape,
        };
        p.validate()?;
        Ok(p)
    }

    /// Every value finite; gains ≥ 0; lean within ±0.5 rad.
    pub fn validate(&self) -> Result<(), SimError> {
        let v = self.to_array();
        for (i, x) in v.iter().enumerate() {
            let ok = x.is_finite()
                && match i {
                    0..=13 | 17 => *x >= 0.0,
                    16 => x.abs() <= 0.5,
                    _ => x.abs() <= 10.0,
                };
            if !ok {
                let name = if i < 2 * NJOINT {
                    format!("{} ({})", PARAM_NAMES[i], JOINT_NAMES[i % NJOINT])
                } else {
                    PARAM_NAMES[i].to_string()
                };
                return Err(SimError::BadSetting {
                    field: format!("balance.{name}"),
                    message: format!(
                        "must be finite{}, got {x}",
                        match i {
                            0..=13 | 17 => " and >= 0",
                            16 => " with |lean| <= 0.5 rad",
                            _ => " with magnitude <= 10",
                        }
                    ),
                });
            }
        }
        Ok(())
    }
}

/// Fixed settings of the balanced controller (not tuned).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalanceSettings {
    /// Torque limit per joint, N·m (report: 100 N·m motors).
    pub torque_limit_nm: [f64; NJOINT],
    /// Each joint's motor no-load speed ω₀,j, rad/s (hip, knee, ankle right, then left):
    /// when set, each step's limit is the torque–speed envelope τ_max,j (1 − |q̇_j|/ω₀,j) of
    /// a motor whose peak is `torque_limit_nm` (the line
    /// `biped_sizing::Motor::available_torque_nm` checks; floored at 1 % of the peak so that
    /// the allocation keeps a bound), instead of the constant peak.
    pub envelope_no_load_radps: Option<[f64; NJOINT]>,
    /// Foot load that counts as a heel strike, N.
    pub strike_load_n: f64,
    /// Shortest time between two heel strikes (a step), as a fraction of the stride time.
    pub min_step_fraction: f64,
    /// Time constant over which a re-phasing is spread, s.
    pub phase_blend_s: f64,
    /// Toe-off phase of the reference (subject01: stance 63.8 % right / 63.1 % left,
    /// `fixtures/gait/mean_stride.sto` header); placement feedback acts after it.
    pub toe_off_phase: f64,
    /// A swing foot's contact counts as its heel strike only from this phase of its own
    /// stride on (earlier touches are scuffs: the swing goes on).
    pub strike_window_phase: f64,
    /// When the reference reaches a heel strike before the foot lands, the clock waits for
    /// the contact up to this long, s.
    pub max_wait_s: f64,
    /// With a planned stride (module [`crate::stride`]): the share of the contact force in
    /// the computed torque taken from the plan's sphere forces at the clock instead of the
    /// measured ones (0: measured only; 1: planned only — then, on the plan, the torques
    /// are the plan's own, with its push-off in double support).
    pub planned_force_share: f64,
    /// The whole-body QP instead of computed torque with the measured force (module
    /// [`crate::balance::wbc`]): the controller chooses the loaded spheres' forces with the
    /// torques. `None`: computed torque ([`crate::balance::alloc`]).
    pub whole_body_qp: Option<crate::balance::wbc::WbcSettings>,
    /// Which joint kinds' reshaping fades out over the swing (module
    /// [`crate::balance::shape`]); none by default.
    pub shape_swing_fade: crate::balance::shape::SwingFade,
    /// The plant's joint stops: the leg joints limited to the robot's ranges as the exported
    /// MJCF limits them (module [`crate::balance::joint_stops`]); off by default (the
    /// committed sets were tuned without them).
    pub joint_stops: bool,
    /// The computed-torque allocation's torque-rate bound, N·m per ms: each joint torque
    /// within r·dt of the previous step's (module [`crate::balance::alloc`]), also where
    /// the whole-body QP falls back to computed torque. `None`: unbounded. The QP's own
    /// bound is `WbcSettings::torque_rate_nm_per_ms`.
    pub torque_rate_nm_per_ms: Option<f64>,
    /// Step-timing adaptation from the divergent component of motion (module
    /// [`crate::balance::clock`]); `None`: the clock runs at real time.
    pub step_timing: Option<StepTiming>,
    /// The unloaded-stance rule ([`crate::balance::flight`]): `None` keeps the stance hip
    /// free whatever its foot's load.
    pub flight: Option<crate::balance::flight::Flight>,
}

pub use crate::balance::step_timing::StepTiming;

/// Checks that each `(name, value, lo, hi)` is finite and within [lo, hi]; the error names
/// `field.name` (the settings groups `step_timing` and `flight` share this rule).
pub(crate) fn check_closed_ranges(
    field: &str,
    items: &[(&str, f64, f64, f64)],
) -> Result<(), SimError> {
    for &(name, v, lo, hi) in items {
        if !(v.is_finite() && (lo..=hi).contains(&v)) {
            return Err(SimError::BadSetting {
                field: format!("{field}.{name}"),
                message: format!("must be in [{lo}, {hi}], got {v}"),
            });
        }
    }
    Ok(())
}

impl Default for BalanceSettings {
    fn default() -> Self {
        BalanceSettings {
            torque_limit_nm: [crate::pd::DEFAULT_TORQUE_LIMIT_NM; NJOINT],
            envelope_no_load_radps: None,
            strike_load_n: 30.0,
            min_step_fraction: 0.3,
            phase_blend_s: 0.1,
            toe_off_phase: 0.635,
            joint_stops: false,
            strike_window_phase: 0.8,
            max_wait_s: 0.15,
            planned_force_share: 0.0,
            whole_body_qp: None,
            shape_swing_fade: crate::balance::shape::SwingFade::default(),
            torque_rate_nm_per_ms: None,
            step_timing: None,
            flight: None,
        }
    }
}

impl BalanceSettings {
    /// The defaults with `robot`'s joint torque limits (its `torque_limits_nm`), or the
    /// report's ±100 N·m where the robot file has none.
    pub fn for_robot(robot: &biped_model::Robot) -> Self {
        BalanceSettings {
            torque_limit_nm: robot.torque_limits_or_report().per_joint(),
            ..BalanceSettings::default()
        }
    }

    /// Checks every value.
    pub fn validate(&self) -> Result<(), SimError> {
        crate::pd::validate_torque_limits(&self.torque_limit_nm)?;
        for (j, w0) in self.envelope_no_load_radps.iter().flatten().enumerate() {
            if !(w0.is_finite() && (0.1..=1e4).contains(w0)) {
                return Err(SimError::BadSetting {
                    field: format!("balance.envelope_no_load_radps[{j}]"),
                    message: format!("must be a no-load speed in [0.1, 10000] rad/s, got {w0}"),
                });
            }
        }
        if let Some(w) = &self.whole_body_qp {
            w.validate()?;
        }
        if let Some(f) = &self.flight {
            f.validate("balance.flight")?;
        }
        if let Some(st) = &self.step_timing {
            st.validate("balance.step_timing")?;
        }
        if let Some(r) = self.torque_rate_nm_per_ms
            && !(r.is_finite() && r > 0.0 && r <= 1e4)
        {
            return Err(SimError::BadSetting {
                field: "balance.torque_rate_nm_per_ms".into(),
                message: format!("must be a rate in (0, 10000] N·m per ms, got {r}"),
            });
        }
        for (field, v, lo, hi) in [
            ("balance.strike_load_n", self.strike_load_n, 0.0, 1e4),
            (
                "balance.min_step_fraction",
                self.min_step_fraction,
                0.0,
                0.5,
            ),
            ("balance.phase_blend_s", self.phase_blend_s, 1e-4, 1.0),
            ("balance.toe_off_phase", self.toe_off_phase, 0.3, 0.9),
            (
                "balance.strike_window_phase",
                self.strike_window_phase,
                0.3,
                1.0,
            ),
            ("balance.max_wait_s", self.max_wait_s, -1e-12, 1.0),
            (
                "balance.planned_force_share",
                self.planned_force_share,
                -1e-12,
                1.0,
            ),
        ] {
            if !(v.is_finite() && v > lo && v <= hi) {
                return Err(SimError::BadSetting {
                    field: field.into(),
                    message: format!("must be in ({lo}, {hi}], got {v}"),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::ChaCha8Rng;
    use rand_chacha::rand_core::{RngCore, SeedableRng};

    #[test]
    fn a_parameter_file_reads_back_bit_for_bit() {
        // The balanced walk is chaotic: one ulp in a gain moves a 10 s walk's speed by
        // percents (docs/walking-notebook.md item 18), so a tuned file must read back exactly
        // (serde_json's `float_roundtrip`; without it the parser may be off by one ulp).
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..200 {
            let mut v = [0.0; NPARAM];
            for (x, (lo, hi)) in v.iter_mut().zip(PARAM_BOUNDS) {
                *x = lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64);
            }
            let p = BalanceParams::from_slice(&v).expect("within the bounds");
            let text = serde_json::to_string(&p).expect("serialise");
            let q: BalanceParams = serde_json::from_str(&text).expect("parse");
            let (a, b) = (p.to_array(), q.to_array());
            for i in 0..NPARAM {
                assert_eq!(
                    a[i].to_bits(),
                    b[i].to_bits(),
                    "{}: {} vs {}",
                    PARAM_NAMES[i],
                    a[i],
                    b[i]
                );
            }
        }
    }
}
