//! Time-normalised gait cycles: each stride [t_hs, t_next_hs] resampled at
//! t_k = t_hs + (k/(N−1))·(t_next_hs − t_hs), k = 0…N−1 (N = 101: 0…100 % of the cycle) by
//! linear interpolation; mean and sample standard deviation over strides at each k.

use crate::deriv::derivatives;
use crate::error::GaitError;
use crate::events::Stride;
use crate::table::{interpolate_hermite, interpolate_linear};

/// Points of a normalised cycle (0, 1, …, 100 %).
pub const CYCLE_POINTS: usize = 101;

/// Mean ± SD of a signal over strides, at `points` evenly spaced fractions of the cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct MeanCycle {
    /// Mean at each point.
    pub mean: Vec<f64>,
    /// Sample standard deviation at each point.
    pub sd: Vec<f64>,
    /// Number of strides averaged.
    pub n_strides: usize,
}

impl MeanCycle {
    /// Cycle fraction (0…1) of point k.
    pub fn fraction(&self, k: usize) -> f64 {
        k as f64 / (self.mean.len().max(2) - 1) as f64
    }
}

/// One interval of `(time, x)` resampled at `points` evenly spaced instants.
pub fn normalise_interval(
    time: &[f64],
    x: &[f64],
    start_s: f64,
    end_s: f64,
    points: usize,
) -> Vec<f64> {
    (0..points)
        .map(|k| {
            let u = k as f64 / (points.max(2) - 1) as f64;
            interpolate_linear(time, x, start_s + u * (end_s - start_s))
        })
        .collect()
}

/// One interval resampled smoothly: `x` is low-passed at `cutoff_hz` (zero lag) and
/// interpolated by cubic Hermite with its filtered derivative, so the normalised curve has
/// no slope kinks at the original samples (a spline through it then gives smooth q̇, q̈).
pub fn normalise_interval_smooth(
    time: &[f64],
    x: &[f64],
    cutoff_hz: f64,
    start_s: f64,
    end_s: f64,
    points: usize,
) -> Result<Vec<f64>, GaitError> {
    let n = time.len();
    if n < 4 {
        return Err(GaitError::TooFewRows {
            origin: "signal".into(),
            what: "smooth normalisation".into(),
            needed: 4,
            found: n,
        });
    }
    let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
    let d = derivatives(x, dt, cutoff_hz)?;
    Ok((0..points)
        .map(|k| {
            let u = k as f64 / (points.max(2) - 1) as f64;
            interpolate_hermite(time, &d.q, &d.qd, start_s + u * (end_s - start_s))
        })
        .collect())
}

/// Strides that lie inside the record `[time[0], time[last]]`.
pub fn strides_within(time: &[f64], strides: &[Stride]) -> Vec<Stride> {
    match (time.first(), time.last()) {
        (Some(&a), Some(&b)) => strides
            .iter()
            .copied()
            .filter(|s| s.start_s >= a && s.end_s <= b)
            .collect(),
        _ => Vec::new(),
    }
}

/// Mean and SD over the strides inside the record; errors with fewer than two strides.
/// `what` names the signal in the error.
pub fn mean_cycle(
    time: &[f64],
    x: &[f64],
    strides: &[Stride],
    points: usize,
    what: &str,
) -> Result<MeanCycle, GaitError> {
    let inside = strides_within(time, strides);
    if inside.len() < 2 {
        return Err(GaitError::TooFewStrides {
            what: format!("mean cycle of {what}"),
            found: inside.len(),
            needed: 2,
        });
    }
    let cycles: Vec<Vec<f64>> = inside
        .iter()
        .map(|s| normalise_interval(time, x, s.start_s, s.end_s, points))
        .collect();
    Ok(mean_sd_of(&cycles))
}

/// Mean and sample SD, point by point, of equally long curves (at least one).
pub fn mean_sd_of(curves: &[Vec<f64>]) -> MeanCycle {
    let n = curves.len();
    let points = curves.first().map_or(0, Vec::len);
    let mut mean = vec![0.0; points];
    let mut sd = vec![0.0; points];
    for k in 0..points {
        let m = curves.iter().map(|c| c[k]).sum::<f64>() / n as f64;
        mean[k] = m;
        if n > 1 {
            sd[k] =
                (curves.iter().map(|c| (c[k] - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        }
    }
    MeanCycle {
        mean,
        sd,
        n_strides: n,
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn mean_of_two_shifted_ramps() {
        let time: Vec<f64> = (0..=300).map(|i| i as f64 * 0.01).collect();
        let x: Vec<f64> = time.iter().map(|t| t % 1.0).collect();
        let s = [
            Stride {
                start_s: 0.0,
                end_s: 0.999,
                toe_off_s: None,
            },
            Stride {
                start_s: 1.0,
                end_s: 1.999,
                toe_off_s: None,
            },
        ];
        let m = mean_cycle(&time, &x, &s, 101, "ramp").unwrap();
        assert_eq!(m.n_strides, 2);
        assert_relative_eq!(m.mean[50], 0.4995, epsilon = 1e-9);
        assert_relative_eq!(m.sd[50], 0.0, epsilon = 1e-9);
        let e = mean_cycle(&time, &x, &s[..1], 101, "ramp")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("1 complete stride") && e.contains("at least 2"),
            "{e}"
        );
    }
}
