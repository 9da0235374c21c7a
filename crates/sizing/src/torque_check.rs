//! `torque_check` (issue 11): how well a robot motion file's applied joint torques agree with
//! the inverse dynamics of its own motion and loads, `τ_ID = D q̈ + C q̇ + G − J_GRFᵀ F`
//! (report eq. 3.26).
//!
//! Per joint: RMS and peak of `τ_ID − τ_file`. Base: the generalised forces the motion needs
//! on the trunk coordinates (x, y force, pitch moment about the hip centre), minus the
//! file's applied residuals where it has them (a supported walk applies them; a free walk
//! has none, so its base residual must itself be ≈ 0). Forces are also given as a fraction
//! of the body weight `m g`. For a motion integrated by the simulation and recorded at every
//! step the only differences are the recording's (rate-derived accelerations, the CoP
//! projected on the ground line, rounding of the written file).

use biped_dyn::{Data, Model, NQ};
use biped_model::Robot;
use serde::Serialize;

use crate::error::SizingError;
use crate::inverse::inverse_dynamics_series;
use crate::motion_file::{RESIDUAL_COLUMNS, RobotMotion, TORQUE_JOINTS};

/// RMS and peak of a difference series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diff {
    /// Joint or base coordinate name.
    pub name: String,
    /// RMS of the difference.
    pub rms: f64,
    /// Peak |difference|.
    pub peak: f64,
    /// Peak |value| of the reference (the file's torque, or the ID's base force).
    pub reference_peak: f64,
}

/// The torque check of one motion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TorqueCheck {
    /// Per joint, N·m.
    pub joints: Vec<Diff>,
    /// Base x, y (N) and pitch (N·m): ID minus the file's residuals (or the ID's alone).
    pub base: Vec<Diff>,
    /// Whether the file's residuals were subtracted.
    pub file_has_residuals: bool,
    /// Body weight m g, N.
    pub body_weight_n: f64,
    /// Base force RMS as a fraction of the body weight (x, y).
    pub base_rms_fraction_of_weight: [f64; 2],
    /// Samples compared.
    pub samples: usize,
}

fn diff(name: &str, a: impl Iterator<Item = (f64, f64)>) -> Diff {
    let (mut s2, mut pk, mut rp, mut n) = (0.0, 0.0f64, 0.0f64, 0usize);
    for (d, r) in a {
        s2 += d * d;
        pk = pk.max(d.abs());
        rp = rp.max(r.abs());
        n += 1;
    }
    Diff {
        name: name.into(),
        rms: (s2 / n.max(1) as f64).sqrt(),
        peak: pk,
        reference_peak: rp,
    }
}

/// Inverse dynamics of `m` on `robot` and the comparison with its torques (module header).
/// `trim` samples are left out at each end (the differences are one-sided there).
pub fn torque_check(
    robot: &Robot,
    m: &RobotMotion,
    trim: usize,
) -> Result<(TorqueCheck, Vec<[f64; NQ]>), SizingError> {
    let model = Model::new(robot)?;
    let mut data = Data::new(&model);
    let mut id = Vec::new();
    inverse_dynamics_series(&model, &mut data, &m.motion, &m.loads, &mut id)?;
    let Some(tau) = &m.torques else {
        return Err(SizingError::invalid(
            "torque_check",
            "the motion file has no applied torques (columns tau_hip_r_Nm … tau_ankle_l_Nm)",
        ));
    };
    let n = id.len();
    if n <= 2 * trim {
        return Err(SizingError::invalid(
            "torque_check",
            format!("{n} samples are too few"),
        ));
    }
    let r = trim..n - trim;
    let joints = (0..6)
        .map(|j| {
            diff(
                TORQUE_JOINTS[j],
                r.clone().map(|i| (id[i][3 + j] - tau[i][j], tau[i][j])),
            )
        })
        .collect();
    let base: Vec<Diff> = (0..3)
        .map(|k| {
            diff(
                RESIDUAL_COLUMNS[k],
                r.clone().map(|i| {
                    let applied = m.residuals.as_ref().map_or(0.0, |x| x[i][k]);
                    (id[i][k] - applied, id[i][k])
                }),
            )
        })
        .collect();
    let w = robot.total_mass_kg * robot.gravity_mps2;
    Ok((
        TorqueCheck {
            base_rms_fraction_of_weight: [base[0].rms / w, base[1].rms / w],
            joints,
            base,
            file_has_residuals: m.residuals.is_some(),
            body_weight_n: w,
            samples: r.len(),
        },
        id,
    ))
}
