//! Forward and inverse dynamics of the planar robot (report eq. 3.26):
//! q̈ = D⁻¹ (Q − C q̇ − G) and Q = D q̈ + C q̇ + G, with Q = τ_joint + J_GRFᵀ F_GRF
//! (eq. 3.20–3.24) supplied by the caller.

use crate::data::Data;
use crate::error::DynError;
use crate::kinematics::kinematics;
use crate::model::{Model, NQ};
use crate::solve;

/// Kinematics, D, C q̇ and G at (q, q̇), all written into `data`.
pub fn compute_terms(model: &Model, data: &mut Data, q: &[f64; NQ], qd: &[f64; NQ]) {
    kinematics(model, data, q, qd);
    crate::composite::composite_terms(model, data);
}

/// Solves D q̈ = Q − C q̇ − G with the D, C q̇, G already in `data` (after
/// [`compute_terms`]); the result is returned and kept in `data.qdd`.
pub fn solve_accelerations(
    model: &Model,
    data: &mut Data,
    q_gen: &[f64; NQ],
) -> Result<[f64; NQ], DynError> {
    let mut rhs = [0.0; NQ];
    for i in 0..NQ {
        rhs[i] = q_gen[i] - data.cqd[i] - data.g[i];
    }
    match model.solver {
        solve::Solver::Faer => {
            solve::cholesky_solve_in_place(&data.d, &mut data.llt, &mut rhs, &mut data.stack)
        }
        solve::Solver::TreeLtl => solve::tree_ltl_solve_in_place(&data.d, &mut data.llt, &mut rhs),
    }
    .map_err(|pivot| DynError::NotPositiveDefinite { pivot, t: 0.0 })?;
    data.qdd = rhs;
    Ok(rhs)
}

/// Forward dynamics: q̈ for generalised forces `q_gen` (eq. 3.26). Errors if D is not
/// positive definite (a non-finite q). Allocates nothing.
pub fn forward_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64; NQ],
    qd: &[f64; NQ],
    q_gen: &[f64; NQ],
) -> Result<[f64; NQ], DynError> {
    compute_terms(model, data, q, qd);
    solve_accelerations(model, data, q_gen)
}

/// Inverse dynamics: the generalised forces Q = D q̈ + C q̇ + G that produce `qdd`
/// (eq. 3.26). Q[0..3] are the forces and moment on the trunk that would be needed: zero
/// only when the motion is consistent with a free floating base.
pub fn inverse_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64; NQ],
    qd: &[f64; NQ],
    qdd: &[f64; NQ],
) -> [f64; NQ] {
    compute_terms(model, data, q, qd);
    let mut out = [0.0; NQ];
    for (r, o) in out.iter_mut().enumerate() {
        let mut s = data.cqd[r] + data.g[r];
        for (c, a) in qdd.iter().enumerate() {
            s += data.d[r + NQ * c] * a;
        }
        *o = s;
    }
    out
}

/// The joint-torque vector τ_joint = [0, 0, 0, τ_rh, τ_rk, τ_ra, τ_lh, τ_lk, τ_la]
/// (eq. 3.20) from six joint torques (N·m, report order).
pub fn joint_torque_vector(tau6: &[f64; 6]) -> [f64; NQ] {
    let mut out = [0.0; NQ];
    out[3..].copy_from_slice(tau6);
    out
}
