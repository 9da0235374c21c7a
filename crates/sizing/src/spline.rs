//! OpenSim's `SimmSpline`: the interpolating cubic spline SIMM used for joint translation
//! functions (the knee's tibia translation as a function of the knee angle).
//!
//! The coefficients follow Forsythe, Malcolm & Moler, *Computer Methods for Mathematical
//! Computations* (1977), routine `spline`: a cubic through every knot whose end conditions
//! match the third derivative of the cubic through the first (last) four knots; with 3 knots
//! the end third derivatives are zero, with 2 knots the spline is the straight line. Between
//! knots `s(x) = y_k + b_k dx + c_k dx² + d_k dx³`, `dx = x − x_k`; outside the knots OpenSim
//! extrapolates linearly with the end slope (`SimmSpline::calcValue`). The values are checked
//! against OpenSim 4.6's own `SimmSpline` in `tests/osim.rs`
//! (`fixtures/opensim/knee_spline.json`).

use crate::error::SizingError;

/// A SIMM cubic spline with its precomputed coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct SimmSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl SimmSpline {
    /// Builds the spline through the knots `(x[i], y[i])`; `x` strictly increasing, ≥ 2 knots.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, SizingError> {
        let n = x.len();
        if n < 2 || y.len() != n {
            return Err(SizingError::invalid(
                "SimmSpline",
                format!(
                    "needs ≥ 2 knots with as many y as x values, got {} x and {} y",
                    n,
                    y.len()
                ),
            ));
        }
        if let Some(i) = (1..n).find(|&i| x[i] <= x[i - 1] || !x[i].is_finite()) {
            return Err(SizingError::invalid(
                "SimmSpline",
                format!(
                    "x must be strictly increasing: x[{}] = {} after {}",
                    i,
                    x[i],
                    x[i - 1]
                ),
            ));
        }
        let (b, c, d) = coefficients(&x, &y);
        Ok(Self { x, y, b, c, d })
    }

    /// Value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        let n = self.x.len();
        if t < self.x[0] {
            return self.y[0] + (t - self.x[0]) * self.b[0];
        }
        if t > self.x[n - 1] {
            return self.y[n - 1] + (t - self.x[n - 1]) * self.b[n - 1];
        }
        let k = self.interval(t);
        let dx = t - self.x[k];
        self.y[k] + dx * (self.b[k] + dx * (self.c[k] + dx * self.d[k]))
    }

    /// First derivative at `t`.
    pub fn slope(&self, t: f64) -> f64 {
        let n = self.x.len();
        if t < self.x[0] {
            return self.b[0];
        }
        if t > self.x[n - 1] {
            return self.b[n - 1];
        }
        let k = self.interval(t);
        let dx = t - self.x[k];
        self.b[k] + dx * (2.0 * self.c[k] + 3.0 * dx * self.d[k])
    }

    /// Second derivative at `t`, as OpenSim's `SimmSpline::calcDerivative` of order 2: `2c + 6d·dx`
    /// inside the knots, 0 outside (the linear extrapolation).
    pub fn second_derivative(&self, t: f64) -> f64 {
        let n = self.x.len();
        if t < self.x[0] || t > self.x[n - 1] {
            return 0.0;
        }
        let k = self.interval(t);
        2.0 * self.c[k] + 6.0 * (t - self.x[k]) * self.d[k]
    }

    /// Mean value over the knot range, ∫ s dx / (x_n − x_0) (exact for the cubic pieces).
    pub fn mean(&self) -> f64 {
        let n = self.x.len();
        let mut area = 0.0;
        for k in 0..n - 1 {
            let h = self.x[k + 1] - self.x[k];
            area += h
                * (self.y[k] + h * (self.b[k] / 2.0 + h * (self.c[k] / 3.0 + h * self.d[k] / 4.0)));
        }
        area / (self.x[n - 1] - self.x[0])
    }

    /// Knot abscissae.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    fn interval(&self, t: f64) -> usize {
        let n = self.x.len();
        // Largest k with x[k] ≤ t, at most n − 2.
        match self.x.partition_point(|&xk| xk <= t) {
            0 => 0,
            p => (p - 1).min(n - 2),
        }
    }
}

