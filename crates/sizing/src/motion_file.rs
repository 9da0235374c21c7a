//! A motion of the robot itself in its own coordinates (issue 11): the series files that
//! `cargo xtask walk` writes (`walk_series.csv`/`.sto`) or any table with the same column
//! names, for sizing and for `torque_check`.
//!
//! Columns (SI; a `.sto` with `inDegrees=yes` has its angle columns in degrees):
//! - `time` (s, strictly increasing, uniform within 1 %), and the nine coordinates of report
//!   eq. 3.1, `x_UB y_UB q_UB q_rh q_rk q_ra q_lh q_lk q_la` (m, rad) — required;
//! - optional rates `<coordinate>_dot` and accelerations `<coordinate>_ddot` (all nine or none);
//! - per foot `f` ∈ {r, l}, optional: `grf_f_x_N`, `grf_f_y_N` (force on the foot, N),
//!   `cop_f_x_m` (centre of pressure, required with a force), `cop_f_y_m` (default 0: the
//!   walk's flat ground at y = 0), `free_moment_f_Nm` (default 0); a foot with `grf_f_y_N ≤ 0`
//!   carries no load at that instant;
//! - optional applied torques `tau_<joint>_Nm` (joint ∈ hip_r knee_r ankle_r hip_l knee_l
//!   ankle_l) and base residual forces `residual_x_N residual_y_N residual_pitch_Nm` (the
//!   generalised forces a supported walk applies to the trunk).
//!
//! Rates and accelerations: taken from the file where present; accelerations missing but
//! rates present → backward differences of the rates, `(q̇ᵢ − q̇ᵢ₋₁)/Δt` (no filter: a
//! simulation's rates are exact samples, and `walk` records each row's state at the end of
//! the step whose torques and contact forces the row holds, so for an explicit-Euler step
//! recorded at every step this is that step's acceleration exactly), or central differences
//! when asked; neither → the human pipeline's zero-lag low-pass (6 Hz) and differences
//! (`biped_gait::derivatives`). [`RobotMotion::derivation`] says which ran.

use biped_dyn::{COORD_NAMES, NQ};
use biped_gait::{DEFAULT_CUTOFF_HZ, Table, central_difference, derivatives, interpolate_linear};

use crate::error::SizingError;
use crate::inverse::{FootLoad2, Loads, Motion};

/// Joint torque columns' joint names (q order from index 3).
pub const TORQUE_JOINTS: [&str; 6] = ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"];
/// Base residual columns.
pub const RESIDUAL_COLUMNS: [&str; 3] = ["residual_x_N", "residual_y_N", "residual_pitch_Nm"];

/// Angle columns of a motion file (for the `.sto` reader's degree conversion).
pub fn angle_columns() -> Vec<String> {
    let mut v = Vec::new();
    for n in &COORD_NAMES[2..] {
        v.push(n.to_string());
        v.push(format!("{n}_dot"));
        v.push(format!("{n}_ddot"));
    }
    v
}

/// A robot motion read from a file.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotMotion {
    /// q, q̇, q̈ on the file's grid.
    pub motion: Motion,
    /// Foot loads (None per sample where a foot is unloaded or the file has no forces).
    pub loads: Loads,
    /// Applied joint torques per sample, if the file has all six.
    pub torques: Option<Vec<[f64; 6]>>,
    /// Applied base residuals per sample, if the file has all three.
    pub residuals: Option<Vec<[f64; 3]>>,
    /// Which derivatives were used ("file", "central differences of the file's rates", …).
    pub derivation: String,
}

fn col<'a>(t: &'a Table, name: &str) -> Result<&'a [f64], SizingError> {
    if !t.has(name) {
        let names = t.names();
        let mut present = names
            .iter()
            .take(14)
            .copied()
            .collect::<Vec<_>>()
            .join(", ");
        if names.len() > 14 {
            present.push_str(", …");
        }
        return Err(SizingError::MissingColumn {
            what: format!("{} (robot motion)", t.origin),
            column: name.into(),
            present,
        });
    }
    Ok(t.column(name)?)
}

