//! A small dense convex quadratic program, solved by the dual active-set method of
//! Goldfarb & Idnani (1983, *Math. Programming* 27:1–33; the algorithm of R's `quadprog`
//! and of Di Gaspero's QuadProg++):
//!
//! minimise ½ xᵀ G x + cᵀ x  subject to  a_i·x = b_i (i < n_eq),  a_i·x ≥ b_i (i ≥ n_eq),
//!
//! with G symmetric positive definite. The method starts from the unconstrained minimum
//! x = −G⁻¹c, adds the equalities, then repeatedly adds the most violated inequality; every
//! iterate is dual feasible (multipliers u ≥ 0 on the active inequalities) and the solution
//! is the first primal-feasible one. The factors are J = L⁻ᵀQ (G = LLᵀ) and the upper
//! triangle R of the active normals Jᵀ N = [R; 0], updated by Givens rotations when a
//! constraint enters or leaves. Everything lives in fixed arrays ([`QP_MAX_N`] unknowns,
//! [`QP_MAX_C`] constraints) so a solve in a control loop never allocates.
//!
//! Used by the whole-body controller of the balanced walk ([`crate::balance::wbc`]).

// Index loops over rows and columns read like the algorithm's matrix notation.
#![allow(clippy::needless_range_loop)]

/// Largest number of unknowns.
pub const QP_MAX_N: usize = 20;
/// Largest number of constraints (equalities and inequalities).
pub const QP_MAX_C: usize = 48;

/// Why a QP has no solution here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum QpError {
    /// G is not positive definite (its Cholesky factor broke down at this pivot).
    #[error("the QP's Hessian is not positive definite (pivot {0})")]
    NotPositiveDefinite(usize),
    /// The constraints cannot all hold (the entering constraint `0` has no dual step).
    #[error("the QP's constraints are infeasible (constraint {0})")]
    Infeasible(usize),
    /// Constraint `0` is linearly dependent on the active ones.
    #[error("the QP's constraint {0} is linearly dependent on the active set")]
    Dependent(usize),
    /// More active-set changes than allowed.
    #[error("the QP did not converge in {0} active-set changes")]
    IterationLimit(usize),
    /// A size is out of range or a value is not finite.
    #[error("the QP is malformed: {0}")]
    Malformed(&'static str),
}

/// The problem (filled by the caller; only the leading `n` × `n` and `n_c` rows are read).
#[derive(Debug, Clone)]
pub struct DenseQp {
    /// Unknowns.
    pub n: usize,
    /// Hessian G, row-major (symmetric positive definite).
    pub g: [[f64; QP_MAX_N]; QP_MAX_N],
    /// Linear term c.
    pub c: [f64; QP_MAX_N],
    /// Constraints in all; the first `n_eq` are equalities.
    pub n_c: usize,
    /// Number of equalities.
    pub n_eq: usize,
    /// Constraint normals a_i.
    pub a: [[f64; QP_MAX_N]; QP_MAX_C],
    /// Right-hand sides b_i.
    pub b: [f64; QP_MAX_C],
}

impl Default for DenseQp {
    fn default() -> Self {
        DenseQp {
            n: 0,
            g: [[0.0; QP_MAX_N]; QP_MAX_N],
            c: [0.0; QP_MAX_N],
            n_c: 0,
            n_eq: 0,
            a: [[0.0; QP_MAX_N]; QP_MAX_C],
            b: [0.0; QP_MAX_C],
        }
    }
}

impl DenseQp {
    /// Clears G, c and the constraints for a problem of `n` unknowns.
    pub fn reset(&mut self, n: usize) {
        self.n = n;
        for r in self.g.iter_mut() {
            *r = [0.0; QP_MAX_N];
        }
        self.c = [0.0; QP_MAX_N];
        self.n_c = 0;
        self.n_eq = 0;
    }

