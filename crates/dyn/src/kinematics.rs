//! Planar forward kinematics of the tree (report eq. 3.5, 3.10, 3.13): absolute body angles,
//! joint points, body COM positions x_seg, their velocities, the COM Jacobians
//! J = ∂x_seg/∂qᵀ and the bias accelerations J̇q̇ — all from the chain structure, without
//! symbolic algebra.
//!
//! A point p fixed on body b moves as p = o_b + R(θ_b) r. Its Jacobian column for the
//! translational coordinates is the unit vector; for a rotational coordinate i that turns b
//! about joint point o_i it is e_z × (p − o_i) = (−(p − o_i)_y, (p − o_i)_x). With q̈ = 0 the
//! acceleration is J̇q̇ = a_o − θ̇_b² (p − o_b), summed down the chain. Each leg body depends
//! on the three base coordinates and at most three of its own leg's coordinates; only those
//! columns are filled.

use crate::data::Data;
use crate::model::{
    BODY_CHAIN, BODY_CHAIN_LEN, BODY_ORIGIN, Body, COORD_PIVOT, JOINT_PARENT_BODY, Model, NB, NJ,
    NQ,
};

/// Rotates `r` by the angle whose cosine and sine are `c`, `s`.
#[inline(always)]
fn rot(c: f64, s: f64, r: [f64; 2]) -> [f64; 2] {
    [c * r[0] - s * r[1], s * r[0] + c * r[1]]
}

/// e_z × d scaled by ω: the velocity of a point at offset d on a body turning at ω.
#[inline(always)]
fn cross_z(w: f64, d: [f64; 2]) -> [f64; 2] {
    [-w * d[1], w * d[0]]
}

/// Fills the kinematic fields of `data` at (q, q̇): body angles and rates, joint points,
/// COM positions, velocities, Jacobians and J̇q̇.
// Indexed loops mirror the equations (body j, joint k) across several parallel arrays.
#[allow(clippy::needless_range_loop)]
pub fn kinematics(model: &Model, data: &mut Data, q: &[f64; NQ], qd: &[f64; NQ]) {
    // Body angles, eq. 3.5 (left leg with errata 1).
    let th = [
        q[2],
        q[2] + q[3],
        q[2] + q[3] + q[4],
        q[2] + q[3] + q[4] + q[5],
        q[2] + q[6],
        q[2] + q[6] + q[7],
        q[2] + q[6] + q[7] + q[8],
    ];
    let w = [
        qd[2],
        qd[2] + qd[3],
        qd[2] + qd[3] + qd[4],
        qd[2] + qd[3] + qd[4] + qd[5],
        qd[2] + qd[6],
        qd[2] + qd[6] + qd[7],
        qd[2] + qd[6] + qd[7] + qd[8],
    ];
    data.theta = th;
    data.omega = w;
    for j in 0..NB {
        let (s, c) = th[j].sin_cos();
        data.sin[j] = s;
        data.cos[j] = c;
    }
    // Joint points: hip, then knee from the thigh, ankle from the shank.
    data.joint_pos_m[0] = [q[0], q[1]];
    data.joint_vel[0] = [qd[0], qd[1]];
    data.joint_acc_bias[0] = [0.0, 0.0];
    for k in 1..NJ {
        let b = JOINT_PARENT_BODY[k];
        let o = BODY_ORIGIN[b];
        let d = rot(data.cos[b], data.sin[b], model.joint_offset_m[k]);
        let (po, vo, ao) = (
            data.joint_pos_m[o],
            data.joint_vel[o],
            data.joint_acc_bias[o],
        );
        let v = cross_z(w[b], d);
        let w2 = w[b] * w[b];
        data.joint_pos_m[k] = [po[0] + d[0], po[1] + d[1]];
        data.joint_vel[k] = [vo[0] + v[0], vo[1] + v[1]];
        data.joint_acc_bias[k] = [ao[0] - w2 * d[0], ao[1] - w2 * d[1]];
    }
    // COMs and their Jacobians.
    for j in 0..NB {
        let o = BODY_ORIGIN[j];
        let d = rot(data.cos[j], data.sin[j], model.com_local_m[j]);
        let (po, vo, ao) = (
            data.joint_pos_m[o],
            data.joint_vel[o],
            data.joint_acc_bias[o],
        );
        let p = [po[0] + d[0], po[1] + d[1]];
        let v = cross_z(w[j], d);
        let w2 = w[j] * w[j];
        data.com_pos_m[j] = p;
        data.com_vel[j] = [vo[0] + v[0], vo[1] + v[1]];
        data.com_acc_bias[j] = [ao[0] - w2 * d[0], ao[1] - w2 * d[1]];
        let jac = &mut data.com_jac[j];
        *jac = [[0.0; NQ]; 2];
        jac[0][0] = 1.0;
        jac[1][1] = 1.0;
        for &i in &BODY_CHAIN[j][..BODY_CHAIN_LEN[j]] {
            let pv = data.joint_pos_m[COORD_PIVOT[i]];
            jac[0][i] = -(p[1] - pv[1]);
            jac[1][i] = p[0] - pv[0];
        }
    }
}

