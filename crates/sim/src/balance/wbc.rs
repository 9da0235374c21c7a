//! Whole-body QP allocation (issue 10): the joint torques *and* the forces of the loaded
//! spheres chosen together, so that the controller decides how the load is shared between
//! heel and toe and between the two feet, within the torque bounds and the friction cone —
//! what computed torque with the measured force ([`crate::balance::alloc`]) cannot do.
//!
//! Unknowns z = (q̈, f_n, f_t per *engaged* sphere). With the free-floating dynamics of
//! report eq. 3.26,
//!
//! D q̈ + h = Sᵀτ + Q_known + Σ_s (J_sᵀn f_n,s + J_sᵀt f_t,s),
//!
//! h = C q̇ + G, J_s the point Jacobian (eq. 3.23) at the sphere's contact point, Q_known the
//! measured generalised force of every other penetrating sphere:
//! - equalities: the three base rows (no actuator acts on the trunk);
//! - inequalities: −L ≤ τ_j ≤ L with τ the joint rows of the same equation, and the
//!   linearised Coulomb cone |f_t| ≤ μ f_n (which implies f_n ≥ 0);
//! - objective: Σ_i w_i (q̈_i − a_i)² over the tracked coordinates; w_c ‖J_s q̈ + J̇_s q̇‖² for
//!   every engaged sphere (its contact point does not accelerate: rigid contact);
//!   w_l (n·(J_l q̈ + J̇_l q̇) − a_l)² for every *landing* sphere, a_l = −k_p g − k_d v_n on
//!   its gap g to the static Hertz depth of its planned load (it is brought down to the
//!   ground); w_com (Σ f_x / m − a_com)² (Newton's law for the whole robot: the horizontal
//!   COM acceleration is the horizontal contact force over the mass); w_f ‖f − f_ref‖² toward
//!   the planned sphere forces; ε‖q̈‖².
//!
//! Solved by the dual active-set QP of [`crate::qp`]. The torques never exceed the limits
//! *by construction* (the final clamp only removes round-off of 1e-10); the solution with
//! the base rows alone is reported as the unconstrained demand.
//!
//! The ground is compliant (Hunt–Crossley), so a planned force is what the sphere delivers
//! only once it is pressed in: a sphere is *engaged* (force unknown) above `engage_n` of
//! measured load; lighter contacts keep their measured force and are landed instead. No
//! velocity damping on the engaged spheres: the ground's own dissipation damps them, and
//! a damping term in the QP made standing unstable (`docs/walking.md`, item 18).
//! Which spheres are engaged or landed: [`crate::balance::wbc_sets`].

use biped_contact::{ContactData, ContactModel, static_penetration};
use biped_dyn::{
    Data, Model, NQ, add_point_force, point_bias_acceleration, point_jacobian, point_position,
    point_velocity,
};
use serde::{Deserialize, Serialize};

use crate::balance::alloc::AllocOutput;
use crate::error::SimError;
use crate::qp::{DenseQp, QP_MAX_N, QpError, solve_qp};

/// Weights and gains of the whole-body QP (fixed settings, not tuned by the swarm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WbcSettings {
    /// Weight of a tracked joint's acceleration error, per (rad/s²)².
    pub w_joint: f64,
    /// Weight of the trunk pitch's acceleration error, per (rad/s²)².
    pub w_pitch: f64,
    /// Weight of an engaged sphere's acceleration, per (m/s²)².
    pub w_contact: f64,
    /// Weight of a landing sphere's normal acceleration, per (m/s²)².
    pub w_landing: f64,
    /// Landing gain on the gap, 1/s².
    pub landing_kp: f64,
    /// Landing gain on the normal velocity, 1/s.
    pub landing_kd: f64,
    /// Measured load above which a sphere's force is an unknown, N.
    pub engage_n: f64,
    /// Weight of the horizontal COM acceleration error, per (m/s²)².
    pub w_com: f64,
    /// COM position gain, 1/s² (on the deviation from the reference COM–ankle distance).
    pub com_kp: f64,
    /// COM velocity gain, 1/s.
    pub com_kd: f64,
    /// Weight of a sphere force's distance from its planned value, per N².
    pub w_force: f64,
    /// Friction coefficient of the cone (below the contact law's static 0.8, for margin).
    pub friction: f64,
    /// The stance foot is landed flat from this phase of the stance leg's own stride…
    pub flat_from: f64,
    /// …to this one (foot flat to heel off).
    pub flat_to: f64,
    /// The QP runs every this many integration steps and its torques are held in between
    /// (10 at 0.1 ms: a 1 kHz controller, as on a real robot; 1: every step).
    pub every_steps: u32,
    /// Largest change of a joint's torque from one solve to the next, per millisecond
    /// (N·m/ms; none: only the ±limit bounds). A motor's current loop cannot step its torque
    /// at once; the bound keeps the commanded torque within that bandwidth by construction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_rate_nm_per_ms: Option<f64>,
}