    /// Adds w (rowᵀ x − target)² to the objective (½ xᵀGx + cᵀx up to a constant).
    pub fn add_least_squares(&mut self, row: &[f64; QP_MAX_N], target: f64, w: f64) {
        let n = self.n;
        for i in 0..n {
            if row[i] == 0.0 {
                continue;
            }
            let wi = 2.0 * w * row[i];
            for j in 0..n {
                self.g[i][j] += wi * row[j];
            }
            self.c[i] -= wi * target;
        }
    }

    /// Appends a constraint row·x (= or ≥) b; equalities must come before inequalities.
    pub fn push(&mut self, row: &[f64; QP_MAX_N], b: f64, equality: bool) -> Result<(), QpError> {
        if self.n_c >= QP_MAX_C {
            return Err(QpError::Malformed("too many constraints"));
        }
        if equality {
            if self.n_eq != self.n_c {
                return Err(QpError::Malformed("an equality after an inequality"));
            }
            self.n_eq += 1;
        }
        self.a[self.n_c] = *row;
        self.b[self.n_c] = b;
        self.n_c += 1;
        Ok(())
    }
}

/// The solution and the final active set.
#[derive(Debug, Clone)]
pub struct QpSolution {
    /// The minimiser.
    pub x: [f64; QP_MAX_N],
    /// The minimiser with the equalities only (the first phase; the "demand" without bounds).
    pub x_eq: [f64; QP_MAX_N],
    /// Indices of the active constraints (equalities first).
    pub active: [usize; QP_MAX_N],
    /// Their multipliers (≥ 0 for inequalities).
    pub multiplier: [f64; QP_MAX_N],
    /// Number of active constraints.
    pub n_active: usize,
    /// Inequalities added.
    pub iterations: usize,
}

fn dot(n: usize, a: &[f64; QP_MAX_N], b: &[f64; QP_MAX_N]) -> f64 {
    (0..n).map(|i| a[i] * b[i]).sum()
}

mod factors;
use factors::Factors;

