//! OpenSim's `GCVSpline` as it evaluates in a model: the interpolating **natural spline of odd
//! degree 2m − 1** (m = `half_order` 1…4: linear, cubic, quintic, heptic) through the knots.
//!
//! Source: OpenSim 4.6 `GCVSpline::createSimTKFunction` fits `SimTK::SplineFitter::
//! fitFromErrorVariance(degree, x, y, error_variance)`, i.e. Woltring's GCVSPL (Advances in
//! Engineering Software 8(2), 1986, `gcvspl.c`) in mode 3 with unit weights; with the default
//! `error_variance` 0 GCVSPL "calculates an interpolating spline". A natural spline of degree
//! 2m − 1 is C^(2m−2) at the knots, its derivatives m … 2m − 2 vanish at the end knots, and
//! beyond them it continues as the polynomial of degree m − 1 with the end knot's derivatives
//! 0 … m − 1 (`splder`: a constant for m = 1, the end tangent for m = 2). The `<weights>` and
//! `<coefficients>` of the XML do not change it (OpenSim refits with unit weights). A smoothing
//! spline (`error_variance` ≠ 0) is not this function and is refused by the reader.
//!
//! Construction (ours, not GCVSPL's B-spline algorithm): on each interval the spline is the
//! Hermite polynomial of degree 2m − 1 fixed by the derivatives 0 … m − 1 at its two knots; the
//! unknown derivatives 1 … m − 1 at every knot solve the banded linear system of continuity of
//! derivatives m … 2m − 2 at the interior knots and their zero value at the two ends (Gaussian
//! elimination with partial pivoting in band storage; abscissae normalised by the mean knot
//! spacing). Checked against closed forms here and against OpenSim 4.6's own values in
//! `tests/osim_functions.rs`.

use crate::band::{Band, invert_small};
use crate::error::SizingError;

/// An interpolating natural spline of degree 2m − 1.
#[derive(Debug, Clone, PartialEq)]
pub struct GcvSpline {
    m: usize,
    x0: f64,
    scale: f64,
    /// Normalised knots u = (x − x0)/scale.
    u: Vec<f64>,
    /// Derivatives 0 … m − 1 with respect to u at every knot, row-major (n × m).
    d: Vec<f64>,
    /// Inverse of the m × m system giving a polynomial's upper coefficients.
    ainv: Vec<f64>,
}

/// j!/(j − k)! (0 when k > j).
fn falling(j: usize, k: usize) -> f64 {
    if k > j {
        return 0.0;
    }
    ((j - k + 1)..=j).map(|v| v as f64).product()
}

impl GcvSpline {
    /// The spline of half order `m` (degree 2m − 1, m in 1…4) through `(x[i], y[i])`; `x`
    /// strictly increasing with at least 2m knots (GCVSPL's requirement).
    pub fn new(m: usize, x: &[f64], y: &[f64]) -> Result<Self, SizingError> {
        let n = x.len();
        let bad = |msg: String| SizingError::invalid("GCVSpline", msg);
        if !(1..=4).contains(&m) {
            return Err(bad(format!("half_order must be 1, 2, 3 or 4, got {m}")));
        }
        if y.len() != n || n < 2 * m {
            return Err(bad(format!(
                "needs at least {} knots (2 × half_order) and as many y as x, got {n} x and {} y",
                2 * m,
                y.len()
            )));
        }
        if let Some(v) = x.iter().chain(y).find(|v| !v.is_finite()) {
            return Err(bad(format!("knots must be finite numbers, found {v}")));
        }
        if let Some(i) = (1..n).find(|&i| x[i] <= x[i - 1]) {
            return Err(bad(format!(
                "x must be strictly increasing: x[{i}] = {} after {}",
                x[i],
                x[i - 1]
            )));
        }
        let x0 = x[0];
        let scale = (x[n - 1] - x0) / (n - 1) as f64;
        let u: Vec<f64> = x.iter().map(|&v| (v - x0) / scale).collect();
        // A[k][c] = P(m + c, k): conditions at t = 1 on the upper coefficients.
        let mut a = vec![0.0; m * m];
        for k in 0..m {
            for c in 0..m {
                a[k * m + c] = falling(m + c, k);
            }
        }
        let ainv =
            invert_small(&a, m).ok_or_else(|| bad("internal: singular Hermite system".into()))?;
        let mut s = GcvSpline {
            m,
            x0,
            scale,
            u,
            d: vec![0.0; n * m],
            ainv,
        };
        for (i, &yi) in y.iter().enumerate() {
            s.d[i * m] = yi;
        }
        if m > 1 {
            s.solve_derivatives()
                .ok_or_else(|| bad("the knots give a singular spline system".into()))?;
        }
        Ok(s)
    }