impl Default for WbcSettings {
    fn default() -> Self {
        WbcSettings {
            w_joint: 1.0,
            w_pitch: 10.0,
            w_contact: 1e3,
            w_landing: 1e3,
            landing_kp: 2500.0,
            landing_kd: 100.0,
            engage_n: 50.0,
            w_com: 10.0,
            com_kp: 10.0,
            com_kd: 5.0,
            w_force: 1e-4,
            friction: 0.7,
            flat_from: 0.05,
            flat_to: 0.4,
            every_steps: 10,
            torque_rate_nm_per_ms: None,
        }
    }
}

impl WbcSettings {
    /// Checks every value.
    pub fn validate(&self) -> Result<(), SimError> {
        for (field, v, lo, hi) in [
            ("wbc.w_joint", self.w_joint, 0.0, 1e6),
            ("wbc.w_pitch", self.w_pitch, 0.0, 1e6),
            ("wbc.w_contact", self.w_contact, 0.0, 1e9),
            ("wbc.w_landing", self.w_landing, 0.0, 1e9),
            ("wbc.landing_kp", self.landing_kp, 0.0, 1e6),
            ("wbc.landing_kd", self.landing_kd, 0.0, 1e4),
            ("wbc.engage_n", self.engage_n, 0.0, 1e4),
            ("wbc.w_com", self.w_com, 0.0, 1e6),
            ("wbc.com_kp", self.com_kp, 0.0, 1e4),
            ("wbc.com_kd", self.com_kd, 0.0, 1e3),
            ("wbc.w_force", self.w_force, 1e-12, 1.0),
            ("wbc.friction", self.friction, 0.05, 2.0),
            ("wbc.flat_from", self.flat_from, 0.0, 1.0),
            ("wbc.flat_to", self.flat_to, 0.0, 1.0),
            ("wbc.every_steps", f64::from(self.every_steps), 1.0, 1000.0),
            (
                "wbc.torque_rate_nm_per_ms",
                self.torque_rate_nm_per_ms.unwrap_or(1.0),
                0.1,
                1e4,
            ),
        ] {
            if !(v >= lo && v <= hi) {
                return Err(SimError::BadSetting {
                    field: field.into(),
                    message: format!("must be in [{lo}, {hi}], got {v}"),
                });
            }
        }
        Ok(())
    }
}

/// The task of one allocation.
#[derive(Debug, Clone, Copy)]
pub struct WbcTask {
    /// Desired acceleration of each coordinate (NaN: no task).
    pub acc: [f64; NQ],
    /// Desired horizontal COM acceleration, m/s² (NaN: no task).
    pub com_acc_x: f64,
    /// Engaged spheres (bit s; order of `biped_contact::SPHERE_NAMES`).
    pub engaged: u8,
    /// Landing spheres (bit s).
    pub landing: u8,
    /// Planned force (f_n, f_t) of each sphere, N.
    pub f_ref: [f64; 8],
    /// Torque limit per joint, N·m.
    pub limit: [f64; 6],
    /// The previous solve's torques and the largest change allowed from them, N·m (a
    /// torque-rate limit; none: only ±limit).
    pub prev: Option<([f64; 6], f64)>,
}

/// Result: the allocation as [`allocate_torques`](crate::balance::allocate_torques)
/// reports it and the planned sphere forces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WbcOutput {
    /// Torques, demand, joints at their limit.
    pub alloc: AllocOutput,
    /// Planned (f_n, f_t) of each sphere (zero unless engaged), N.
    pub force: [f64; 8],
}