/// All of `names` or none; an error names the first missing one when only some exist.
fn all_or_none<'a>(t: &'a Table, names: &[String]) -> Result<Option<Vec<&'a [f64]>>, SizingError> {
    let have = names.iter().filter(|n| t.has(n)).count();
    if have == 0 {
        return Ok(None);
    }
    names
        .iter()
        .map(|n| col(t, n))
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

impl RobotMotion {
    /// Reads a motion table (module header); `forces` optionally supplies the foot columns
    /// from a second table (interpolated onto the motion's times).
    /// `central`: accelerations from the rates by central instead of backward differences.
    pub fn from_table(
        t: &Table,
        forces: Option<&Table>,
        central: bool,
    ) -> Result<Self, SizingError> {
        let n = t.time.len();
        if n < 3 {
            return Err(SizingError::invalid(
                format!("{} (robot motion)", t.origin),
                format!("needs ≥ 3 samples, has {n}"),
            ));
        }
        let q: Vec<&[f64]> = COORD_NAMES
            .iter()
            .map(|c| col(t, c))
            .collect::<Result<_, _>>()?;
        let dt = t.mean_dt()?;
        if let Some(i) = (1..n).find(|&i| ((t.time[i] - t.time[i - 1]) - dt).abs() > 0.01 * dt) {
            return Err(SizingError::invalid(
                format!("{} (robot motion): time", t.origin),
                format!(
                    "samples must be evenly spaced (mean step {dt} s) for the derivatives; step {} → {} s differs by more than 1 %",
                    t.time[i - 1],
                    t.time[i]
                ),
            ));
        }
        let rate_names: Vec<String> = COORD_NAMES.iter().map(|c| format!("{c}_dot")).collect();
        let acc_names: Vec<String> = COORD_NAMES.iter().map(|c| format!("{c}_ddot")).collect();
        let rates = all_or_none(t, &rate_names)?;
        let accs = all_or_none(t, &acc_names)?;
        let mut cols: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> = Vec::with_capacity(NQ);
        let derivation = match (&rates, &accs) {
            (Some(_), Some(_)) => "rates and accelerations from the file",
            (Some(_), None) if central => {
                "rates from the file; accelerations by central differences of the rates (no filter)"
            }
            (Some(_), None) => {
                "rates from the file; accelerations by backward differences of the rates (no filter; exact for a state recorded at the end of each explicit step)"
            }
            (None, _) => {
                "rates and accelerations by the human pipeline's 6 Hz zero-lag low-pass and differences (positions filtered too)"
            }
        };
        for k in 0..NQ {
            cols.push(match (&rates, &accs) {
                (Some(r), Some(a)) => (q[k].to_vec(), r[k].to_vec(), a[k].to_vec()),
                (Some(r), None) if central => {
                    (q[k].to_vec(), r[k].to_vec(), central_difference(r[k], dt))
                }
                (Some(r), None) => (q[k].to_vec(), r[k].to_vec(), backward_difference(r[k], dt)),
                (None, _) => {
                    let d = derivatives(q[k], dt, DEFAULT_CUTOFF_HZ)?;
                    (d.q, d.qd, d.qdd)
                }
            });
        }
        let mut motion = Motion {
            time: t.time.clone(),
            ..Default::default()
        };
        for i in 0..n {
            motion.q.push(std::array::from_fn(|k| cols[k].0[i]));
            motion.qd.push(std::array::from_fn(|k| cols[k].1[i]));
            motion.qdd.push(std::array::from_fn(|k| cols[k].2[i]));
        }
        if let Some((k, i)) = (0..NQ)
            .flat_map(|k| (0..n).map(move |i| (k, i)))
            .find(|&(k, i)| {
                !(motion.q[i][k].is_finite()
                    && motion.qd[i][k].is_finite()
                    && motion.qdd[i][k].is_finite())
            })
        {
            return Err(SizingError::invalid(
                format!("{} (robot motion): {}", t.origin, COORD_NAMES[k]),
                format!("not finite at t = {} s", t.time[i]),
            ));
        }
        let src = forces.unwrap_or(t);
        let loads = Loads {
            right: foot_loads(src, "r", &t.time)?,
            left: foot_loads(src, "l", &t.time)?,
        };
        let tn: Vec<String> = TORQUE_JOINTS
            .iter()
            .map(|j| format!("tau_{j}_Nm"))
            .collect();
        let torques = all_or_none(t, &tn)?
            .map(|c| (0..n).map(|i| std::array::from_fn(|k| c[k][i])).collect());
        let rn: Vec<String> = RESIDUAL_COLUMNS.iter().map(|s| s.to_string()).collect();
        let residuals = all_or_none(t, &rn)?
            .map(|c| (0..n).map(|i| std::array::from_fn(|k| c[k][i])).collect());
        Ok(RobotMotion {
            motion,
            loads,
            torques,
            residuals,
            derivation: derivation.into(),
        })
    }
}