    /// Degree 2m − 1.
    pub fn degree(&self) -> usize {
        2 * self.m - 1
    }

    /// Polynomial coefficients a_0 … a_{2m−1} of interval i in t = (u − u_i)/h.
    fn coefficients(&self, i: usize, left: &[f64], right: &[f64]) -> [f64; 8] {
        let m = self.m;
        let h = self.u[i + 1] - self.u[i];
        let mut a = [0.0; 8];
        let mut fact = 1.0;
        for k in 0..m {
            if k > 0 {
                fact *= k as f64;
            }
            a[k] = h.powi(k as i32) * left[k] / fact;
        }
        for c in 0..m {
            let mut v = 0.0;
            for (k, rk) in right.iter().enumerate().take(m) {
                let mut rhs = h.powi(k as i32) * rk;
                for (j, aj) in a.iter().enumerate().take(m) {
                    rhs -= aj * falling(j, k);
                }
                v += self.ainv[c * m + k] * rhs;
            }
            a[m + c] = v;
        }
        a
    }

    /// Derivative r (in u) of the polynomial with coefficients `a` at t on an interval of h.
    fn poly_derivative(&self, a: &[f64; 8], r: usize, t: f64, h: f64) -> f64 {
        let top = 2 * self.m - 1;
        let mut v = 0.0;
        for j in (r..=top).rev() {
            v = v * t + a[j] * falling(j, r);
        }
        v / h.powi(r as i32)
    }

    /// Solves for the derivatives 1 … m − 1 at every knot (module header).
    fn solve_derivatives(&mut self) -> Option<()> {
        let (m, n) = (self.m, self.u.len());
        let w = m - 1;
        let size = n * w;
        let band = 2 * m - 3;
        let mut sys = Band::new(size, band, band);
        let mut rhs = vec![0.0; size];
        // Weight of data component `c` (knot side, derivative k) in derivative r at t.
        let unit = |s: &Self, i: usize, side: usize, k: usize, r: usize, t: f64| {
            let mut l = [0.0; 4];
            let mut rt = [0.0; 4];
            if side == 0 {
                l[k] = 1.0
            } else {
                rt[k] = 1.0
            }
            let a = s.coefficients(i, &l[..m], &rt[..m]);
            s.poly_derivative(&a, r, t, s.u[i + 1] - s.u[i])
        };
        for knot in 0..n {
            for r in m..=(2 * m - 2) {
                let row = knot * w + (r - m);
                // (interval, t, sign): the left interval at t = 1, the right one at t = 0.
                let mut parts = Vec::with_capacity(2);
                if knot > 0 {
                    parts.push((knot - 1, 1.0, 1.0));
                }
                if knot + 1 < n {
                    parts.push((knot, 0.0, -1.0));
                }
                for (iv, t, sign) in parts {
                    for side in 0..2 {
                        let kn = iv + side;
                        for k in 0..m {
                            let wgt = sign * unit(self, iv, side, k, r, t);
                            if k == 0 {
                                rhs[row] -= wgt * self.d[kn * m];
                            } else {
                                sys.add(row, kn * w + k - 1, wgt);
                            }
                        }
                    }
                }
            }
        }
        let sol = sys.solve(rhs)?;
        for knot in 0..n {
            for k in 1..m {
                self.d[knot * m + k] = sol[knot * w + k - 1];
            }
        }
        Some(())
    }

    /// Derivative of order `r` (0: the value) at `x`, as SimTK's `splder` gives it.
    pub fn derivative(&self, r: usize, x: f64) -> f64 {
        let (m, n) = (self.m, self.u.len());
        let u = (x - self.x0) / self.scale;
        let per = self.scale.powi(r as i32);
        if u < self.u[0] || u > self.u[n - 1] {
            // The natural continuation: Taylor polynomial of degree m − 1 at the end knot.
            let (k0, uk) = if u < self.u[0] {
                (0, self.u[0])
            } else {
                (n - 1, self.u[n - 1])
            };
            let dx = u - uk;
            let mut v = 0.0;
            let mut fact = 1.0;
            for k in r..m {
                if k > r {
                    fact *= (k - r) as f64;
                }
                v += self.d[k0 * m + k] * dx.powi((k - r) as i32) / fact;
            }
            return v / per;
        }
        let i = match self.u.partition_point(|&v| v <= u) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let a = self.coefficients(
            i,
            &self.d[i * m..(i + 1) * m],
            &self.d[(i + 1) * m..(i + 2) * m],
        );
        let h = self.u[i + 1] - self.u[i];
        self.poly_derivative(&a, r, (u - self.u[i]) / h, h) / per
    }

