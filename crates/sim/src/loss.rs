//! The tracking loss of report eq. 4.4 over the six tracked joints (errata 5: the report sums
//! j = 1…7, there are six):
//!
//! f(t_s) = (1/t_s) Σ_{t=0…t_s} ( α √(Σ_j e_j²(t)) + β √(Σ_j ė_j²(t)) ).
//!
//! With samples every step h the sum times h over t_s is the time average, so we compute
//! f = (1/N) Σ_k (α ‖e_k‖ + β ‖ė_k‖) over the N samples of a window (the literal "(1/t_s) Σ"
//! without h is the same number × 1/h, which changes no ranking of the swarm).
//!
//! The report gives no α, β. Defaults: α = 1 (1/rad), β = 0.1 (s/rad): the joint rates of
//! the gait are about 2π·0.9 Hz ≈ 6 times the angle amplitudes, so β = 0.1 weights a
//! velocity error about half as much as the matching angle error.

use crate::error::SimError;
use crate::pd::NJOINT;

/// Default α of eq. 4.4 (1/rad).
pub const DEFAULT_ALPHA: f64 = 1.0;
/// Default β of eq. 4.4 (s/rad).
pub const DEFAULT_BETA: f64 = 0.1;

/// The weights α (angle) and β (rate) of eq. 4.4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LossWeights {
    /// Weight of the angle-error norm, 1/rad.
    pub alpha: f64,
    /// Weight of the rate-error norm, s/rad.
    pub beta: f64,
}

impl Default for LossWeights {
    fn default() -> Self {
        LossWeights {
            alpha: DEFAULT_ALPHA,
            beta: DEFAULT_BETA,
        }
    }
}

impl LossWeights {
    /// Checks that α, β are finite and ≥ 0 and not both zero.
    pub fn validate(&self) -> Result<(), SimError> {
        for (field, v) in [("loss.alpha", self.alpha), ("loss.beta", self.beta)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SimError::BadSetting {
                    field: field.into(),
                    message: format!("must be a finite number >= 0, got {v}"),
                });
            }
        }
        if self.alpha == 0.0 && self.beta == 0.0 {
            return Err(SimError::BadSetting {
                field: "loss.alpha, loss.beta".into(),
                message: "at least one weight must be > 0 (the report's eq. 4.4 uses both)".into(),
            });
        }
        Ok(())
    }
}

/// One term of the sum of eq. 4.4: α ‖e‖ + β ‖ė‖ at one instant.
#[inline]
pub fn loss_sample(w: &LossWeights, e: &[f64; NJOINT], ed: &[f64; NJOINT]) -> f64 {
    let mut se = 0.0;
    let mut sd = 0.0;
    for j in 0..NJOINT {
        se += e[j] * e[j];
        sd += ed[j] * ed[j];
    }
    w.alpha * se.sqrt() + w.beta * sd.sqrt()
}

/// Running mean of eq. 4.4's samples over a window.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LossAccumulator {
    sum: f64,
    n: usize,
}

impl LossAccumulator {
    /// Adds one sample.
    #[inline]
    pub fn add(&mut self, w: &LossWeights, e: &[f64; NJOINT], ed: &[f64; NJOINT]) {
        self.sum += loss_sample(w, e, ed);
        self.n += 1;
    }

    /// Number of samples so far.
    pub fn samples(&self) -> usize {
        self.n
    }

    /// f of eq. 4.4 (the mean of the samples); `+∞` before any sample.
    pub fn value(&self) -> f64 {
        if self.n == 0 {
            f64::INFINITY
        } else {
            self.sum / self.n as f64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn loss_on_a_hand_computed_case() {
        // ‖(0.3, 0.4, 0, …)‖ = 0.5 and ‖(0, 0, 1.2, 0, 0.5, 0)‖ = 1.3 (3-4-5 and 5-12-13
        // triangles); α = 2, β = 0.1: 2·0.5 + 0.1·1.3 = 1.13.
        let w = LossWeights {
            alpha: 2.0,
            beta: 0.1,
        };
        let e = [0.3, 0.4, 0.0, 0.0, 0.0, 0.0];
        let ed = [0.0, 0.0, 1.2, 0.0, 0.5, 0.0];
        assert_relative_eq!(loss_sample(&w, &e, &ed), 1.13, epsilon = 1e-14);
        // Mean of two samples: 1.13 and 0 → 0.565.
        let mut acc = LossAccumulator::default();
        assert!(acc.value().is_infinite());
        acc.add(&w, &e, &ed);
        acc.add(&w, &[0.0; 6], &[0.0; 6]);
        assert_eq!(acc.samples(), 2);
        assert_relative_eq!(acc.value(), 0.565, epsilon = 1e-14);
    }

    #[test]
    fn six_joints_not_seven() {
        // Erratum 5: a unit error on each of the six joints gives √6, not √7.
        let w = LossWeights {
            alpha: 1.0,
            beta: 0.0,
        };
        assert_relative_eq!(
            loss_sample(&w, &[1.0; 6], &[9.0; 6]),
            6f64.sqrt(),
            epsilon = 1e-15
        );
    }

    #[test]
    fn bad_weights_are_refused() {
        assert!(
            LossWeights {
                alpha: -1.0,
                beta: 0.1
            }
            .validate()
            .is_err()
        );
        assert!(
            LossWeights {
                alpha: 0.0,
                beta: 0.0
            }
            .validate()
            .is_err()
        );
        assert!(
            LossWeights {
                alpha: f64::NAN,
                beta: 0.1
            }
            .validate()
            .is_err()
        );
        // The report's weights (eq. 4.4: α = 1, β = 0.1) are valid and stay the default.
        let d = LossWeights::default();
        assert_eq!((d.alpha, d.beta), (1.0, 0.1));
        if let Err(e) = d.validate() {
            panic!("the report's weights are refused: {e}");
        }
    }
}
