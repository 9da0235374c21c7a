//! Summary statistics of a walk, accumulated over the live steps: RMS and peak tracking
//! error per joint (angle and rate, e = q_ref − q), RMS and peak of the residual forces and
//! moment (supported mode), number of steps with a clipped torque per joint.

use crate::pd::NJOINT;
use crate::plant::{SimState, StepInfo};

/// Running sums over the live steps.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TrackingStats {
    n: u64,
    sum_e2: [f64; NJOINT],
    sum_ed2: [f64; NJOINT],
    max_e: [f64; NJOINT],
    sum_res2: [f64; 3],
    max_res: [f64; 3],
    /// Steps in which each joint's torque was clipped.
    pub clipped_steps: [u64; NJOINT],
    sum_loss: f64,
}

impl TrackingStats {
    /// Adds the state reached by one step and what the step applied.
    #[inline]
    pub fn add(&mut self, s: &SimState, info: &StepInfo) {
        self.n += 1;
        for j in 0..NJOINT {
            self.sum_e2[j] += s.e[j] * s.e[j];
            self.sum_ed2[j] += s.ed_measured[j] * s.ed_measured[j];
            self.max_e[j] = self.max_e[j].max(s.e[j].abs());
            if info.clipped_mask & (1 << j) != 0 {
                self.clipped_steps[j] += 1;
            }
        }
        for i in 0..3 {
            let r = info.residual[i];
            self.sum_res2[i] += r * r;
            self.max_res[i] = self.max_res[i].max(r.abs());
        }
        self.sum_loss += info.loss_sample;
    }

    /// Number of steps added.
    pub fn steps(&self) -> u64 {
        self.n
    }

    fn rms(sum: f64, n: u64) -> f64 {
        if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
    }

    /// RMS angle error per joint, rad.
    pub fn rms_error_rad(&self) -> [f64; NJOINT] {
        self.sum_e2.map(|s| Self::rms(s, self.n))
    }

    /// RMS rate error (q̇_ref − q̇) per joint, rad/s.
    pub fn rms_rate_error_radps(&self) -> [f64; NJOINT] {
        self.sum_ed2.map(|s| Self::rms(s, self.n))
    }

    /// Largest |angle error| per joint, rad.
    pub fn max_error_rad(&self) -> [f64; NJOINT] {
        self.max_e
    }

    /// RMS of the residual forces (N) and moment (N·m).
    pub fn rms_residual(&self) -> [f64; 3] {
        self.sum_res2.map(|s| Self::rms(s, self.n))
    }

    /// Peak |residual| forces (N) and moment (N·m).
    pub fn peak_residual(&self) -> [f64; 3] {
        self.max_res
    }

    /// Mean loss sample over the walk (eq. 4.4 over the whole run).
    pub fn mean_loss(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.sum_loss / self.n as f64
        }
    }

    /// Fraction of steps with a clipped torque per joint.
    pub fn clipped_fraction(&self) -> [f64; NJOINT] {
        self.clipped_steps.map(|c| {
            if self.n == 0 {
                0.0
            } else {
                c as f64 / self.n as f64
            }
        })
    }
}
