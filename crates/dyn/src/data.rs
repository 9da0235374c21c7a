//! Per-worker buffers ([`Data`]) and the plain, copyable simulation state ([`State`]).
//!
//! Every algorithm reads `f(&Model, &mut Data, …)`: the buffers are allocated once in
//! [`Data::new`] (including faer's Cholesky scratch), so that a dynamics step allocates
//! nothing. One `Data` per thread or per particle; the [`crate::Model`] is shared.

use crate::error::DynError;
use crate::model::{COORD_NAMES, Model, NB, NJ, NQ};
use crate::solve;

/// Every buffer the kinematics, dynamics and integrators need.
///
/// After [`crate::kinematics`] the kinematic fields hold the values at the last (q, q̇);
/// after [`crate::mass_matrix`] / [`crate::bias_forces`] the dynamic ones.
#[derive(Debug, Clone)]
pub struct Data {
    /// Absolute body angles θ_j (eq. 3.5), rad.
    pub theta: [f64; NB],
    /// Absolute body angular velocities θ̇_j, rad/s.
    pub omega: [f64; NB],
    /// cos θ_j.
    pub(crate) cos: [f64; NB],
    /// sin θ_j.
    pub(crate) sin: [f64; NB],
    /// Joint points (hip centre, right knee, right ankle, left knee, left ankle), world, m.
    pub joint_pos_m: [[f64; 2]; NJ],
    /// Velocities of the joint points, m/s.
    pub joint_vel: [[f64; 2]; NJ],
    /// Accelerations of the joint points at q̈ = 0 (their J̇q̇), m/s².
    pub joint_acc_bias: [[f64; 2]; NJ],
    /// Body COM positions x_j, y_j (the report's x_seg, eq. 3.10), m.
    pub com_pos_m: [[f64; 2]; NB],
    /// Body COM velocities, m/s.
    pub com_vel: [[f64; 2]; NB],
    /// J̇q̇ of each COM (acceleration at q̈ = 0), m/s².
    pub com_acc_bias: [[f64; 2]; NB],
    /// COM Jacobians: `com_jac[j][0]` = ∂x_j/∂q, `com_jac[j][1]` = ∂y_j/∂q (eq. 3.13).
    pub com_jac: [[[f64; NQ]; 2]; NB],
    /// Mass matrix D(q), 9×9 column-major (`d[r + 9 c]`), full symmetric (eq. 3.27).
    pub d: [f64; NQ * NQ],
    /// C(q, q̇) q̇ (eq. 3.27).
    pub cqd: [f64; NQ],
    /// G(q) (eq. 3.19, seven bodies).
    pub g: [f64; NQ],
    /// Generalised accelerations from the last forward dynamics.
    pub qdd: [f64; NQ],
    /// Generalised-force accumulator handed to the force callbacks in a step.
    pub q_force: [f64; NQ],
    /// Cholesky factor of D (lower triangle), column-major.
    pub(crate) llt: [f64; NQ * NQ],
    /// faer scratch for the in-place factorisation.
    pub(crate) stack: solve::Scratch,
}

impl Data {
    /// Allocates every buffer once for `model`.
    pub fn new(_model: &Model) -> Self {
        Data {
            theta: [0.0; NB],
            omega: [0.0; NB],
            cos: [1.0; NB],
            sin: [0.0; NB],
            joint_pos_m: [[0.0; 2]; NJ],
            joint_vel: [[0.0; 2]; NJ],
            joint_acc_bias: [[0.0; 2]; NJ],
            com_pos_m: [[0.0; 2]; NB],
            com_vel: [[0.0; 2]; NB],
            com_acc_bias: [[0.0; 2]; NB],
            com_jac: [[[0.0; NQ]; 2]; NB],
            d: [0.0; NQ * NQ],
            cqd: [0.0; NQ],
            g: [0.0; NQ],
            qdd: [0.0; NQ],
            q_force: [0.0; NQ],
            llt: [0.0; NQ * NQ],
            stack: solve::Scratch::new(),
        }
    }

    /// D(q) as rows (`out[r][c]`), for printing and tests.
    pub fn mass_matrix_rows(&self) -> [[f64; NQ]; NQ] {
        let mut out = [[0.0; NQ]; NQ];
        for (r, row) in out.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = self.d[r + NQ * c];
            }
        }
        out
    }

    /// The report's 14×9 Jacobian J = ∂x_seg/∂qᵀ with rows x_1…x_7, y_1…y_7 (eq. 3.13).
    pub fn com_jacobian_dense(&self) -> [[f64; NQ]; 2 * NB] {
        let mut out = [[0.0; NQ]; 2 * NB];
        for j in 0..NB {
            out[j] = self.com_jac[j][0];
            out[NB + j] = self.com_jac[j][1];
        }
        out
    }
}

/// A snapshot of the simulation: time and generalised positions and velocities (eq. 3.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Time, s.
    pub t: f64,
    /// Generalised coordinates in the report's order, m and rad.
    pub q: [f64; NQ],
    /// Their time derivatives, m/s and rad/s.
    pub qd: [f64; NQ],
}

impl State {
    /// Builds a state from slices, checking their lengths and finiteness.
    pub fn from_slices(t: f64, q: &[f64], qd: &[f64]) -> Result<Self, DynError> {
        let s = State {
            t,
            q: crate::model::to_array("q", q)?,
            qd: crate::model::to_array("qd", qd)?,
        };
        s.check_finite()?;
        Ok(s)
    }

    /// Errors with the first non-finite coordinate or velocity (and the time).
    pub fn check_finite(&self) -> Result<(), DynError> {
        check_finite("q", &self.q, self.t)?;
        check_finite("qd", &self.qd, self.t)
    }
}

/// Errors with the first non-finite entry of `v` (named by its coordinate).
pub fn check_finite(what: &'static str, v: &[f64; NQ], t: f64) -> Result<(), DynError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(DynError::NonFinite {
            what,
            index,
            name: COORD_NAMES[index],
            value: v[index],
            t,
        }),
    }
}
