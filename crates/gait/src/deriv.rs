//! Smooth first and second time derivatives of a sampled coordinate (report Fig. 4.2 shows
//! how noisy raw finite-difference velocities are).
//!
//! Method: the zero-lag Butterworth of [`crate::filter`] is applied to the record padded by
//! ⌊n/2⌋ at each end (OpenSim's preparation); the **fourth-order central differences**
//! q̇_i = (q_{i−2} − 8q_{i−1} + 8q_{i+1} − q_{i+2})/(12h) and
//! q̈_i = (−q_{i−2} + 16q_{i−1} − 30q_i + 16q_{i+1} − q_{i+2})/(12h²) are taken on the
//! padded, filtered record, so the ends of the original record need no one-sided stencil.
//! Truncation error (ωh)⁴/30 relative, 2·10⁻⁵ for 2 Hz at 60 Hz. OpenSim instead fits a
//! quintic GCV spline to the filtered data; on smooth filtered data both agree to that order.

use crate::error::GaitError;
use crate::filter::{FilterWorkspace, lowpass_filtfilt_padded};

/// A filtered coordinate and its first two derivatives, on the input's time grid.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Derivatives {
    /// Filtered value.
    pub q: Vec<f64>,
    /// First derivative (unit/s).
    pub qd: Vec<f64>,
    /// Second derivative (unit/s²).
    pub qdd: Vec<f64>,
}

/// Low-passes `x` (cutoff `cutoff_hz`) and returns value, first and second derivative.
pub fn derivatives(x: &[f64], dt_s: f64, cutoff_hz: f64) -> Result<Derivatives, GaitError> {
    let mut ws = FilterWorkspace::default();
    let mut out = Derivatives::default();
    derivatives_into(x, dt_s, cutoff_hz, &mut ws, &mut out)?;
    Ok(out)
}

/// As [`derivatives`], reusing buffers.
pub fn derivatives_into(
    x: &[f64],
    dt_s: f64,
    cutoff_hz: f64,
    ws: &mut FilterWorkspace,
    out: &mut Derivatives,
) -> Result<(), GaitError> {
    let pad = lowpass_filtfilt_padded(x, dt_s, cutoff_hz, ws)?;
    let p = ws.padded_signal();
    let n = x.len();
    out.q.clear();
    out.qd.clear();
    out.qdd.clear();
    let h = dt_s;
    for k in 0..n {
        let i = pad + k;
        // With pad ≥ 2 the stencil stays inside the padded record; at the very ends of a
        // short record fall back to second-order differences.
        let q = p[i];
        let (qd, qdd) = if i >= 2 && i + 2 < p.len() {
            (
                (p[i - 2] - 8.0 * p[i - 1] + 8.0 * p[i + 1] - p[i + 2]) / (12.0 * h),
                (-p[i - 2] + 16.0 * p[i - 1] - 30.0 * q + 16.0 * p[i + 1] - p[i + 2])
                    / (12.0 * h * h),
            )
        } else {
            let (a, b) = (p[i.saturating_sub(1)], p[(i + 1).min(p.len() - 1)]);
            ((b - a) / (2.0 * h), (b - 2.0 * q + a) / (h * h))
        };
        out.q.push(q);
        out.qd.push(qd);
        out.qdd.push(qdd);
    }
    if let Some(v) = [&out.q, &out.qd, &out.qdd]
        .into_iter()
        .flatten()
        .copied()
        .find(|v| !v.is_finite())
    {
        return Err(GaitError::NonFiniteResult {
            what: format!("filtered derivatives (dt = {dt_s:e} s, {n} samples)"),
            value: v,
        });
    }
    Ok(())
}

/// Raw central-difference derivative (one-sided at the ends), without filtering: what the
/// report's Fig. 4.2 plots as measured velocity.
pub fn central_difference(x: &[f64], dt_s: f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| match (i, n) {
            (_, 0 | 1) => 0.0,
            (0, _) => (x[1] - x[0]) / dt_s,
            (i, n) if i == n - 1 => (x[n - 1] - x[n - 2]) / dt_s,
            (i, _) => (x[i + 1] - x[i - 1]) / (2.0 * dt_s),
        })
        .collect()
}
