//! Benchmark functions with known optima, their usual search boxes and minimisers.
//!
//! Definitions and boxes as in Surjanovic & Bingham, "Virtual Library of Simulation
//! Experiments: Test Functions and Datasets" (Simon Fraser University, sfu.ca/~ssurjano),
//! and Jamil & Yang, "A literature survey of benchmark functions for global optimisation
//! problems", Int. J. Math. Model. Numer. Optim. 4(2), 2013, doi:10.1504/IJMMNO.2013.055204:
//! - Sphere `Σ xᵢ²` on ±5.12, 0 at 0;
//! - Rosenbrock `Σ 100(xᵢ₊₁ − xᵢ²)² + (1 − xᵢ)²` on ±5, 0 at (1, …, 1), d ≥ 2;
//! - Rastrigin `10d + Σ (xᵢ² − 10 cos 2πxᵢ)` on ±5.12, 0 at 0;
//! - Ackley `−20 exp(−0.2 √(Σxᵢ²/d)) − exp(Σ cos(2πxᵢ)/d) + 20 + e` on ±32.768, 0 at 0;
//! - Himmelblau `(x² + y − 11)² + (x + y² − 7)²` on ±5, 0 at (3, 2) and three more, d = 2;
//! - Styblinski–Tang `½ Σ (xᵢ⁴ − 16xᵢ² + 5xᵢ)` on ±5, −39.16617·d at xᵢ = −2.903534.

use std::f64::consts::{E, PI};
use std::fmt;
use std::str::FromStr;

use crate::{Bounds, PsoError};

/// Styblinski–Tang's minimiser per coordinate (root of 4x³ − 32x + 5 = 0), published value.
pub const STYBLINSKI_TANG_ARGMIN: f64 = -2.903534;
/// Styblinski–Tang's minimum per dimension, published value.
pub const STYBLINSKI_TANG_MIN_PER_DIM: f64 = -39.16617;

/// The four zeros of Himmelblau's function (Himmelblau 1972; coordinates to 6 decimals).
pub const HIMMELBLAU_MINIMA: [[f64; 2]; 4] = [
    [3.0, 2.0],
    [-2.805118, 3.131312],
    [-3.779310, -3.283186],
    [3.584428, -1.848126],
];

/// Σ xᵢ².
pub fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

/// Σ 100(xᵢ₊₁ − xᵢ²)² + (1 − xᵢ)².
pub fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
        .sum()
}

/// 10d + Σ (xᵢ² − 10 cos 2πxᵢ).
pub fn rastrigin(x: &[f64]) -> f64 {
    10.0 * x.len() as f64
        + x.iter()
            .map(|v| v * v - 10.0 * (2.0 * PI * v).cos())
            .sum::<f64>()
}

/// −20 exp(−0.2 √(Σxᵢ²/d)) − exp(Σ cos(2πxᵢ)/d) + 20 + e.
pub fn ackley(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let s2 = x.iter().map(|v| v * v).sum::<f64>() / n;
    let sc = x.iter().map(|v| (2.0 * PI * v).cos()).sum::<f64>() / n;
    -20.0 * (-0.2 * s2.sqrt()).exp() - sc.exp() + 20.0 + E
}

/// (x² + y − 11)² + (x + y² − 7)² of the first two coordinates.
pub fn himmelblau(x: &[f64]) -> f64 {
    let (a, b) = (x[0], x[1]);
    (a * a + b - 11.0).powi(2) + (a + b * b - 7.0).powi(2)
}

/// ½ Σ (xᵢ⁴ − 16xᵢ² + 5xᵢ).
pub fn styblinski_tang(x: &[f64]) -> f64 {
    0.5 * x
        .iter()
        .map(|v| v.powi(4) - 16.0 * v * v + 5.0 * v)
        .sum::<f64>()
}

/// One of the benchmark functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TestFunction {
    /// [`sphere`].
    Sphere,
    /// [`rosenbrock`].
    Rosenbrock,
    /// [`rastrigin`].
    Rastrigin,
    /// [`ackley`].
    Ackley,
    /// [`himmelblau`] (2-D only).
    Himmelblau,
    /// [`styblinski_tang`].
    StyblinskiTang,
}

/// The global minimum of a test function.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// Minimum cost.
    pub cost: f64,
    /// Every global minimiser.
    pub minimizers: Vec<Vec<f64>>,
}

impl TestFunction {
    /// Every function.
    pub const ALL: [TestFunction; 6] = [
        TestFunction::Sphere,
        TestFunction::Rosenbrock,
        TestFunction::Rastrigin,
        TestFunction::Ackley,
        TestFunction::Himmelblau,
        TestFunction::StyblinskiTang,
    ];