/// The torque bounds of a solve: ±limit, narrowed to the previous torques ± the largest
/// change when a rate limit is set (within ±limit).
fn bounds(task: &WbcTask) -> ([f64; 6], [f64; 6]) {
    let mut lo = task.limit.map(|l| -l);
    let mut hi = task.limit;
    if let Some((prev, step)) = task.prev {
        for j in 0..6 {
            let p = prev[j].clamp(lo[j], hi[j]);
            lo[j] = lo[j].max(p - step);
            hi[j] = hi[j].min(p + step);
        }
    }
    (lo, hi)
}

/// Normal and tangential rows n·J, t·J of a point, and its n·J̇q̇, t·J̇q̇, n·v.
fn point_rows(
    data: &Data,
    sph: &biped_contact::Sphere,
    p: [f64; 2],
    n: [f64; 2],
    t: [f64; 2],
) -> ([[f64; NQ]; 2], [f64; 2], f64) {
    let mut jac = [[0.0; NQ]; 2];
    point_jacobian(data, sph.body, p, &mut jac);
    let bias = point_bias_acceleration(data, sph.body, p);
    let v = point_velocity(data, sph.body, p);
    let mut rows = [[0.0; NQ]; 2];
    for i in 0..NQ {
        rows[0][i] = n[0] * jac[0][i] + n[1] * jac[1][i];
        rows[1][i] = t[0] * jac[0][i] + t[1] * jac[1][i];
    }
    let b = [
        n[0] * bias[0] + n[1] * bias[1],
        t[0] * bias[0] + t[1] * bias[1],
    ];
    (rows, b, n[0] * v[0] + n[1] * v[1])
}

