//! Small dense and banded linear solves for the spline fits ([`crate::gcv_spline`]):
//! Gauss–Jordan inversion of a k × k matrix and Gaussian elimination with partial pivoting of a
//! band matrix (kl sub- and ku super-diagonals, LAPACK `gbsv`'s storage idea: each row keeps
//! room for the kl extra super-diagonals that row exchanges fill in; Golub & Van Loan, *Matrix
//! Computations*, 4th ed., §4.3.5).

/// Inverse of a small dense matrix (row-major k × k) by Gauss–Jordan with partial pivoting.
pub(crate) fn invert_small(a: &[f64], k: usize) -> Option<Vec<f64>> {
    let mut m = a.to_vec();
    let mut inv: Vec<f64> = (0..k * k)
        .map(|i| f64::from(u8::from(i / k == i % k)))
        .collect();
    for c in 0..k {
        let p = (c..k).max_by(|&i, &j| m[i * k + c].abs().total_cmp(&m[j * k + c].abs()))?;
        if m[p * k + c].abs() < 1e-300 {
            return None;
        }
        for j in 0..k {
            m.swap(c * k + j, p * k + j);
            inv.swap(c * k + j, p * k + j);
        }
        let d = m[c * k + c];
        for j in 0..k {
            m[c * k + j] /= d;
            inv[c * k + j] /= d;
        }
        for i in (0..k).filter(|&i| i != c) {
            let f = m[i * k + c];
            for j in 0..k {
                m[i * k + j] -= f * m[c * k + j];
                inv[i * k + j] -= f * inv[c * k + j];
            }
        }
    }
    Some(inv)
}

/// A band matrix (kl sub-, ku super-diagonals) with room for the fill of row pivoting.
pub(crate) struct Band {
    n: usize,
    kl: usize,
    ku: usize,
    width: usize,
    data: Vec<f64>,
}

impl Band {
    pub(crate) fn new(n: usize, kl: usize, ku: usize) -> Self {
        let width = 2 * kl + ku + 1;
        Band {
            n,
            kl,
            ku,
            width,
            data: vec![0.0; n * width],
        }
    }

    /// Storage index of (row, col); row r holds columns r − kl … r + kl + ku.
    fn at(&self, r: usize, c: usize) -> usize {
        r * self.width + (c + self.kl - r)
    }

    pub(crate) fn add(&mut self, r: usize, c: usize, v: f64) {
        let i = self.at(r, c);
        self.data[i] += v;
    }

    /// Solves A x = b (Gaussian elimination, partial pivoting); None if singular.
    pub(crate) fn solve(mut self, mut b: Vec<f64>) -> Option<Vec<f64>> {
        let n = self.n;
        let reach = self.kl + self.ku;
        for j in 0..n {
            let last = (j + self.kl).min(n - 1);
            let p = (j..=last).max_by(|&a, &c| {
                self.data[self.at(a, j)]
                    .abs()
                    .total_cmp(&self.data[self.at(c, j)].abs())
            })?;
            let hi = (j + reach).min(n - 1);
            if p != j {
                for c in j..=hi {
                    let (x, y) = (self.at(j, c), self.at(p, c));
                    self.data.swap(x, y);
                }
                b.swap(j, p);
            }
            let piv = self.data[self.at(j, j)];
            if piv.is_nan() || piv.abs() <= 1e-300 {
                return None;
            }
            for r in (j + 1)..=last {
                let f = self.data[self.at(r, j)] / piv;
                if f == 0.0 {
                    continue;
                }
                for c in j..=hi {
                    let v = self.data[self.at(j, c)];
                    let i = self.at(r, c);
                    self.data[i] -= f * v;
                }
                b[r] -= f * b[j];
            }
        }
        let mut x = vec![0.0; n];
        for j in (0..n).rev() {
            let hi = (j + reach).min(n - 1);
            let mut v = b[j];
            for (c, xc) in x.iter().enumerate().take(hi + 1).skip(j + 1) {
                v -= self.data[self.at(j, c)] * xc;
            }
            x[j] = v / self.data[self.at(j, j)];
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn band_solve_equals_the_known_solution_and_needs_pivoting() {
        // A pentadiagonal system whose first pivot is 0 (partial pivoting must swap rows);
        // b = A x for a known x.
        let n = 9;
        let (kl, ku) = (2, 2);
        let entry = |r: usize, c: usize| -> f64 {
            if r == 0 && c == 0 {
                0.0
            } else if r == c {
                3.0 + r as f64
            } else {
                1.0 / (1.0 + (r as f64 - c as f64).abs())
                    * if (r + c).is_multiple_of(2) { 1.0 } else { -1.0 }
            }
        };
        let x: Vec<f64> = (0..n).map(|i| 0.5 - 0.3 * i as f64).collect();
        let mut a = Band::new(n, kl, ku);
        let mut b = vec![0.0; n];
        for (r, br) in b.iter_mut().enumerate() {
            let cols = r.saturating_sub(kl)..=(r + ku).min(n - 1);
            for (c, xc) in x
                .iter()
                .enumerate()
                .take(*cols.end() + 1)
                .skip(*cols.start())
            {
                a.add(r, c, entry(r, c));
                *br += entry(r, c) * xc;
            }
        }
        let got = a.solve(b).unwrap();
        for (g, e) in got.iter().zip(&x) {
            assert!((g - e).abs() < 1e-12, "{g} vs {e}");
        }
        assert!(Band::new(2, 1, 1).solve(vec![1.0, 1.0]).is_none());
    }

    #[test]
    fn inverse_times_matrix_is_identity() {
        let a = [2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 4.0];
        let inv = invert_small(&a, 3).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let v: f64 = (0..3).map(|k| a[i * 3 + k] * inv[k * 3 + j]).sum();
                assert!((v - f64::from(u8::from(i == j))).abs() < 1e-14);
            }
        }
        assert!(invert_small(&[1.0, 2.0, 2.0, 4.0], 2).is_none());
    }
}