    /// Command-line name.
    pub fn name(self) -> &'static str {
        match self {
            TestFunction::Sphere => "sphere",
            TestFunction::Rosenbrock => "rosenbrock",
            TestFunction::Rastrigin => "rastrigin",
            TestFunction::Ackley => "ackley",
            TestFunction::Himmelblau => "himmelblau",
            TestFunction::StyblinskiTang => "styblinski-tang",
        }
    }

    /// The value at `x` (of the dimension accepted by [`TestFunction::check_dim`]).
    pub fn eval(self, x: &[f64]) -> f64 {
        match self {
            TestFunction::Sphere => sphere(x),
            TestFunction::Rosenbrock => rosenbrock(x),
            TestFunction::Rastrigin => rastrigin(x),
            TestFunction::Ackley => ackley(x),
            TestFunction::Himmelblau => himmelblau(x),
            TestFunction::StyblinskiTang => styblinski_tang(x),
        }
    }

    /// Errors when the function is not defined in dimension `dim`.
    pub fn check_dim(self, dim: usize) -> Result<(), PsoError> {
        let (ok, expected) = match self {
            TestFunction::Himmelblau => (dim == 2, "2"),
            TestFunction::Rosenbrock => (dim >= 2, ">= 2"),
            _ => (dim >= 1, ">= 1"),
        };
        if ok {
            Ok(())
        } else {
            Err(PsoError::FunctionDimension {
                function: self.name(),
                dim,
                expected,
            })
        }
    }

    /// The usual search interval `(lo, hi)`, the same in every dimension.
    pub fn default_interval(self) -> (f64, f64) {
        match self {
            TestFunction::Sphere | TestFunction::Rastrigin => (-5.12, 5.12),
            TestFunction::Ackley => (-32.768, 32.768),
            TestFunction::Rosenbrock | TestFunction::Himmelblau | TestFunction::StyblinskiTang => {
                (-5.0, 5.0)
            }
        }
    }

    /// The usual search box in dimension `dim`.
    pub fn bounds(self, dim: usize) -> Result<Bounds, PsoError> {
        self.check_dim(dim)?;
        let (lo, hi) = self.default_interval();
        Bounds::uniform(dim, lo, hi)
    }

    /// The known global minimum in dimension `dim`.
    pub fn optimum(self, dim: usize) -> Result<Optimum, PsoError> {
        self.check_dim(dim)?;
        Ok(match self {
            TestFunction::Sphere | TestFunction::Rastrigin | TestFunction::Ackley => Optimum {
                cost: 0.0,
                minimizers: vec![vec![0.0; dim]],
            },
            TestFunction::Rosenbrock => Optimum {
                cost: 0.0,
                minimizers: vec![vec![1.0; dim]],
            },
            TestFunction::Himmelblau => Optimum {
                cost: 0.0,
                minimizers: HIMMELBLAU_MINIMA.iter().map(|m| m.to_vec()).collect(),
            },
            TestFunction::StyblinskiTang => Optimum {
                cost: STYBLINSKI_TANG_MIN_PER_DIM * dim as f64,
                minimizers: vec![vec![STYBLINSKI_TANG_ARGMIN; dim]],
            },
        })
    }
}

impl fmt::Display for TestFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TestFunction {
    type Err = PsoError;
    fn from_str(s: &str) -> Result<Self, PsoError> {
        TestFunction::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| PsoError::UnknownFunction {
                name: s.to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Central-difference gradient, step 1e-6.
    fn grad(f: TestFunction, x: &[f64]) -> Vec<f64> {
        let h = 1e-6;
        (0..x.len())
            .map(|j| {
                let (mut a, mut b) = (x.to_vec(), x.to_vec());
                a[j] += h;
                b[j] -= h;
                (f.eval(&a) - f.eval(&b)) / (2.0 * h)
            })
            .collect()
    }

    #[test]
    fn published_optima_are_stationary_minima() {
        // Values at the published minimisers equal the published minima, the finite-
        // difference gradient vanishes there (second check independent of the minimum value)
        // and nearby points are higher.
        for f in TestFunction::ALL {
            let dim = if f == TestFunction::Himmelblau { 2 } else { 5 };
            let opt = f.optimum(dim).expect("valid dim");
            for m in &opt.minimizers {
                let tol = if f == TestFunction::StyblinskiTang {
                    1e-4
                } else {
                    1e-9
                };
                assert_relative_eq!(f.eval(m), opt.cost, epsilon = tol);
                for g in grad(f, m) {
                    assert!(g.abs() < 2e-4, "{f}: gradient {g} at {m:?}");
                }
                let mut near = m.clone();
                near[0] += 1e-3;
                assert!(f.eval(&near) > f.eval(m), "{f}");
            }
        }
    }

    #[test]
    fn styblinski_tang_constants_from_the_cubic() {
        // Newton on d/dx (x⁴ − 16x² + 5x)/2 = 2x³ − 16x + 2.5 = 0 from −3.
        let mut x: f64 = -3.0;
        for _ in 0..50 {
            x -= (2.0 * x.powi(3) - 16.0 * x + 2.5) / (6.0 * x * x - 16.0);
        }
        assert_relative_eq!(x, STYBLINSKI_TANG_ARGMIN, epsilon = 1e-6);
        assert_relative_eq!(
            styblinski_tang(&[x]),
            STYBLINSKI_TANG_MIN_PER_DIM,
            epsilon = 1e-5
        );
    }

    #[test]
    fn closed_form_values() {
        // Hand-evaluated: Rastrigin at integer points = Σ x² (cos 2πk = 1); Ackley's e−terms
        // cancel at 0; Rosenbrock at 0 is d − 1.
        assert_relative_eq!(rastrigin(&[1.0, -2.0]), 5.0, epsilon = 1e-12);
        assert_relative_eq!(ackley(&[0.0; 3]), 0.0, epsilon = 1e-14);
        assert_relative_eq!(rosenbrock(&[0.0; 4]), 3.0);
        assert_relative_eq!(himmelblau(&[0.0, 0.0]), 170.0);
        assert!(matches!(
            TestFunction::Himmelblau.bounds(3),
            Err(PsoError::FunctionDimension { dim: 3, .. })
        ));
        assert!(matches!(
            "booth".parse::<TestFunction>(),
            Err(PsoError::UnknownFunction { .. })
        ));
    }
}