/// Solves the QP (see the module header); at most `max_iter` inequalities are added.
pub fn solve_qp(qp: &DenseQp, max_iter: usize) -> Result<QpSolution, QpError> {
    let n = qp.n;
    if n == 0 || n > QP_MAX_N || qp.n_c > QP_MAX_C || qp.n_eq > qp.n_c || qp.n_eq > n {
        return Err(QpError::Malformed("sizes out of range"));
    }
    // Cholesky G = L Lᵀ.
    let mut l = [[0.0; QP_MAX_N]; QP_MAX_N];
    for i in 0..n {
        for j in 0..=i {
            let mut s = qp.g[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return Err(QpError::NotPositiveDefinite(i));
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    // J = L⁻ᵀ (upper triangular): solve Lᵀ J = I column by column.
    let mut fac = Factors {
        j: [[0.0; QP_MAX_N]; QP_MAX_N],
        r: [[0.0; QP_MAX_N]; QP_MAX_N],
        r_norm: 1.0,
    };
    for col in 0..n {
        for i in (0..=col).rev() {
            let mut s = if i == col { 1.0 } else { 0.0 };
            for m in i + 1..=col {
                s -= l[m][i] * fac.j[m][col];
            }
            fac.j[i][col] = s / l[i][i];
        }
    }
    // Unconstrained minimum x = −G⁻¹c = −J Jᵀ c.
    let mut x = [0.0; QP_MAX_N];
    {
        let mut jc = [0.0; QP_MAX_N];
        fac.jt_times(n, &qp.c, &mut jc);
        for i in 0..n {
            x[i] = -(0..n).map(|k| fac.j[i][k] * jc[k]).sum::<f64>();
        }
    }
    if x[..n].iter().any(|v| !v.is_finite()) {
        return Err(QpError::Malformed("a non-finite value in G or c"));
    }
    let mut active = [0usize; QP_MAX_N + 1];
    let mut u = [0.0; QP_MAX_N + 1];
    let mut iq = 0usize;
    let mut d = [0.0; QP_MAX_N];
    let mut z = [0.0; QP_MAX_N];
    let mut r = [0.0; QP_MAX_N];
    // Equalities: full steps, never dropped.
    for i in 0..qp.n_eq {
        let np = &qp.a[i];
        fac.jt_times(n, np, &mut d);
        fac.steps(n, iq, &d, &mut z, &mut r);
        let zn = dot(n, &z, np);
        let t2 = if dot(n, &z, &z) > f64::EPSILON {
            (qp.b[i] - dot(n, np, &x)) / zn
        } else {
            0.0
        };
        for k in 0..n {
            x[k] += t2 * z[k];
        }
        u[iq] = t2;
        for k in 0..iq {
            u[k] -= t2 * r[k];
        }
        active[iq] = i;
        if !fac.add(n, &mut iq, &mut d) {
            return Err(QpError::Dependent(i));
        }
    }
    let x_eq = x;
    let mut inactive = [true; QP_MAX_C];
    let scale_b = qp.b[..qp.n_c].iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let tol = 1e-10 * scale_b;
    let mut iterations = 0;
    loop {
        // Most violated inactive inequality.
        let mut ip = usize::MAX;
        let mut ss = -tol;
        for i in qp.n_eq..qp.n_c {
            if inactive[i] {
                let s = dot(n, &qp.a[i], &x) - qp.b[i];
                if s < ss {
                    ss = s;
                    ip = i;
                }
            }
        }
        if ip == usize::MAX {
            break;
        }
        if !ss.is_finite() {
            return Err(QpError::Malformed("a non-finite value in a constraint"));
        }
        iterations += 1;
        if iterations > max_iter {
            return Err(QpError::IterationLimit(max_iter));
        }
        let np = &qp.a[ip];
        u[iq] = 0.0;
        active[iq] = ip;
        loop {
            fac.jt_times(n, np, &mut d);
            fac.steps(n, iq, &d, &mut z, &mut r);
            // Partial (dual) step: the first active inequality whose multiplier reaches 0.
            let mut t1 = f64::INFINITY;
            let mut drop_at = usize::MAX;
            for k in qp.n_eq..iq {
                if r[k] > 0.0 {
                    let tk = u[k] / r[k];
                    if tk < t1 {
                        t1 = tk;
                        drop_at = k;
                    }
                }
            }
            // Full (primal) step.
            let t2 = if dot(n, &z, &z) > f64::EPSILON {
                -ss / dot(n, &z, np)
            } else {
                f64::INFINITY
            };
            let t = t1.min(t2);
            if !t.is_finite() {
                return Err(QpError::Infeasible(ip));
            }
            if !t2.is_finite() {
                for k in 0..iq {
                    u[k] -= t * r[k];
                }
                u[iq] += t;
                inactive[active[drop_at]] = true;
                fac.delete(n, &mut iq, drop_at, &mut active, &mut u);
                continue;
            }
            for k in 0..n {
                x[k] += t * z[k];
            }
            for k in 0..iq {
                u[k] -= t * r[k];
            }
            u[iq] += t;
            if t2 <= t1 {
                if !fac.add(n, &mut iq, &mut d) {
                    return Err(QpError::Dependent(ip));
                }
                inactive[ip] = false;
                break;
            }
            inactive[active[drop_at]] = true;
            fac.delete(n, &mut iq, drop_at, &mut active, &mut u);
            ss = dot(n, np, &x) - qp.b[ip];
        }
    }
    let mut sol = QpSolution {
        x,
        x_eq,
        active: [0; QP_MAX_N],
        multiplier: [0.0; QP_MAX_N],
        n_active: iq,
        iterations,
    };
    sol.active[..iq].copy_from_slice(&active[..iq]);
    sol.multiplier[..iq].copy_from_slice(&u[..iq]);
    Ok(sol)
}

#[cfg(test)]
mod tests;
