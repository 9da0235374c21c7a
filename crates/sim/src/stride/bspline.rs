//! The local form of the periodic spline correction (module [`crate::stride::basis`]): the
//! same C² periodic cubic splines on K uniform knots written in uniform cubic B-splines,
//!
//! Δ(φ) = Σ_a N_a(φ) c_a,   N_a(φ) = β₃(Kφ − a),   z = A c,   A = circ(1, 4, 1) / 6,
//!
//! (de Boor, *A Practical Guide to Splines*, ch. IX) where z are the node values the solver
//! keeps (Δ(j/K) = z_j) and β₃ the centred cubic B-spline. A sample at φ ∈ [j₀/K, (j₀+1)/K)
//! depends on the four coefficients c_{j₀−1 … j₀+2} only, so the interpolating basis of
//! [`crate::stride::Basis`] is B^z(φ) = N(φ)ᵀ A⁻¹ (dense, decaying by 0.27 per knot) while
//! the B-spline rows are four wide: the Jacobian in c is banded with the periodic corner.
//! A Gauss–Newton step δz in the node values is the step δc = A⁻¹ δz in the coefficients.

use nalgebra::DMatrix;

use crate::error::SimError;

/// The four B-spline weights (value, d/dφ, d²/dφ²) of every sample, and A⁻¹.
#[derive(Debug, Clone)]
pub struct LocalBasis {
    /// Number of knots K.
    pub knots: usize,
    /// Number of samples M.
    pub samples: usize,
    /// Per sample: the first of its four coefficients, j₀ − 1 (mod K).
    first: Vec<usize>,
    /// Per sample: [value, d/dφ, d²/dφ²] × four weights.
    weights: Vec<[[f64; 4]; 3]>,
    /// First column of the circulant A⁻¹ (A⁻¹[a, b] = `ainv[(a − b) mod K]`).
    ainv: Vec<f64>,
}

impl LocalBasis {
    /// The B-spline rows of `knots` (≥ 3) knots at `samples` (≥ 1) uniform phases i/M.
    pub fn new(knots: usize, samples: usize) -> Result<Self, SimError> {
        if knots < 3 || samples == 0 {
            return Err(SimError::BadSetting {
                field: "stride.knots".into(),
                message: format!("need >= 3 knots and >= 1 sample, got {knots} and {samples}"),
            });
        }
        let kf = knots as f64;
        let mut first = Vec::with_capacity(samples);
        let mut weights = Vec::with_capacity(samples);
        for i in 0..samples {
            // φ K = j₀ + u exactly in integers: i K = j₀ M + rest.
            let j0 = i * knots / samples;
            let u = (i * knots - j0 * samples) as f64 / samples as f64;
            let v = 1.0 - u;
            first.push((j0 + knots - 1) % knots);
            weights.push([
                [
                    v * v * v / 6.0,
                    (4.0 - 6.0 * u * u + 3.0 * u * u * u) / 6.0,
                    (4.0 - 6.0 * v * v + 3.0 * v * v * v) / 6.0,
                    u * u * u / 6.0,
                ],
                [
                    -kf * v * v / 2.0,
                    kf * (3.0 * u * u - 4.0 * u) / 2.0,
                    kf * (4.0 * v - 3.0 * v * v) / 2.0,
                    kf * u * u / 2.0,
                ],
                [
                    kf * kf * v,
                    kf * kf * (3.0 * u - 2.0),
                    kf * kf * (3.0 * v - 2.0),
                    kf * kf * u,
                ],
            ]);
        }
        let a = DMatrix::from_fn(knots, knots, |r, c| a_entry(r, c, knots));
        let inv = a
            .cholesky()
            .map(|ch| ch.inverse())
            .ok_or_else(|| SimError::BadSetting {
                field: "stride.knots".into(),
                message: format!("the B-spline collocation matrix of {knots} knots is singular"),
            })?;
        let ainv = (0..knots).map(|r| inv[(r, 0)]).collect();
        Ok(LocalBasis {
            knots,
            samples,
            first,
            weights,
            ainv,
        })
    }

    /// Coefficient index of the `l`-th (0…3) B-spline of sample `i`.
    #[inline]
    pub fn knot(&self, i: usize, l: usize) -> usize {
        (self.first[i] + l) % self.knots
    }

    /// Sample `i`'s weights: [value, d/dφ, d²/dφ²] of its four B-splines.
    #[inline]
    pub fn weights(&self, i: usize) -> &[[f64; 4]; 3] {
        &self.weights[i]
    }

    /// A⁻¹[a, b].
    #[inline]
    pub fn ainv(&self, a: usize, b: usize) -> f64 {
        self.ainv[(a + self.knots - b) % self.knots]
    }

    /// Node values of coefficients: z_j = (c_{j−1} + 4 c_j + c_{j+1}) / 6 (periodic), for
    /// one coordinate; `c(a)` reads coefficient a.
    #[inline]
    pub fn node_value(&self, j: usize, c: impl Fn(usize) -> f64) -> f64 {
        let k = self.knots;
        (c((j + k - 1) % k) + 4.0 * c(j) + c((j + 1) % k)) / 6.0
    }
}

/// A[r, c] = 4/6 on the diagonal, 1/6 on the cyclic neighbours (the B-splines at a knot).
pub fn a_entry(r: usize, c: usize, knots: usize) -> f64 {
    let d = (r + knots - c) % knots;
    if d == 0 {
        4.0 / 6.0
    } else if d == 1 || d == knots - 1 {
        1.0 / 6.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stride::Basis;

    #[test]
    fn the_interpolating_basis_is_the_b_splines_times_a_inverse() {
        // Second method: the interpolating basis built from PeriodicSpline (the spline
        // through each unit vector), against N(φ)ᵀ A⁻¹ from the four local weights.
        for (k, m) in [(8usize, 16usize), (40, 200), (5, 10), (3, 7)] {
            let b = Basis::new(k, m).expect("basis");
            let l = LocalBasis::new(k, m).expect("local");
            for i in 0..m {
                let rows = b.row(i);
                let dense = [rows.0, rows.1, rows.2];
                for (d, row) in dense.iter().enumerate() {
                    let scale = (k * k) as f64;
                    for j in 0..k {
                        let mut v = 0.0;
                        for a in 0..4 {
                            v += l.weights(i)[d][a] * l.ainv(l.knot(i, a), j);
                        }
                        assert!(
                            (v - row[j]).abs() <= 1e-12 * scale,
                            "K {k} sample {i} derivative {d} node {j}: {v} vs {}",
                            row[j]
                        );
                    }
                }
            }
            // A A⁻¹ = I.
            for r in 0..k {
                for c in 0..k {
                    let s: f64 = (0..k).map(|j| a_entry(r, j, k) * l.ainv(j, c)).sum();
                    let e = if r == c { 1.0 } else { 0.0 };
                    assert!((s - e).abs() < 1e-13, "{k}: {r},{c} {s}");
                }
            }
        }
        assert!(LocalBasis::new(2, 4).is_err());
    }
}
