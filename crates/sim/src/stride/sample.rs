//! One sample of the stride problem (module [`crate::stride::problem`]): the residual scales
//! and weights, the per-worker buffers, and the evaluation of a sample's motion and sphere
//! forces — the net generalised force
//!
//! Q = D(q) q̈ + C(q, q̇) q̇ + G(q) − Σ_s J_sᵀ (f_n,s n + f_t,s t)        (report eq. 3.26)
//!
//! at each sphere's lowest point, with the sphere's gap above the ground and its slip speed.

use biped_contact::ContactModel;
use biped_dyn::{
    Data, Model, NQ, add_point_force, inverse_dynamics, point_position, point_velocity,
};

/// Scales and weights of the residuals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrideWeights {
    /// Base force that counts as one unit, N.
    pub base_force_n: f64,
    /// Base moment that counts as one unit, N·m.
    pub base_moment_nm: f64,
    /// Weight of the base residual (raised over the solve: a penalty continuation).
    pub w_base: f64,
    /// Share of the torque limit the plan may use (room for the feedback).
    pub limit_margin: f64,
    /// Weight per N·m over the margin.
    pub w_limit: f64,
    /// Torque that counts as one unit of effort, N·m.
    pub effort_nm: f64,
    /// Joint deviation that counts as one unit, rad.
    pub joint_rad: f64,
    /// Trunk-pitch deviation that counts as one unit, rad.
    pub pitch_rad: f64,
    /// Weight of the contact conditions (raised with `w_base`).
    pub w_contact: f64,
    /// Force scale of the contact conditions, N.
    pub force_n: f64,
    /// Gap scale, m.
    pub gap_m: f64,
    /// Slip-speed scale, m/s.
    pub slip_mps: f64,
    /// Friction coefficient of the cone.
    pub mu: f64,
    /// Force that counts as one unit of the ridge, N.
    pub ridge_force_n: f64,
}

impl Default for StrideWeights {
    /// One newton of base force, 0.2 N·m of base moment, a third of a N·m over the torque
    /// limit, one degree of joint deviation, 10° of pitch (the band), 100 N·m of torque, 100 N
    /// carried 2 mm above the ground or sliding at 2 cm/s weigh the same (the walk's own
    /// contact sinks 3–6 mm under load and slips ≈ 1 cm/s: friction regularised over
    /// vt = 0.1 m/s); the plan may use the whole torque limit (`limit_margin` 1; the
    /// balanced controller plans its own torques within the limits); μ = 0.8 (SCONE's
    /// dynamic friction, below its static 0.9).
    fn default() -> Self {
        StrideWeights {
            base_force_n: 1.0,
            base_moment_nm: 0.2,
            w_base: 1.0,
            limit_margin: 1.0,
            w_limit: 3.0,
            effort_nm: 100.0,
            joint_rad: 1f64.to_radians(),
            pitch_rad: 10f64.to_radians(),
            w_contact: 1.0,
            force_n: 100.0,
            gap_m: 2e-3,
            slip_mps: 0.02,
            mu: 0.8,
            ridge_force_n: 2000.0,
        }
    }
}

/// Per-worker buffers.
#[derive(Debug, Clone)]
pub struct StrideWork {
    /// The dynamics buffers; after an evaluation, its kinematics and D(q).
    pub(crate) data: Data,
}

impl StrideWork {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Self {
        StrideWork {
            data: Data::new(model),
        }
    }
}

/// Where [`crate::stride::StrideProblem::sample_jacobian`] writes one sample's rows:
/// residuals (NR), Jacobian in the motion unknowns (NR × 9K, row-major), in its own forces
/// (NR × NF).
#[derive(Debug)]
pub struct SampleRows<'a> {
    /// Residuals.
    pub r: &'a mut [f64],
    /// ∂r/∂z.
    pub jz: &'a mut [f64],
    /// ∂r/∂f.
    pub jf: &'a mut [f64],
}

/// What a sample's motion and forces give: the net generalised force Q, each sphere's gap
/// (m, lowest point above the ground) and slip speed (m/s, along the ground).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleEval {
    /// Q = D q̈ + C q̇ + G − Σ Jᵀ f.
    pub q_net: [f64; NQ],
    /// Gap per sphere, m.
    pub gap_m: [f64; 4],
    /// Slip per sphere, m/s.
    pub slip_mps: [f64; 4],
}

/// J_GRFᵀ F of sphere forces `f` (f_n, f_t per sphere in the ground frame, length ≥ 8) at
/// each sphere's lowest point (report eq. 3.21–3.24), from the kinematics in `data`.
pub fn sphere_forces_generalised(
    contact: &ContactModel,
    model: &Model,
    data: &Data,
    f: &[f64],
) -> [f64; NQ] {
    let n = contact.ground.normal();
    let t = contact.ground.tangent();
    let mut out = [0.0; NQ];
    for (s, sph) in contact.spheres.iter().enumerate() {
        let c = point_position(model, data, sph.body, sph.center_local_m);
        let p = [c[0] - sph.radius_m * n[0], c[1] - sph.radius_m * n[1]];
        let (fnn, ft) = (f[2 * s], f[2 * s + 1]);
        let fw = [fnn * n[0] + ft * t[0], fnn * n[1] + ft * t[1]];
        add_point_force(data, sph.body, p, fw, &mut out);
    }
    out
}

/// Evaluates one sample: inverse dynamics of (q, q̇, q̈) minus the generalised force of the
/// sphere forces `f` (f_n, f_t per sphere, ground frame).
pub fn eval_sample(
    model: &Model,
    contact: &ContactModel,
    w: &mut StrideWork,
    q: &[f64; NQ],
    qd: &[f64; NQ],
    qdd: &[f64; NQ],
    f: &[f64],
) -> SampleEval {
    let mut q_net = inverse_dynamics(model, &mut w.data, q, qd, qdd);
    let n = contact.ground.normal();
    let t = contact.ground.tangent();
    let mut gap_m = [0.0; 4];
    let mut slip_mps = [0.0; 4];
    for (s, sph) in contact.spheres.iter().enumerate() {
        let c = point_position(model, &w.data, sph.body, sph.center_local_m);
        let p = [c[0] - sph.radius_m * n[0], c[1] - sph.radius_m * n[1]];
        gap_m[s] = contact.ground.height_above(c) - sph.radius_m;
        let v = point_velocity(&w.data, sph.body, p);
        slip_mps[s] = v[0] * t[0] + v[1] * t[1];
    }
    let qc = sphere_forces_generalised(contact, model, &w.data, f);
    for i in 0..NQ {
        q_net[i] -= qc[i];
    }
    SampleEval {
        q_net,
        gap_m,
        slip_mps,
    }
}
