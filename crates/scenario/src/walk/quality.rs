//! Measures of a free walk a robot engineer asks for beyond speed and tracking (issue 22):
//!
//! - **Torque smoothness**: each joint's share of torque power above 25 Hz, from the
//!   one-sided periodogram of τ − mean over [settling time, end]: |X_k|² of the discrete
//!   Fourier transform (radix-2, the record zero-padded to a power of two, no window), share =
//!   Σ_{f_k > 25 Hz} |X_k|² / Σ_{k ≥ 1} |X_k|² over k = 1…N/2 (by Parseval, the fraction of the
//!   signal's variance above 25 Hz).
//! - **Swing-foot clearance**: in each swing (the controller's stance leg constant), the
//!   largest height above the ground of the swing foot's lower sphere bottom; the smallest of
//!   those over the swings after the settling time (how close a step came to scuffing).
//! - **Joint ranges**: each joint's largest excursion beyond the robot's range over the whole
//!   walk (0 within).

use biped_sim::Workspace;
use biped_sim::balance::{BalanceStep, Walker, WalkerState};

/// The frequency above which torque power counts as rough, Hz.
pub const SMOOTH_CUTOFF_HZ: f64 = 25.0;

/// Streaming accumulators of the measures (module header).
#[derive(Debug, Clone, Default)]
pub struct Quality {
    tau: [Vec<f64>; 6],
    dt_s: f64,
    swing_max_m: f64,
    swing_leg: Option<usize>,
    clearances_m: Vec<f64>,
    range_excess_rad: [f64; 6],
}

impl Quality {
    /// Empty, for a walk with step `dt_s` of `steps` steps (reserves the torque records).
    pub fn new(dt_s: f64, steps: usize) -> Self {
        Quality {
            tau: std::array::from_fn(|_| Vec::with_capacity(steps)),
            dt_s,
            swing_max_m: f64::NEG_INFINITY,
            ..Quality::default()
        }
    }

    /// Counts one step's joint angles against the ranges (every step of the walk).
    pub fn push_ranges(&mut self, w: &Walker, s: &WalkerState) {
        for j in 0..6 {
            let (lo, hi) = w.joint_ranges[j];
            let q = s.dyn_state.q[3 + j];
            let over = (q - hi).max(lo - q).max(0.0);
            self.range_excess_rad[j] = self.range_excess_rad[j].max(over);
        }
    }

    /// Counts one step after the settling time (torques, clearance).
    pub fn push(&mut self, s: &WalkerState, i: &BalanceStep, ws: &Workspace) {
        for j in 0..6 {
            self.tau[j].push(i.alloc.tau[j]);
        }
        let swing = 1 - s.stance;
        if self.swing_leg != Some(swing) {
            if self.swing_leg.is_some() && self.swing_max_m.is_finite() {
                self.clearances_m.push(self.swing_max_m);
            }
            self.swing_leg = Some(swing);
            self.swing_max_m = f64::NEG_INFINITY;
        }
        let [heel, toe] = [
            &ws.contact.spheres[2 * swing],
            &ws.contact.spheres[2 * swing + 1],
        ];
        // depth = radius − centre height: the sphere bottom's height is −depth.
        let lowest = (-heel.depth_m).min(-toe.depth_m);
        self.swing_max_m = self.swing_max_m.max(lowest);
    }

    /// Each joint's share of torque power above [`SMOOTH_CUTOFF_HZ`] (module header).
    pub fn power_share_above_cutoff(&self) -> [Option<f64>; 6] {
        std::array::from_fn(|j| power_share_above(&self.tau[j], self.dt_s, SMOOTH_CUTOFF_HZ))
    }

    /// The smallest per-swing clearance, m (none before two swings were seen).
    pub fn min_swing_clearance_m(&self) -> Option<f64> {
        self.clearances_m.iter().copied().reduce(f64::min)
    }

    /// Each joint's largest excursion beyond its range, rad.
    pub fn range_excess_rad(&self) -> [f64; 6] {
        self.range_excess_rad
    }
}

/// The share of the power of `x − mean` above `cutoff_hz`, sampled every `dt_s` (module
/// header); `None` for fewer than 4 samples or no variance.
pub fn power_share_above(x: &[f64], dt_s: f64, cutoff_hz: f64) -> Option<f64> {
    if x.len() < 4 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let n = x.len().next_power_of_two();
    let mut re: Vec<f64> = x.iter().map(|v| v - mean).collect();
    re.resize(n, 0.0);
    let mut im = vec![0.0; n];
    fft(&mut re, &mut im);
    let (mut total, mut above) = (0.0, 0.0);
    for k in 1..=n / 2 {
        let p = re[k] * re[k] + im[k] * im[k];
        total += p;
        if k as f64 / (n as f64 * dt_s) > cutoff_hz {
            above += p;
        }
    }
    (total > 0.0).then(|| above / total)
}

/// In-place iterative radix-2 Cooley–Tukey FFT (length a power of two).
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -2.0 * std::f64::consts::PI / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let tr = re[b] * c - im[b] * s;
                let ti = re[b] * s + im[b] * c;
                re[b] = re[a] - tr;
                im[b] = im[a] - ti;
                re[a] += tr;
                im[a] += ti;
            }
        }
        len <<= 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_tones_split_their_power_by_the_closed_form() {
        // 1.0 · sin(2π 5 t) + 0.5 · sin(2π 50 t) at 1024 Hz over 1 s (whole periods, on the
        // bins): power ∝ amplitude², so 0.25 / 1.25 = 0.2 lies above 25 Hz.
        let fs = 1024.0;
        let x: Vec<f64> = (0..1024)
            .map(|i| {
                let t = i as f64 / fs;
                (2.0 * std::f64::consts::PI * 5.0 * t).sin()
                    + 0.5 * (2.0 * std::f64::consts::PI * 50.0 * t).sin()
            })
            .collect();
        let s = power_share_above(&x, 1.0 / fs, 25.0).expect("share");
        approx::assert_relative_eq!(s, 0.2, epsilon = 1e-12);
        // A constant has no variance; a slow tone none above the cutoff.
        assert!(power_share_above(&[3.0; 64], 1e-3, 25.0).is_none());
        let slow: Vec<f64> = (0..1024).map(|i| (i as f64 / 100.0).sin()).collect();
        assert!(power_share_above(&slow, 1e-3, 25.0).expect("slow") < 0.01);
    }

    #[test]
    fn the_fft_obeys_parseval() {
        // Σ|X_k|² = N Σ x² for any signal (a second method for the transform).
        let x: Vec<f64> = (0..256).map(|i| ((i * 37 % 101) as f64).sqrt()).collect();
        let (mut re, mut im) = (x.clone(), vec![0.0; 256]);
        fft(&mut re, &mut im);
        let lhs: f64 = re.iter().zip(&im).map(|(a, b)| a * a + b * b).sum();
        let rhs: f64 = 256.0 * x.iter().map(|v| v * v).sum::<f64>();
        approx::assert_relative_eq!(lhs, rhs, max_relative = 1e-12);
    }
}