    /// Value at `x`.
    pub fn value(&self, x: f64) -> f64 {
        self.derivative(0, x)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const X: [f64; 8] = [-0.8, -0.35, 0.1, 0.42, 0.9, 1.3, 1.95, 2.4];
    const Y: [f64; 8] = [0.012, -0.004, 0.021, 0.035, 0.018, -0.010, 0.006, 0.030];

    #[test]
    fn interpolates_and_is_smooth_to_order_2m_minus_2_with_natural_ends() {
        // Closed-form properties of the natural spline of degree 2m − 1 (module header).
        for m in 1..=4 {
            let s = GcvSpline::new(m, &X, &Y).unwrap();
            for (x, y) in X.iter().zip(Y) {
                assert_relative_eq!(s.value(*x), y, epsilon = 1e-13);
            }
            let e = 1e-9;
            for &x in &X[1..7] {
                for r in 0..=(2 * m - 2) {
                    let (l, rr) = (s.derivative(r, x - e), s.derivative(r, x + e));
                    let size = 1.0 + l.abs();
                    assert!(
                        (l - rr).abs() < 1e-5 * size,
                        "m {m} r {r} at {x}: {l} vs {rr}"
                    );
                }
            }
            for r in m..=(2 * m - 2) {
                assert!(
                    s.derivative(r, X[0]).abs() < 1e-8,
                    "m {m}: d{r} at the start"
                );
                assert!(s.derivative(r, X[7]).abs() < 1e-8, "m {m}: d{r} at the end");
                assert_eq!(s.derivative(r, X[7] + 0.5), 0.0);
            }
        }
    }

    #[test]
    fn reproduces_polynomials_of_degree_below_m() {
        // A natural spline of half order m is exact for polynomials of degree ≤ m − 1.
        let p = |x: f64| 0.4 - 1.1 * x + 0.7 * x * x;
        let y: Vec<f64> = X.iter().map(|&x| p(x)).collect();
        let s = GcvSpline::new(3, &X, &y).unwrap();
        for t in [-1.5, -0.6, 0.3, 1.0, 2.2, 3.0] {
            assert_relative_eq!(s.value(t), p(t), epsilon = 1e-11);
            assert_relative_eq!(s.derivative(1, t), -1.1 + 1.4 * t, epsilon = 1e-10);
            assert_relative_eq!(s.derivative(2, t), 1.4, epsilon = 1e-8);
        }
    }

    #[test]
    fn natural_cubic_of_three_equal_intervals_has_the_textbook_moments() {
        // Natural cubic spline, knots 0, h, 2h, 3h: with M0 = M3 = 0 the moments solve
        // 4M1 + M2 = 6(y0 − 2y1 + y2)/h², M1 + 4M2 = 6(y1 − 2y2 + y3)/h².
        let h = 0.5;
        let x = [0.0, h, 2.0 * h, 3.0 * h];
        let y = [0.3, -0.2, 0.6, 0.1];
        let s = GcvSpline::new(2, &x, &y).unwrap();
        let r1 = 6.0 * (y[0] - 2.0 * y[1] + y[2]) / (h * h);
        let r2 = 6.0 * (y[1] - 2.0 * y[2] + y[3]) / (h * h);
        let m1 = (4.0 * r1 - r2) / 15.0;
        let m2 = (4.0 * r2 - r1) / 15.0;
        assert_relative_eq!(s.derivative(2, h), m1, epsilon = 1e-11);
        assert_relative_eq!(s.derivative(2, 2.0 * h), m2, epsilon = 1e-11);
        // Linear continuation beyond the ends with the end slope; constant for degree 1.
        assert_relative_eq!(
            s.value(-0.2),
            y[0] - 0.2 * s.derivative(1, 0.0),
            epsilon = 1e-12
        );
        let lin = GcvSpline::new(1, &x, &y).unwrap();
        assert_eq!(lin.value(-1.0), y[0]);
        assert_relative_eq!(lin.value(0.25), 0.05, epsilon = 1e-14);
    }

    #[test]
    fn refuses_bad_knots() {
        assert!(GcvSpline::new(3, &X[..5], &Y[..5]).is_err());
        assert!(GcvSpline::new(0, &X, &Y).is_err());
        assert!(GcvSpline::new(5, &X, &Y).is_err());
        let mut x = X;
        x[4] = x[3];
        assert!(GcvSpline::new(2, &x, &Y).is_err());
        x[4] = f64::NAN;
        assert!(GcvSpline::new(2, &x, &Y).is_err());
        assert!(GcvSpline::new(2, &X, &Y[..7]).is_err());
    }
}