/// Solves the whole-body QP at the kinematics in `data` (mass matrix, bias forces) and the
/// contact evaluation `cdata` of the same state.
pub fn wbc_torques(
    set: &WbcSettings,
    model: &Model,
    contact: &ContactModel,
    (data, cdata): (&Data, &ContactData),
    task: &WbcTask,
    qp: &mut DenseQp,
) -> Result<WbcOutput, QpError> {
    let nrm = contact.ground.normal();
    let tan = contact.ground.tangent();
    // Measured force of the penetrating spheres that are not engaged.
    let mut q_known = [0.0; NQ];
    for (s, sp) in cdata.spheres.iter().enumerate() {
        if task.engaged & (1 << s) == 0 && sp.normal_n > 0.0 {
            add_point_force(
                data,
                contact.spheres[s].body,
                sp.point_m,
                sp.force_n,
                &mut q_known,
            );
        }
    }
    // Engaged spheres: force columns J_sᵀn, J_sᵀt, and their acceleration rows.
    let mut cols = [[0.0; NQ]; 8];
    let mut which = [0usize; 4];
    let mut bias = [[0.0; 2]; 4];
    let mut ns = 0;
    for (s, sph) in contact.spheres.iter().enumerate() {
        if task.engaged & (1 << s) != 0 {
            let (rows, b, _) = point_rows(data, sph, cdata.spheres[s].point_m, nrm, tan);
            cols[2 * ns] = rows[0];
            cols[2 * ns + 1] = rows[1];
            bias[ns] = b;
            which[ns] = s;
            ns += 1;
        }
    }
    let n = NQ + 2 * ns;
    qp.reset(n);
    let mut row = [0.0; QP_MAX_N];
    let put = |row: &mut [f64; QP_MAX_N], r: &[f64; NQ]| {
        *row = [0.0; QP_MAX_N];
        row[..NQ].copy_from_slice(r);
    };
    for i in 0..NQ {
        if !task.acc[i].is_nan() {
            let mut e = [0.0; NQ];
            e[i] = 1.0;
            put(&mut row, &e);
            let w = if i == 2 { set.w_pitch } else { set.w_joint };
            qp.add_least_squares(&row, task.acc[i], w);
        }
    }
    for k in 0..ns {
        for dir in 0..2 {
            put(&mut row, &cols[2 * k + dir]);
            qp.add_least_squares(&row, -bias[k][dir], set.w_contact);
        }
    }
    for (s, sph) in contact.spheres.iter().enumerate() {
        if task.landing & (1 << s) == 0 || task.engaged & (1 << s) != 0 {
            continue;
        }
        // The lowest point of the sphere (the contact evaluation has none off the ground),
        // brought to the static depth of its planned load (at least `engage_n`).
        let c = point_position(model, data, sph.body, sph.center_local_m);
        let p = [c[0] - sph.radius_m * nrm[0], c[1] - sph.radius_m * nrm[1]];
        let (rows, b, vn) = point_rows(data, sph, p, nrm, tan);
        let depth_d = static_penetration(&contact.params, task.f_ref[2 * s].max(set.engage_n));
        let gap = depth_d - cdata.spheres[s].depth_m;
        put(&mut row, &rows[0]);
        let a = -set.landing_kp * gap - set.landing_kd * vn;
        qp.add_least_squares(&row, a - b[0], set.w_landing);
    }
    if !task.com_acc_x.is_nan() && ns > 0 {
        row = [0.0; QP_MAX_N];
        for k in 0..ns {
            row[NQ + 2 * k] = nrm[0] / model.total_mass_kg;
            row[NQ + 2 * k + 1] = tan[0] / model.total_mass_kg;
        }
        let known = q_known[0] / model.total_mass_kg;
        qp.add_least_squares(&row, task.com_acc_x - known, set.w_com);
    }
    for i in 0..n {
        qp.g[i][i] += 2.0 * if i < NQ { 1e-8 } else { set.w_force };
    }
    for k in 0..ns {
        qp.c[NQ + 2 * k] -= 2.0 * set.w_force * task.f_ref[2 * which[k]];
        qp.c[NQ + 2 * k + 1] -= 2.0 * set.w_force * task.f_ref[2 * which[k] + 1];
    }
    let d = |r: usize, c: usize| data.d[r + NQ * c];
    let off = |r: usize| data.cqd[r] + data.g[r] - q_known[r];
    // Row r of D q̈ − Σ J_sᵀ f: the base rows equal −off; a joint's torque is it plus off.
    let dyn_row = |r: usize, out: &mut [f64; QP_MAX_N]| {
        *out = [0.0; QP_MAX_N];
        for c in 0..NQ {
            out[c] = d(r, c);
        }
        for k in 0..2 * ns {
            out[NQ + k] = -cols[k][r];
        }
    };
    for r in 0..3 {
        dyn_row(r, &mut row);
        qp.push(&row, -off(r), true)?;
    }
    let (lo, hi) = bounds(task);
    for j in 0..6 {
        dyn_row(3 + j, &mut row);
        qp.push(&row, lo[j] - off(3 + j), false)?;
        for v in row.iter_mut() {
            *v = -*v;
        }
        qp.push(&row, -hi[j] + off(3 + j), false)?;
    }
    for k in 0..ns {
        for sign in [1.0, -1.0] {
            row = [0.0; QP_MAX_N];
            row[NQ + 2 * k] = set.friction;
            row[NQ + 2 * k + 1] = -sign;
            qp.push(&row, 0.0, false)?;
        }
    }
    let sol = solve_qp(qp, 60)?;
    let torque = |z: &[f64; QP_MAX_N], j: usize| {
        let mut r = [0.0; QP_MAX_N];
        dyn_row(3 + j, &mut r);
        (0..n).map(|i| r[i] * z[i]).sum::<f64>() + off(3 + j)
    };
    let mut out = WbcOutput::default();
    for j in 0..6 {
        out.alloc.tau[j] = torque(&sol.x, j).clamp(lo[j], hi[j]);
        out.alloc.demand[j] = torque(&sol.x_eq, j);
    }
    for a in &sol.active[..sol.n_active] {
        // Constraints 3 + 2j and 4 + 2j are joint j's lower and upper bounds: its torque
        // limit, or its rate bound where that is the tighter.
        if (3..15).contains(a) {
            let j = (a - 3) / 2;
            let at_limit = if (a - 3) % 2 == 0 {
                lo[j] <= -task.limit[j]
            } else {
                hi[j] >= task.limit[j]
            };
            if at_limit {
                out.alloc.saturated |= 1 << j;
            } else {
                out.alloc.rate_limited |= 1 << j;
            }
        }
    }
    for k in 0..ns {
        out.force[2 * which[k]] = sol.x[NQ + 2 * k];
        out.force[2 * which[k] + 1] = sol.x[NQ + 2 * k + 1];
    }
    Ok(out)
}

#[cfg(test)]
#[path = "wbc_tests.rs"]
mod tests;
