//! Residual actuators of the `supported` mode: a stiff spring-damper on each of the trunk's
//! three coordinates (x_UB, y_UB, q_UB of eq. 3.1) pulling it onto the trunk path of
//! [`crate::Target`], as OpenSim's residual reduction (RRA/CMC) adds pelvis residuals so that
//! joint tracking can be judged on its own (erratum 10):
//!
//! F_i = K_i (b_i,ref − b_i) + D_i (ḃ_i,ref − ḃ_i), i ∈ {x, y, pitch},
//!
//! added to Q[0..3] (N, N, N·m). Defaults: K = 1e6 N/m, 1e5 N·m/rad; D critical for the
//! whole robot's 60 kg on x, y (2√(K m) ≈ 1.55e4 N·s/m) and for the trunk's ≈ 4.2 kg·m²
//! about the hip on the pitch (2√(K I) ≈ 1.3e3 N·m·s/rad). With explicit Euler at 0.1 ms
//! the loop is stable (h·ω ≈ 0.013–0.015, h·D/m ≈ 0.03), and a 590 N weight sags the spring by
//! 0.6 mm.

use crate::error::SimError;

/// Stiffness and damping of the three residual actuators (x, y, pitch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualGains {
    /// Stiffness: N/m, N/m, N·m/rad.
    pub k: [f64; 3],
    /// Damping: N·s/m, N·s/m, N·m·s/rad.
    pub d: [f64; 3],
}

impl Default for ResidualGains {
    fn default() -> Self {
        ResidualGains {
            k: [1e6, 1e6, 1e5],
            d: [1.55e4, 1.55e4, 1.3e3],
        }
    }
}

impl ResidualGains {
    /// Checks every value is finite and ≥ 0.
    pub fn validate(&self) -> Result<(), SimError> {
        for (name, v) in [("k", &self.k), ("d", &self.d)] {
            for (i, x) in v.iter().enumerate() {
                if !(x.is_finite() && *x >= 0.0) {
                    return Err(SimError::BadSetting {
                        field: format!("residual.{name}[{i}]"),
                        message: format!("must be a finite number >= 0, got {x}"),
                    });
                }
            }
        }
        Ok(())
    }
}

/// The residual forces and moment (Q[0..3]) for the trunk state `b`, `bd` and its target.
#[inline]
pub fn residual_force(
    g: &ResidualGains,
    b: &[f64],
    bd: &[f64],
    b_ref: &[f64; 3],
    bd_ref: &[f64; 3],
) -> [f64; 3] {
    let mut f = [0.0; 3];
    for i in 0..3 {
        f[i] = g.k[i] * (b_ref[i] - b[i]) + g.d[i] * (bd_ref[i] - bd[i]);
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn spring_damper_by_hand() {
        // 1e6·(0.8 − 0.7994) + 1.55e4·(0 − (−0.01)) = 600 + 155 = 755 N on y.
        let g = ResidualGains::default();
        let f = residual_force(
            &g,
            &[0.0, 0.7994, 0.0],
            &[0.0, -0.01, 0.0],
            &[0.0, 0.8, 0.0],
            &[0.0; 3],
        );
        assert_relative_eq!(f[1], 755.0, epsilon = 1e-6);
        assert_relative_eq!(f[0], 0.0);
        assert!(
            ResidualGains {
                k: [-1.0, 0.0, 0.0],
                d: [0.0; 3]
            }
            .validate()
            .is_err()
        );
    }
}