/// `(x[i] − x[i−1]) / dt` (forward at the first sample).
pub fn backward_difference(x: &[f64], dt: f64) -> Vec<f64> {
    (0..x.len())
        .map(|i| match i {
            0 if x.len() > 1 => (x[1] - x[0]) / dt,
            0 => 0.0,
            i => (x[i] - x[i - 1]) / dt,
        })
        .collect()
}

/// One foot's loads from table `t` at `times` (module header).
fn foot_loads(t: &Table, f: &str, times: &[f64]) -> Result<Vec<Option<FootLoad2>>, SizingError> {
    let (fx, fy) = (format!("grf_{f}_x_N"), format!("grf_{f}_y_N"));
    if !t.has(&fx) && !t.has(&fy) {
        return Ok(vec![None; times.len()]);
    }
    let (fx, fy) = (col(t, &fx)?, col(t, &fy)?);
    let cx = col(t, &format!("cop_{f}_x_m")).map_err(|e| match e {
        SizingError::MissingColumn { what, present, .. } => SizingError::MissingColumn {
            what: format!("{what}: foot {f} has a force but no centre of pressure"),
            column: format!("cop_{f}_x_m"),
            present,
        },
        e => e,
    })?;
    let zeros = vec![0.0; t.time.len()];
    let cy = if t.has(&format!("cop_{f}_y_m")) {
        col(t, &format!("cop_{f}_y_m"))?
    } else {
        &zeros
    };
    let mz = if t.has(&format!("free_moment_{f}_Nm")) {
        col(t, &format!("free_moment_{f}_Nm"))?
    } else {
        &zeros
    };
    let same =
        t.time.len() == times.len() && t.time.iter().zip(times).all(|(a, b)| (a - b).abs() < 1e-9);
    let at = |x: &[f64], i: usize, ti: f64| {
        if same {
            x[i]
        } else {
            interpolate_linear(&t.time, x, ti)
        }
    };
    let (a, b) = (t.time[0], t.time[t.time.len() - 1]);
    let mut out = Vec::with_capacity(times.len());
    for (i, &ti) in times.iter().enumerate() {
        if ti < a - 1e-9 || ti > b + 1e-9 {
            return Err(SizingError::NoOverlap {
                force_start: a,
                force_end: b,
                motion_start: times[0],
                motion_end: times[times.len() - 1],
            });
        }
        let y = at(fy, i, ti);
        if y.is_nan() || y <= 0.0 {
            out.push(None);
            continue;
        }
        let l = FootLoad2 {
            force_n: [at(fx, i, ti), y],
            cop_m: [at(cx, i, ti), at(cy, i, ti)],
            free_moment_nm: at(mz, i, ti),
        };
        if !(l.force_n.iter().chain(&l.cop_m).all(|v| v.is_finite())
            && l.free_moment_nm.is_finite())
        {
            return Err(SizingError::invalid(
                format!("{}: foot {f}", t.origin),
                format!(
                    "force {:?} N at CoP {:?} m is not finite at t = {ti} s (a loaded foot needs a finite centre of pressure)",
                    l.force_n, l.cop_m
                ),
            ));
        }
        out.push(Some(l));
    }
    Ok(out)
}
