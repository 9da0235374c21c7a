//! Zero-lag low-pass filter, as OpenSim prepares coordinates for inverse dynamics
//! (`Storage::pad`, `Signal::Pad`, `Signal::LowpassIIR`; see
//! `shared/reference/opensim-id-notes.md`):
//!
//! 1. pad by ⌊n/2⌋ samples at each end with a reflected and negated copy about the end
//!    value, s = 2·x_end − x_mirror (keeps value and slope continuous at the ends);
//! 2. a 3rd-order Butterworth low-pass by the bilinear transform with pre-warping,
//!    ω_a = tan(π f_c T): y_i = Σ_k a_k x_{i−k} + Σ_{k≥1} b_k y_{i−k} with
//!    a = ω_a³ (1, 3, 3, 1)/D, b = (3 + 2ω_a − 2ω_a² − 3ω_a³, −3 + 2ω_a + 2ω_a² − 3ω_a³,
//!    1 − 2ω_a + 2ω_a² − ω_a³)/D, D = 1 + 2ω_a + 2ω_a² + ω_a³; the first 3 samples of each
//!    pass are copied;
//! 3. run forward, reverse, run again, reverse back (zero phase; steady-state amplitude
//!    gain 1/(1 + (tan(π f T)/ω_a)⁶));
//! 4. drop the padding.

use crate::error::GaitError;

/// Default cutoff (Hz): OpenSim's ID setup for this trial (report §4.2 data).
pub const DEFAULT_CUTOFF_HZ: f64 = 6.0;

/// Coefficients of the 3rd-order Butterworth low-pass (OpenSim `Signal::LowpassIIR`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth3 {
    /// Feed-forward coefficients a₀…a₃.
    pub a: [f64; 4],
    /// Feedback coefficients b₁…b₃ (index 0 unused, = 1).
    pub b: [f64; 4],
}

impl Butterworth3 {
    /// Designs the filter for cutoff `fc_hz` at sampling interval `dt_s`.
    pub fn new(fc_hz: f64, dt_s: f64) -> Result<Self, GaitError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(GaitError::InvalidParameter {
                name: "sampling interval dt_s".into(),
                value: dt_s,
                expected: "a finite interval > 0 s".into(),
            });
        }
        if !(fc_hz.is_finite() && fc_hz > 0.0 && fc_hz < 0.5 / dt_s) {
            return Err(GaitError::InvalidParameter {
                name: "cutoff_hz".into(),
                value: fc_hz,
                expected: format!(
                    "a cutoff in (0, {:.3}) Hz (below half the sampling rate)",
                    0.5 / dt_s
                ),
            });
        }
        let wa = (std::f64::consts::PI * fc_hz * dt_s).tan();
        let (wa2, wa3) = (wa * wa, wa * wa * wa);
        let d = 1.0 + 2.0 * wa + 2.0 * wa2 + wa3;
        Ok(Butterworth3 {
            a: [wa3 / d, 3.0 * wa3 / d, 3.0 * wa3 / d, wa3 / d],
            b: [
                1.0,
                (3.0 + 2.0 * wa - 2.0 * wa2 - 3.0 * wa3) / d,
                (-3.0 + 2.0 * wa + 2.0 * wa2 - 3.0 * wa3) / d,
                (1.0 - 2.0 * wa + 2.0 * wa2 - wa3) / d,
            ],
        })
    }

    /// One causal pass `x → y` (first three samples copied), as OpenSim does.
    pub fn pass(&self, x: &[f64], y: &mut [f64]) {
        let n = x.len().min(y.len());
        let [a0, a1, a2, a3] = self.a;
        let [_, b1, b2, b3] = self.b;
        let k = n.min(3);
        y[..k].copy_from_slice(&x[..k]);
        for i in 3..n {
            y[i] = a0 * x[i]
                + a1 * x[i - 1]
                + a2 * x[i - 2]
                + a3 * x[i - 3]
                + b1 * y[i - 1]
                + b2 * y[i - 2]
                + b3 * y[i - 3];
        }
    }

    /// Steady-state amplitude gain of the forward–backward filter at `f_hz`.
    pub fn filtfilt_gain(fc_hz: f64, dt_s: f64, f_hz: f64) -> f64 {
        let r = (std::f64::consts::PI * f_hz * dt_s).tan()
            / (std::f64::consts::PI * fc_hz * dt_s).tan();
        1.0 / (1.0 + r.powi(6))
    }
}

/// Reusable buffers of [`lowpass_filtfilt_into`] (no allocation once sized).
#[derive(Debug, Clone, Default)]
pub struct FilterWorkspace {
    padded: Vec<f64>,
    tmp: Vec<f64>,
}

impl FilterWorkspace {
    /// The padded, filtered record of the last [`lowpass_filtfilt_padded`] call.
    pub fn padded_signal(&self) -> &[f64] {
        &self.padded
    }
}

/// Pads `x` by `pad` samples at each end, s = 2·x_end − x_mirror (OpenSim `Signal::Pad`).
pub fn pad_reflect_negate(x: &[f64], pad: usize, out: &mut Vec<f64>) {
    let n = x.len();
    out.clear();
    if n == 0 {
        return;
    }
    let pad = pad.min(n - 1);
    let (x0, xn) = (x[0], x[n - 1]);
    out.extend((0..pad).map(|i| 2.0 * x0 - x[pad - i]));
    out.extend_from_slice(x);
    out.extend((0..pad).map(|k| 2.0 * xn - x[n - 2 - k]));
}

