//! Periodic cubic-spline basis over one stride: a correction Δ(φ) = Σ_j B_j(φ) z_j with
//! B_j the C² periodic cubic spline through the unit vector e_j on K uniform knots
//! (`biped_gait::PeriodicSpline`, Numerical Recipes §3.3 with periodic ends). The spline is
//! linear in its node values, so the matrices B (value), B′ (d/dφ) and B″ (d²/dφ²) at the
//! sample phases give every sample's correction and its phase derivatives as
//! matrix–vector products; with φ = t/T, Δ̇ = B′z/T and Δ̈ = B″z/T².

use biped_gait::PeriodicSpline;

use crate::error::SimError;

/// B, B′, B″ at `samples` uniform phases i/M, each row-major M × K.
#[derive(Debug, Clone)]
pub struct Basis {
    /// Number of knots K.
    pub knots: usize,
    /// Number of sample phases M.
    pub samples: usize,
    /// Values, row-major M × K.
    pub value: Vec<f64>,
    /// d/dφ, row-major M × K.
    pub d1: Vec<f64>,
    /// d²/dφ², row-major M × K.
    pub d2: Vec<f64>,
}

impl Basis {
    /// The basis of `knots` (≥ 3) knots at `samples` (≥ 1) phases.
    pub fn new(knots: usize, samples: usize) -> Result<Self, SimError> {
        if knots < 3 || samples == 0 {
            return Err(SimError::BadSetting {
                field: "stride.knots".into(),
                message: format!("need >= 3 knots and >= 1 sample, got {knots} and {samples}"),
            });
        }
        let mut value = vec![0.0; samples * knots];
        let mut d1 = vec![0.0; samples * knots];
        let mut d2 = vec![0.0; samples * knots];
        let mut e = vec![0.0; knots];
        for j in 0..knots {
            e.fill(0.0);
            e[j] = 1.0;
            let s = PeriodicSpline::new(&e)?;
            for i in 0..samples {
                let [v, d, dd] = s.eval(i as f64 / samples as f64);
                value[i * knots + j] = v;
                d1[i * knots + j] = d;
                d2[i * knots + j] = dd;
            }
        }
        Ok(Basis {
            knots,
            samples,
            value,
            d1,
            d2,
        })
    }

    /// Row `i` of (B, B′, B″).
    #[inline]
    pub fn row(&self, i: usize) -> (&[f64], &[f64], &[f64]) {
        let r = i * self.knots..(i + 1) * self.knots;
        (&self.value[r.clone()], &self.d1[r.clone()], &self.d2[r])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_reproduces_a_spline_through_given_nodes() {
        // A spline is linear in its nodes: Σ_j y_j B_j must equal the spline through y
        // (second method: the spline built directly), to round-off.
        let k = 12;
        let y: Vec<f64> = (0..k)
            .map(|j| (0.7 * j as f64).sin() + 0.1 * j as f64)
            .collect();
        let b = Basis::new(k, 37).expect("basis");
        let s = PeriodicSpline::new(&y).expect("spline");
        for i in 0..b.samples {
            let (v, d, dd) = b.row(i);
            let direct = s.eval(i as f64 / b.samples as f64);
            let dot = |r: &[f64]| r.iter().zip(&y).map(|(a, c)| a * c).sum::<f64>();
            // Two evaluations of one linear map: they differ by round-off, ≈ 1e-15 times the
            // size of each derivative (values O(1), d/dφ O(K), d²/dφ² O(K²) with K = 12).
            approx::assert_abs_diff_eq!(dot(v), direct[0], epsilon = 1e-12);
            approx::assert_abs_diff_eq!(dot(d), direct[1], epsilon = 1e-9);
            approx::assert_abs_diff_eq!(dot(dd), direct[2], epsilon = 1e-6);
        }
        // Partition of unity: the constant 1 through every node is the constant 1.
        for i in 0..b.samples {
            let (v, d, _) = b.row(i);
            approx::assert_abs_diff_eq!(v.iter().sum::<f64>(), 1.0, epsilon = 1e-12);
            approx::assert_abs_diff_eq!(d.iter().sum::<f64>(), 0.0, epsilon = 1e-9);
        }
        assert!(Basis::new(2, 10).is_err());
    }
}
