//! Per-joint sizing numbers from an inverse-dynamics record (report §1.3, Fig. 1.4): the
//! torque over the gait cycle (mean ± SD over complete strides, 0…100 % in 101 points,
//! `biped_gait::mean_sd_of`), peak |τ|, RMS τ = √(mean τ²), peak |ω| and peak mechanical
//! power |τ ω| over those strides (over the whole record where a leg has no complete
//! stride), and the ankle pitch torque per motor: the report's two motors in series share
//! it, each carrying `share` (0.5) of it.

use biped_dyn::NQ;
use biped_gait::{CYCLE_POINTS, MeanCycle, Stride, mean_sd_of, normalise_interval};
use serde::Serialize;

use crate::inverse::Motion;

/// Joint names in q's order from index 3 (report eq. 3.1).
pub const JOINT_NAMES: [&str; 6] = ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"];

/// Sizing numbers of one joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointStats {
    /// `hip_r`, `knee_r`, … .
    pub joint: String,
    /// Peak |τ|, N·m.
    pub peak_nm: f64,
    /// Signed torque at the peak, N·m.
    pub peak_signed_nm: f64,
    /// Cycle fraction (0…1) of the peak of the mean curve.
    pub peak_cycle_fraction: f64,
    /// RMS τ, N·m.
    pub rms_nm: f64,
    /// Peak |ω|, rad/s.
    pub peak_speed_rad_s: f64,
    /// Peak |τ ω|, W.
    pub peak_power_w: f64,
    /// Torque over the gait cycle, mean ± SD.
    #[serde(skip)]
    pub cycle: MeanCycle,
    /// (|τ|, |ω|) points (for the motor envelope).
    #[serde(skip)]
    pub points: Vec<(f64, f64)>,
}

/// Statistics of the six joints; `tau` is the generalised-force record on `motion`'s grid.
pub fn joint_stats(
    motion: &Motion,
    tau: &[[f64; NQ]],
    right: &[Stride],
    left: &[Stride],
) -> Vec<JointStats> {
    let t = &motion.time;
    (0..6)
        .map(|j| {
            let k = 3 + j;
            let strides = if j < 3 { right } else { left };
            let x: Vec<f64> = tau.iter().map(|g| g[k]).collect();
            let w: Vec<f64> = motion.qd.iter().map(|v| v[k]).collect();
            let inside = |ti: f64| {
                strides.is_empty()
                    || strides
                        .iter()
                        .any(|s| ti >= s.start_s - 1e-9 && ti <= s.end_s + 1e-9)
            };
            let idx: Vec<usize> = (0..t.len()).filter(|&i| inside(t[i])).collect();
            let (mut peak, mut signed, mut s2, mut wmax, mut pmax) =
                (0.0f64, 0.0, 0.0, 0.0f64, 0.0f64);
            let mut points = Vec::with_capacity(idx.len());
            for &i in &idx {
                if x[i].abs() > peak {
                    peak = x[i].abs();
                    signed = x[i];
                }
                s2 += x[i] * x[i];
                wmax = wmax.max(w[i].abs());
                pmax = pmax.max((x[i] * w[i]).abs());
                points.push((x[i].abs(), w[i].abs()));
            }
            let curves: Vec<Vec<f64>> = if strides.is_empty() {
                vec![normalise_interval(
                    t,
                    &x,
                    t[0],
                    t[t.len() - 1],
                    CYCLE_POINTS,
                )]
            } else {
                strides
                    .iter()
                    .map(|s| normalise_interval(t, &x, s.start_s, s.end_s, CYCLE_POINTS))
                    .collect()
            };
            let cycle = mean_sd_of(&curves);
            let kpk = (0..cycle.mean.len())
                .max_by(|&a, &b| cycle.mean[a].abs().total_cmp(&cycle.mean[b].abs()))
                .unwrap_or(0);
            JointStats {
                joint: JOINT_NAMES[j].into(),
                peak_nm: peak,
                peak_signed_nm: signed,
                peak_cycle_fraction: cycle.fraction(kpk),
                rms_nm: (s2 / idx.len().max(1) as f64).sqrt(),
                peak_speed_rad_s: wmax,
                peak_power_w: pmax,
                cycle,
                points,
            }
        })
        .collect()
}

/// Peak |Q| of the three base residuals (x force N, y force N, moment N·m) over the record.
pub fn residual_peaks(tau: &[[f64; NQ]]) -> [f64; 3] {
    let mut p = [0.0f64; 3];
    for g in tau {
        for k in 0..3 {
            p[k] = p[k].max(g[k].abs());
        }
    }
    p
}
