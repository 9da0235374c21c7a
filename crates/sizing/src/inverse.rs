//! Planar inverse dynamics with measured foot loads (report eq. 3.20–3.26):
//! `Q = D(q)q̈ + C(q, q̇)q̇ + G(q) − J_GRFᵀ F_ext`.
//!
//! Each foot's external load is the measured force `F` applied at the centre of pressure
//! `p` (a point of the foot) plus the free moment `M_z`: its generalised force is
//! `J_p(q)ᵀ F + J_θ,footᵀ M_z`, with `J_p = ∂p/∂qᵀ` the point Jacobian of the foot point at
//! `p` and `J_θ,foot = ∂θ_foot/∂qᵀ` (ones on the foot's chain, eq. 3.5). The sagittal
//! moment of a 3-D force at a 3-D point about a z-axis is `x F_y − y F_x`: the lateral (z)
//! components drop out exactly, so a planar model loses nothing for the sagittal moments.
//! `Q[3..9]` are the joint torques (hip, knee, ankle right, then left); `Q[0..3]` are the
//! base residuals (x force, y force, moment about the hip centre on the trunk) that the data
//! need but no joint provides. Allocation-free per sample.

use biped_dyn::{Body, Data, Model, NQ, add_point_force, angle_jacobian, inverse_dynamics};

use crate::error::SizingError;

/// One foot's external load at one instant (sagittal plane, world frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootLoad2 {
    /// Force on the foot (x forward, y up), N.
    pub force_n: [f64; 2],
    /// Point of application (centre of pressure), world, m.
    pub cop_m: [f64; 2],
    /// Free moment about z (counter-clockwise), N·m.
    pub free_moment_nm: f64,
}

/// A prepared motion on one time grid: q, q̇, q̈ in our coordinates (eq. 3.1).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Motion {
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Generalised coordinates.
    pub q: Vec<[f64; NQ]>,
    /// Their rates.
    pub qd: Vec<[f64; NQ]>,
    /// Their accelerations.
    pub qdd: Vec<[f64; NQ]>,
}

/// Both feet's loads on the motion's time grid (`None`: the foot carries no load).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Loads {
    /// Right foot.
    pub right: Vec<Option<FootLoad2>>,
    /// Left foot.
    pub left: Vec<Option<FootLoad2>>,
}

/// Adds the generalised force of `load` on `foot` to `q_out` (kinematics in `data`).
pub fn add_foot_load(data: &Data, foot: Body, load: &FootLoad2, q_out: &mut [f64; NQ]) {
    add_point_force(data, foot, load.cop_m, load.force_n, q_out);
    let jt = angle_jacobian(foot);
    for (o, j) in q_out.iter_mut().zip(jt) {
        *o += j * load.free_moment_nm;
    }
}

/// Generalised forces `D q̈ + C q̇ + G − J_GRFᵀ F_ext` at one instant.
pub fn inverse_dynamics_with_loads(
    model: &Model,
    data: &mut Data,
    q: &[f64; NQ],
    qd: &[f64; NQ],
    qdd: &[f64; NQ],
    right: Option<&FootLoad2>,
    left: Option<&FootLoad2>,
) -> [f64; NQ] {
    let mut tau = inverse_dynamics(model, data, q, qd, qdd);
    let mut ext = [0.0; NQ];
    if let Some(l) = right {
        add_foot_load(data, Body::RightFoot, l, &mut ext);
    }
    if let Some(l) = left {
        add_foot_load(data, Body::LeftFoot, l, &mut ext);
    }
    for (t, e) in tau.iter_mut().zip(ext) {
        *t -= e;
    }
    tau
}

/// Inverse dynamics over a whole record; `out` is resized to the record length.
pub fn inverse_dynamics_series(
    model: &Model,
    data: &mut Data,
    motion: &Motion,
    loads: &Loads,
    out: &mut Vec<[f64; NQ]>,
) -> Result<(), SizingError> {
    let n = motion.time.len();
    if motion.q.len() != n || motion.qd.len() != n || motion.qdd.len() != n {
        return Err(SizingError::invalid(
            "motion",
            format!("q, q̇, q̈ must have {n} samples like the time grid"),
        ));
    }
    if loads.right.len() != n || loads.left.len() != n {
        return Err(SizingError::invalid(
            "loads",
            format!(
                "need {n} samples per foot (the motion's grid), got right {} and left {}",
                loads.right.len(),
                loads.left.len()
            ),
        ));
    }
    out.clear();
    for i in 0..n {
        out.push(inverse_dynamics_with_loads(
            model,
            data,
            &motion.q[i],
            &motion.qd[i],
            &motion.qdd[i],
            loads.right[i].as_ref(),
            loads.left[i].as_ref(),
        ));
    }
    Ok(())
}
