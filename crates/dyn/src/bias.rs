//! The bias forces C(q, q̇)q̇ = Jᵀ M (J̇q̇) and G(q) = J_yᵀ (m_j g) (report eq. 3.17–3.19,
//! 3.27; seven bodies, errata 3).
//!
//! C q̇ needs no matrix: the COM bias accelerations J̇q̇ of [`crate::kinematics`] (the
//! centripetal terms −θ̇² r summed down each chain) are projected by each body's sparse
//! Jacobian. The rotational inertia term contributes nothing because its Jacobians are
//! constant.

use crate::data::Data;
use crate::model::{BODY_CHAIN, BODY_CHAIN_LEN, Model, NB, NQ};

/// Writes C(q, q̇)q̇ into `data.cqd` and G(q) into `data.g` from the kinematics in `data`.
pub fn bias_forces(model: &Model, data: &mut Data) {
    let mut cqd = [0.0; NQ];
    let mut g = [0.0; NQ];
    for j in 0..NB {
        let m = model.mass_kg[j];
        let a = data.com_acc_bias[j];
        let (fx, fy) = (m * a[0], m * a[1]);
        let w = m * model.gravity_mps2;
        let jac = &data.com_jac[j];
        cqd[0] += fx;
        cqd[1] += fy;
        g[1] += w;
        for &i in &BODY_CHAIN[j][..BODY_CHAIN_LEN[j]] {
            cqd[i] += jac[0][i] * fx + jac[1][i] * fy;
            g[i] += jac[1][i] * w;
        }
    }
    data.cqd = cqd;
    data.g = g;
}