/// World position of the point with body-frame coordinates `local` (from the body's origin
/// joint) on `body`, from the kinematics in `data`.
pub fn point_position(model: &Model, data: &Data, body: Body, local: [f64; 2]) -> [f64; 2] {
    let _ = model;
    let j = body.index();
    let o = data.joint_pos_m[BODY_ORIGIN[j]];
    let d = rot(data.cos[j], data.sin[j], local);
    [o[0] + d[0], o[1] + d[1]]
}

/// Velocity of the material point of `body` that is at world position `p` now.
pub fn point_velocity(data: &Data, body: Body, p: [f64; 2]) -> [f64; 2] {
    let j = body.index();
    let oi = BODY_ORIGIN[j];
    let (o, vo) = (data.joint_pos_m[oi], data.joint_vel[oi]);
    let v = cross_z(data.omega[j], [p[0] - o[0], p[1] - o[1]]);
    [vo[0] + v[0], vo[1] + v[1]]
}

/// Acceleration at q̈ = 0 (J̇q̇) of the material point of `body` at world position `p`.
pub fn point_bias_acceleration(data: &Data, body: Body, p: [f64; 2]) -> [f64; 2] {
    let j = body.index();
    let oi = BODY_ORIGIN[j];
    let (o, ao) = (data.joint_pos_m[oi], data.joint_acc_bias[oi]);
    let w2 = data.omega[j] * data.omega[j];
    [ao[0] - w2 * (p[0] - o[0]), ao[1] - w2 * (p[1] - o[1])]
}

/// Jacobian ∂p/∂qᵀ (2×9, rows x and y) of the material point of `body` at world position
/// `p` (eq. 3.23 for the heel and toe spheres).
pub fn point_jacobian(data: &Data, body: Body, p: [f64; 2], out: &mut [[f64; NQ]; 2]) {
    let j = body.index();
    *out = [[0.0; NQ]; 2];
    out[0][0] = 1.0;
    out[1][1] = 1.0;
    for &i in &BODY_CHAIN[j][..BODY_CHAIN_LEN[j]] {
        let pv = data.joint_pos_m[COORD_PIVOT[i]];
        out[0][i] = -(p[1] - pv[1]);
        out[1][i] = p[0] - pv[0];
    }
}

/// Adds the generalised force Jᵀ F of a world-frame force `f` (N) acting on `body` at world
/// point `p` to `q_out` (eq. 3.21–3.24): F_x, F_y on the translations and the moment of F
/// about each pivot on the rotational coordinates of the body's chain. Allocation-free.
pub fn add_point_force(data: &Data, body: Body, p: [f64; 2], f: [f64; 2], q_out: &mut [f64; NQ]) {
    let j = body.index();
    q_out[0] += f[0];
    q_out[1] += f[1];
    for &i in &BODY_CHAIN[j][..BODY_CHAIN_LEN[j]] {
        let pv = data.joint_pos_m[COORD_PIVOT[i]];
        q_out[i] += (p[0] - pv[0]) * f[1] - (p[1] - pv[1]) * f[0];
    }
}

/// Angle Jacobian of body j: ∂θ_j/∂q (eq. 3.5); 1 on the coordinates of its chain.
pub fn angle_jacobian(body: Body) -> [f64; NQ] {
    let j = body.index();
    let mut out = [0.0; NQ];
    for &i in &BODY_CHAIN[j][..BODY_CHAIN_LEN[j]] {
        out[i] = 1.0;
    }
    out
}

/// Total centre of mass of the robot, m (from the kinematics in `data`).
pub fn center_of_mass(model: &Model, data: &Data) -> [f64; 2] {
    let mut c = [0.0; 2];
    for j in 0..NB {
        c[0] += model.mass_kg[j] * data.com_pos_m[j][0];
        c[1] += model.mass_kg[j] * data.com_pos_m[j][1];
    }
    [c[0] / model.total_mass_kg, c[1] / model.total_mass_kg]
}
