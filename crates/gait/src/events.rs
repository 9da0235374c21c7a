//! Gait events and strides (report §1.1: a cycle runs from one heel strike to the next of
//! the same foot; stance ≈ 60 %, swing ≈ 40 %).
//!
//! From force: heel strike where the vertical force rises through the threshold, toe-off
//! where it falls through it, each time linearly interpolated between samples; contact or
//! flight intervals shorter than `min_phase_s` are merged away (noise near the threshold).
//! Kinematic fallback (Zeni et al. 2008, Gait & Posture 27:710, "hip–ankle reversal"): the
//! ankle's horizontal position relative to the hip, from planar leg FK
//! ([`LegLengths::ankle_from_hip`]), peaks at heel strike and is least at toe-off; peaks are
//! refined by a parabola through the three samples around them.

use crate::error::GaitError;
use crate::filter::lowpass_filtfilt;
use crate::legfk::LegLengths;
use crate::table::Table;

/// Events of one foot, times in s, each list increasing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FootEvents {
    /// Heel strikes (s).
    pub heel_strikes_s: Vec<f64>,
    /// Toe-offs (s).
    pub toe_offs_s: Vec<f64>,
}

/// One stride: heel strike to the next heel strike of the same foot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stride {
    /// Heel strike (s).
    pub start_s: f64,
    /// Next heel strike (s).
    pub end_s: f64,
    /// Toe-off inside the stride (s), if found.
    pub toe_off_s: Option<f64>,
}

impl Stride {
    /// Stride duration (s).
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }
    /// Stance duration over stride duration, if the toe-off is known.
    pub fn stance_fraction(&self) -> Option<f64> {
        self.toe_off_s
            .map(|to| (to - self.start_s) / self.duration_s())
    }
}

/// Mean and sample standard deviation of stride statistics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrideStats {
    /// Number of strides.
    pub count: usize,
    /// Mean stride time (s).
    pub stride_time_s: f64,
    /// SD of the stride time (s).
    pub stride_time_sd_s: f64,
    /// Mean stance fraction (over strides with a toe-off).
    pub stance_fraction: f64,
    /// SD of the stance fraction.
    pub stance_fraction_sd: f64,
}

/// Heel strikes and toe-offs from the vertical force crossing `threshold_n`.
pub fn events_from_force(
    time: &[f64],
    vertical_n: &[f64],
    threshold_n: f64,
    min_phase_s: f64,
) -> FootEvents {
    let n = time.len().min(vertical_n.len());
    // (time, rising?) of every crossing.
    let mut cross: Vec<(f64, bool)> = Vec::new();
    for i in 1..n {
        let (a, b) = (vertical_n[i - 1], vertical_n[i]);
        let rising = a < threshold_n && b >= threshold_n;
        let falling = a >= threshold_n && b < threshold_n;
        if rising || falling {
            let u = (threshold_n - a) / (b - a);
            cross.push((time[i - 1] + u * (time[i] - time[i - 1]), rising));
        }
    }
    // Merge away phases shorter than min_phase_s (remove both crossings bounding them).
    let mut i = 0;
    while i + 1 < cross.len() {
        if cross[i + 1].0 - cross[i].0 < min_phase_s {
            cross.drain(i..i + 2);
            i = i.saturating_sub(1);
        } else {
            i += 1;
        }
    }
    let mut ev = FootEvents::default();
    for (t, rising) in cross {
        if rising {
            ev.heel_strikes_s.push(t);
        } else {
            ev.toe_offs_s.push(t);
        }
    }
    ev
}

/// Strides from consecutive heel strikes, each with the first toe-off inside it.
pub fn strides(ev: &FootEvents) -> Vec<Stride> {
    ev.heel_strikes_s
        .windows(2)
        .map(|w| Stride {
            start_s: w[0],
            end_s: w[1],
            toe_off_s: ev
                .toe_offs_s
                .iter()
                .copied()
                .find(|&t| t > w[0] && t < w[1]),
        })
        .collect()
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let sd = if v.len() > 1 {
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (m, sd)
}

/// Mean stride time and stance fraction; errors with fewer than one stride with a toe-off.
pub fn stride_stats(strides: &[Stride], what: &str) -> Result<StrideStats, GaitError> {
    let st: Vec<f64> = strides.iter().filter_map(Stride::stance_fraction).collect();
    if st.is_empty() {
        return Err(GaitError::TooFewStrides {
            what: format!("stance fraction ({what})"),
            found: 0,
            needed: 1,
        });
    }
    let d: Vec<f64> = strides.iter().map(Stride::duration_s).collect();
    let (stride_time_s, stride_time_sd_s) = mean_sd(&d);
    let (stance_fraction, stance_fraction_sd) = mean_sd(&st);
    Ok(StrideStats {
        count: strides.len(),
        stride_time_s,
        stride_time_sd_s,
        stance_fraction,
        stance_fraction_sd,
    })
}

/// Kinematic events of one leg (Zeni's method) from a coordinate table: columns
/// `pelvis_tilt` (optional, 0 if absent), `hip_flexion_<s>`, `knee_angle_<s>` with
/// `<s>` = `r` or `l`. Angles are low-passed at `cutoff_hz` first.
pub fn events_from_kinematics(
    table: &Table,
    side: &str,
    legs: &LegLengths,
    cutoff_hz: f64,
) -> Result<FootEvents, GaitError> {
    let dt = table.mean_dt()?;
    let hip = lowpass_filtfilt(table.column(&format!("hip_flexion_{side}"))?, dt, cutoff_hz)?;
    let knee = lowpass_filtfilt(table.column(&format!("knee_angle_{side}"))?, dt, cutoff_hz)?;
    let tilt = if table.has("pelvis_tilt") {
        lowpass_filtfilt(table.column("pelvis_tilt")?, dt, cutoff_hz)?
    } else {
        vec![0.0; table.len()]
    };
    let x: Vec<f64> = (0..table.len())
        .map(|i| legs.ankle_from_hip(tilt[i], hip[i], knee[i])[0])
        .collect();
    let half_window = ((0.25 / dt).round() as usize).max(1);
    let neg: Vec<f64> = x.iter().map(|v| -v).collect();
    Ok(FootEvents {
        heel_strikes_s: local_maxima(&table.time, &x, half_window),
        toe_offs_s: local_maxima(&table.time, &neg, half_window),
    })
}

/// Times of strict local maxima over ±`w` samples (not within `w` of the ends), refined by
/// a parabola through the neighbouring samples.
pub fn local_maxima(time: &[f64], x: &[f64], w: usize) -> Vec<f64> {
    let n = x.len();
    let mut out = Vec::new();
    if n < 2 * w + 1 {
        return out;
    }
    for i in w..n - w {
        let window = &x[i - w..=i + w];
        if window.iter().enumerate().all(|(k, &v)| k == w || v < x[i]) {
            let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
            let den = a - 2.0 * b + c;
            let off = if den.abs() > 0.0 {
                0.5 * (a - c) / den
            } else {
                0.0
            };
            let h = time[i + 1] - time[i];
            out.push(time[i] + off.clamp(-0.5, 0.5) * h);
        }
    }
    out
}
