//! Cholesky factorisation S = L Lᵀ of a symmetric positive definite matrix that keeps its
//! envelope: row r of the lower triangle is nonzero only from column `first[r]` on, and
//!
//! L_rc = (S_rc − Σ_{k = max(first_r, first_c)}^{c−1} L_rk L_ck) / L_cc,
//! L_rr = √(S_rr − Σ_{k = first_r}^{r−1} L_rk²),
//!
//! fills nothing outside it (the envelope or profile method; George & Liu, *Computer
//! Solution of Large Sparse Positive Definite Systems*, 1981, ch. 4). The stride's normal
//! matrix in B-spline coefficients (module [`crate::stride::normal`]) couples knots at most
//! three apart, with the periodic corner: ordered knot by knot, every row's envelope is
//! 4 knots wide except the last three knots' rows, which reach back to column 0. For K knots
//! of 9 coordinates the factorisation costs O(K · 36² + 27² · 9K) instead of (9K)³/3.
//! Stored densely (n × n, row-major), only the envelope is read or written.

/// An n × n symmetric matrix (lower envelope) and, after [`Envelope::factor`], its factor.
#[derive(Debug, Clone)]
pub struct Envelope {
    n: usize,
    first: Vec<usize>,
    a: Vec<f64>,
}

impl Envelope {
    /// A zero matrix with envelope `first` (`first[r] ≤ r`).
    pub fn new(first: Vec<usize>) -> Self {
        let n = first.len();
        debug_assert!(first.iter().enumerate().all(|(r, &f)| f <= r));
        Envelope {
            n,
            first,
            a: vec![0.0; n * n],
        }
    }

    /// Order n.
    pub fn order(&self) -> usize {
        self.n
    }

    /// First column of row `r`'s envelope.
    pub fn first(&self, r: usize) -> usize {
        self.first[r]
    }

    /// Sets every entry to zero.
    pub fn clear(&mut self) {
        self.a.fill(0.0);
    }

    /// Copies `other`'s entries (same envelope).
    pub fn copy_from(&mut self, other: &Envelope) {
        self.a.copy_from_slice(&other.a);
    }

    /// Adds `v` to S[r, c] for c ≤ r (the lower triangle; must lie in the envelope).
    #[inline]
    pub fn add(&mut self, r: usize, c: usize, v: f64) {
        debug_assert!(
            c <= r && c >= self.first[r],
            "({r}, {c}) outside the envelope"
        );
        self.a[r * self.n + c] += v;
    }

    /// S[r, c] for c ≤ r.
    #[inline]
    pub fn get(&self, r: usize, c: usize) -> f64 {
        self.a[r * self.n + c]
    }

    /// Factors in place; `false` if S is not positive definite (or not finite).
    pub fn factor(&mut self) -> bool {
        let n = self.n;
        for r in 0..n {
            let fr = self.first[r];
            for c in fr..=r {
                let k0 = fr.max(self.first[c]);
                let (rr, cr) = (r * n, c * n);
                let mut s = self.a[rr + c];
                for k in k0..c {
                    s -= self.a[rr + k] * self.a[cr + k];
                }
                if c == r {
                    if !(s > 0.0 && s.is_finite()) {
                        return false;
                    }
                    self.a[rr + r] = s.sqrt();
                } else {
                    self.a[rr + c] = s / self.a[cr + c];
                }
            }
        }
        true
    }

    /// Solves L Lᵀ x = b in place (after [`Envelope::factor`]).
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for r in 0..n {
            let row = &self.a[r * n..(r + 1) * n];
            let mut s = b[r];
            for k in self.first[r]..r {
                s -= row[k] * b[k];
            }
            b[r] = s / row[r];
        }
        for r in (0..n).rev() {
            let row = &self.a[r * n..(r + 1) * n];
            let x = b[r] / row[r];
            b[r] = x;
            for k in self.first[r]..r {
                b[k] -= row[k] * x;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn the_envelope_solve_equals_a_dense_cholesky_on_a_cyclic_band() {
        // A cyclic band of half-width 2 on 12 unknowns (the stride's pattern in small), SPD
        // by diagonal dominance; second method: nalgebra's dense Cholesky.
        let n = 12;
        let w = 2;
        let coupled = |r: usize, c: usize| {
            let d = (r + n - c) % n;
            d <= w || d >= n - w
        };
        let first: Vec<usize> = (0..n)
            .map(|r| (0..=r).find(|&c| coupled(r, c)).unwrap_or(r))
            .collect();
        let mut e = Envelope::new(first);
        let mut dense = DMatrix::<f64>::zeros(n, n);
        for r in 0..n {
            for c in 0..=r {
                if coupled(r, c) {
                    let v = if r == c {
                        10.0 + r as f64
                    } else {
                        ((r * 7 + c * 3) % 5) as f64 * 0.4 - 0.8
                    };
                    e.add(r, c, v);
                    dense[(r, c)] = v;
                    dense[(c, r)] = v;
                }
            }
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.9).sin()).collect();
        let want = dense
            .clone()
            .cholesky()
            .expect("spd")
            .solve(&DVector::from_column_slice(&b));
        assert!(e.factor());
        let mut x = b.clone();
        e.solve(&mut x);
        for i in 0..n {
            assert!(
                (x[i] - want[i]).abs() < 1e-13,
                "{i}: {} vs {}",
                x[i],
                want[i]
            );
        }
        // Not positive definite: refused.
        let mut bad = Envelope::new(vec![0, 0]);
        bad.add(0, 0, 1.0);
        bad.add(1, 0, 2.0);
        bad.add(1, 1, 1.0);
        assert!(!bad.factor());
    }
}