/// Zero-lag filtered copy of `x` padded by ⌊n/2⌋ at each end; the padded, filtered record
/// is left in the workspace (`padded`), `out` gets the unpadded part. Returns the pad.
pub fn lowpass_filtfilt_padded(
    x: &[f64],
    dt_s: f64,
    cutoff_hz: f64,
    ws: &mut FilterWorkspace,
) -> Result<usize, GaitError> {
    let f = Butterworth3::new(cutoff_hz, dt_s)?;
    if x.len() < 4 {
        return Err(GaitError::TooFewRows {
            origin: "signal".into(),
            what: "the low-pass filter".into(),
            needed: 4,
            found: x.len(),
        });
    }
    let pad = (x.len() / 2).min(x.len() - 1);
    pad_reflect_negate(x, pad, &mut ws.tmp);
    ws.padded.resize(ws.tmp.len(), 0.0);
    f.pass(&ws.tmp, &mut ws.padded);
    ws.padded.reverse();
    f.pass(&ws.padded, &mut ws.tmp);
    ws.tmp.reverse();
    std::mem::swap(&mut ws.padded, &mut ws.tmp);
    if let Some(v) = ws.padded.iter().copied().find(|v| !v.is_finite()) {
        return Err(GaitError::NonFiniteResult {
            what: format!("low-pass filter ({} samples)", x.len()),
            value: v,
        });
    }
    Ok(pad)
}

/// Zero-lag Butterworth low-pass into `out` (resized to `x.len()`).
pub fn lowpass_filtfilt_into(
    x: &[f64],
    dt_s: f64,
    cutoff_hz: f64,
    ws: &mut FilterWorkspace,
    out: &mut Vec<f64>,
) -> Result<(), GaitError> {
    let pad = lowpass_filtfilt_padded(x, dt_s, cutoff_hz, ws)?;
    out.clear();
    out.extend_from_slice(&ws.padded[pad..pad + x.len()]);
    Ok(())
}

/// Zero-lag Butterworth low-pass of `x` sampled every `dt_s`, cutoff `cutoff_hz`
/// (OpenSim's padding and `LowpassIIR`, see the module header).
pub fn lowpass_filtfilt(x: &[f64], dt_s: f64, cutoff_hz: f64) -> Result<Vec<f64>, GaitError> {
    let mut ws = FilterWorkspace::default();
    let mut out = Vec::with_capacity(x.len());
    lowpass_filtfilt_into(x, dt_s, cutoff_hz, &mut ws, &mut out)?;
    Ok(out)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn dc_gain_is_one_and_constant_passes() {
        // Closed form: Σa / (1 − Σb) = 1 for a low-pass.
        let f = Butterworth3::new(6.0, 1.0 / 60.0).unwrap();
        let sa: f64 = f.a.iter().sum();
        let sb: f64 = f.b[1..].iter().sum();
        assert_relative_eq!(sa / (1.0 - sb), 1.0, epsilon = 1e-12);
        let y = lowpass_filtfilt(&[2.5; 50], 1.0 / 60.0, 6.0).unwrap();
        for v in y {
            assert_relative_eq!(v, 2.5, epsilon = 1e-12);
        }
    }

    #[test]
    fn linear_ramp_is_preserved_by_the_odd_padding() {
        // Reflect–negate padding extends a line as the same line, and a zero-phase
        // low-pass with unit DC gain passes a line unchanged (closed form).
        let x: Vec<f64> = (0..120).map(|i| 0.3 + 0.01 * i as f64).collect();
        let y = lowpass_filtfilt(&x, 1.0 / 60.0, 6.0).unwrap();
        for (a, b) in x.iter().zip(&y) {
            assert_relative_eq!(a, b, epsilon = 1e-9);
        }
    }

    #[test]
    fn sine_gain_matches_the_closed_form() {
        // Steady-state gain of the forward–backward bilinear Butterworth:
        // 1/(1 + (tan(πfT)/tan(πf_cT))⁶); checked mid-record, far from the ends.
        let dt = 1.0 / 600.0;
        for &f in &[3.0, 6.0, 9.0] {
            let x: Vec<f64> = (0..6000)
                .map(|i| (2.0 * std::f64::consts::PI * f * i as f64 * dt).sin())
                .collect();
            let y = lowpass_filtfilt(&x, dt, 6.0).unwrap();
            let g = Butterworth3::filtfilt_gain(6.0, dt, f);
            for i in 2500..3500 {
                assert_relative_eq!(y[i], g * x[i], epsilon = 1e-6);
            }
        }
        assert_relative_eq!(
            Butterworth3::filtfilt_gain(6.0, dt, 6.0),
            0.5,
            epsilon = 1e-12
        );
    }

    #[test]
    fn rejects_cutoff_above_nyquist() {
        let e = lowpass_filtfilt(&[0.0; 10], 1.0 / 60.0, 40.0).unwrap_err();
        assert!(
            e.to_string().contains("below half the sampling rate"),
            "{e}"
        );
    }
}