/// Forsythe–Malcolm–Moler spline coefficients (b, c, d) for knots (x, y).
fn coefficients(x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len();
    let mut b = vec![0.0; n];
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    if n < 3 {
        let s = (y[1] - y[0]) / (x[1] - x[0]);
        b.fill(s);
        return (b, c, d);
    }
    let nm1 = n - 1;
    // Tridiagonal system: d = diagonal-off, b = diagonal, c = right-hand side.
    d[0] = x[1] - x[0];
    c[1] = (y[1] - y[0]) / d[0];
    for i in 1..nm1 {
        d[i] = x[i + 1] - x[i];
        b[i] = 2.0 * (d[i - 1] + d[i]);
        c[i + 1] = (y[i + 1] - y[i]) / d[i];
        c[i] = c[i + 1] - c[i];
    }
    // End conditions: third derivatives from the cubics through the end four knots.
    b[0] = -d[0];
    b[nm1] = -d[n - 2];
    c[0] = 0.0;
    c[nm1] = 0.0;
    if n > 3 {
        c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
        c[nm1] = c[n - 2] / (x[nm1] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
        c[0] = c[0] * d[0] * d[0] / (x[3] - x[0]);
        c[nm1] = -c[nm1] * d[n - 2] * d[n - 2] / (x[nm1] - x[n - 4]);
    }
    // Forward elimination and back substitution.
    for i in 1..n {
        let t = d[i - 1] / b[i - 1];
        b[i] -= t * d[i - 1];
        c[i] -= t * c[i - 1];
    }
    c[nm1] /= b[nm1];
    for i in (0..nm1).rev() {
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    }
    // Polynomial coefficients.
    b[nm1] = (y[nm1] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[nm1]);
    for i in 0..nm1 {
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
        d[i] = (c[i + 1] - c[i]) / d[i];
        c[i] *= 3.0;
    }
    c[nm1] *= 3.0;
    d[nm1] = d[n - 2];
    (b, c, d)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn reproduces_a_cubic_exactly() {
        // The FMM end conditions make the spline exact for any cubic (closed form).
        let f = |x: f64| 0.3 - 1.2 * x + 0.5 * x * x + 0.7 * x * x * x;
        let xs = vec![-2.0, -1.3, -0.2, 0.4, 1.1, 2.5];
        let ys = xs.iter().map(|&x| f(x)).collect();
        let s = SimmSpline::new(xs, ys).unwrap();
        for t in [-1.9, -0.7, 0.0, 0.9, 2.2] {
            assert_relative_eq!(s.value(t), f(t), epsilon = 1e-12);
            let df = -1.2 + t + 2.1 * t * t;
            assert_relative_eq!(s.slope(t), df, epsilon = 1e-11);
        }
    }

    #[test]
    fn first_and_second_derivatives_are_continuous_at_the_knots() {
        // A cubic spline is C² (closed-form property): one-sided limits agree at every
        // interior knot, and every knot is reproduced.
        let xs = vec![-0.8, -0.35, 0.1, 0.42, 0.9, 1.3, 1.95, 2.4];
        let ys = vec![0.012, -0.004, 0.021, 0.035, 0.018, -0.010, 0.006, 0.030];
        let s = SimmSpline::new(xs.clone(), ys.clone()).unwrap();
        let e = 1e-9;
        for (i, (&x, &y)) in xs.iter().zip(&ys).enumerate() {
            assert_relative_eq!(s.value(x), y, epsilon = 1e-15);
            if i == 0 || i == xs.len() - 1 {
                continue;
            }
            assert_relative_eq!(s.slope(x - e), s.slope(x + e), epsilon = 1e-8);
            assert_relative_eq!(
                s.second_derivative(x - e),
                s.second_derivative(x + e),
                epsilon = 1e-6
            );
        }
        // Second derivative against a central difference of the exact slope.
        for t in [-0.5, 0.3, 1.1, 2.2] {
            let h = 1e-6;
            let fd = (s.slope(t + h) - s.slope(t - h)) / (2.0 * h);
            assert_relative_eq!(s.second_derivative(t), fd, epsilon = 1e-6);
        }
        assert_eq!(s.second_derivative(3.0), 0.0);
    }

    #[test]
    fn interpolates_knots_and_rejects_bad_knots() {
        let s = SimmSpline::new(vec![0.0, 1.0, 3.0], vec![1.0, 2.0, 0.0]).unwrap();
        assert_relative_eq!(s.value(1.0), 2.0, epsilon = 1e-14);
        assert_relative_eq!(s.value(3.0), 0.0, epsilon = 1e-14);
        assert!(SimmSpline::new(vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
        assert!(SimmSpline::new(vec![0.0], vec![1.0]).is_err());
    }
}
