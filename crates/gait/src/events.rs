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
    // Merge away phases shorter than min_phase_s (remove both crossings bounding them, then
    // compare the crossing before with the one after). A stack does this in one pass: O(n)
    // where removing from the middle of a Vec was O(n²) on a noisy force (a crossing at
    // every sample of a 10⁶-sample record would have taken hours).
    let mut kept: Vec<(f64, bool)> = Vec::with_capacity(cross.len());
    for c in cross {
        match kept.last() {
            Some(top) if c.0 - top.0 < min_phase_s => {
                kept.pop();
            }
            _ => kept.push(c),
        }
    }
    let mut ev = FootEvents::default();
    for (t, rising) in kept {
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
            // The first toe-off after w[0] (binary search: the list is increasing).
            toe_off_s: ev
                .toe_offs_s
                .get(ev.toe_offs_s.partition_point(|&t| t <= w[0]))
                .copied()
                .filter(|&t| t < w[1]),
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
///
/// Sample i is a strict maximum of its window iff the nearest sample before it with a value
/// ≥ x_i is more than w back and the nearest after it more than w ahead; both come from one
/// monotonic-stack pass each, so the cost is O(n) whatever w (the window scan was O(n·w):
/// 6·10¹⁰ steps for a 10⁶-sample record at 1 MHz, where w = 0.25 s = 250 000 samples).
pub fn local_maxima(time: &[f64], x: &[f64], w: usize) -> Vec<f64> {
    let n = x.len().min(time.len());
    let mut out = Vec::new();
    if n < w.saturating_mul(2).saturating_add(1) || n < 3 {
        return out;
    }
    let prev_ge = nearest_ge(n, |k| x[k], false);
    let next_ge = nearest_ge(n, |k| x[n - 1 - k], true);
    for i in w.max(1)..n - w.max(1) {
        let isolated_before = prev_ge[i].is_none_or(|j| i - j > w);
        let isolated_after = next_ge[n - 1 - i].is_none_or(|j| j - i > w);
        if isolated_before && isolated_after && x[i].is_finite() {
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

/// For each k (in the order given by `at`), the index of the nearest earlier element with a
/// value ≥ at(k) (a monotonic stack). With `reversed`, indices are mapped back to the
/// original order (`at(k)` = x[n − 1 − k]), so the result is the nearest *later* element.
fn nearest_ge(n: usize, at: impl Fn(usize) -> f64, reversed: bool) -> Vec<Option<usize>> {
    let mut stack: Vec<usize> = Vec::new();
    let mut out = vec![None; n];
    for (k, o) in out.iter_mut().enumerate() {
        let v = at(k);
        while let Some(&top) = stack.last() {
            if at(top) >= v {
                break;
            }
            stack.pop();
        }
        *o = stack
            .last()
            .map(|&top| if reversed { n - 1 - top } else { top });
        stack.push(k);
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use rand_chacha::ChaCha8Rng;
    use rand_core::{RngCore, SeedableRng};

    /// The definition, by brute force: every other sample of the ±w window is smaller.
    fn maxima_by_definition(time: &[f64], x: &[f64], w: usize) -> Vec<f64> {
        let n = x.len();
        let mut out = Vec::new();
        if n < 2 * w + 1 {
            return out;
        }
        for i in w.max(1)..n - w.max(1) {
            if (i - w..=i + w).all(|k| k == i || x[k] < x[i]) {
                let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
                let den = a - 2.0 * b + c;
                let off = if den.abs() > 0.0 {
                    0.5 * (a - c) / den
                } else {
                    0.0
                };
                out.push(time[i] + off.clamp(-0.5, 0.5) * (time[i + 1] - time[i]));
            }
        }
        out
    }

    /// The merge rule stated in `events_from_force`, applied literally (remove the pair,
    /// step back one): the stack must give the same crossings.
    fn merge_by_definition(mut cross: Vec<(f64, bool)>, min: f64) -> Vec<(f64, bool)> {
        let mut i = 0;
        while i + 1 < cross.len() {
            if cross[i + 1].0 - cross[i].0 < min {
                cross.drain(i..i + 2);
                i = i.saturating_sub(1);
            } else {
                i += 1;
            }
        }
        cross
    }

    #[test]
    fn linear_time_maxima_equal_the_definition_with_ties() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for trial in 0..200 {
            let n = 1 + (rng.next_u32() % 60) as usize;
            // Few distinct values, so ties (plateaus) are common.
            let x: Vec<f64> = (0..n).map(|_| f64::from(rng.next_u32() % 5)).collect();
            let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
            for w in [1, 2, 3, 7] {
                assert_eq!(
                    local_maxima(&time, &x, w),
                    maxima_by_definition(&time, &x, w),
                    "trial {trial}, w {w}, x {x:?}"
                );
            }
        }
    }

    #[test]
    fn force_events_merge_equals_the_pairwise_rule() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..100 {
            let n = 2 + (rng.next_u32() % 200) as usize;
            let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
            let f: Vec<f64> = (0..n).map(|_| f64::from(rng.next_u32() % 60)).collect();
            let ev = events_from_force(&time, &f, 20.0, 0.035);
            // Rebuild the raw crossings and apply the literal rule.
            let mut cross = Vec::new();
            for i in 1..n {
                let (a, b) = (f[i - 1], f[i]);
                if (a < 20.0) != (b < 20.0) {
                    let u = (20.0 - a) / (b - a);
                    cross.push((time[i - 1] + u * (time[i] - time[i - 1]), b >= 20.0));
                }
            }
            let kept = merge_by_definition(cross, 0.035);
            let hs: Vec<f64> = kept.iter().filter(|c| c.1).map(|c| c.0).collect();
            let to: Vec<f64> = kept.iter().filter(|c| !c.1).map(|c| c.0).collect();
            assert_eq!(ev.heel_strikes_s, hs);
            assert_eq!(ev.toe_offs_s, to);
        }
    }

    #[test]
    fn a_wide_window_on_a_long_record_is_linear_not_quadratic() {
        // 400 000 increasing samples with w = 100 000: the window scan took 4·10¹⁰ steps
        // (minutes); the stack pass takes a few ms. A rising ramp has no interior maximum.
        let n = 400_000;
        let time: Vec<f64> = (0..n).map(|i| i as f64 * 1e-6).collect();
        let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
        assert!(local_maxima(&time, &x, 100_000).is_empty());
        // One peak in the middle is found.
        let y: Vec<f64> = (0..n).map(|i| -((i as f64) - 200_000.0).abs()).collect();
        assert_eq!(local_maxima(&time, &y, 100_000).len(), 1);
    }
}
