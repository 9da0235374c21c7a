//! The balanced controller and one step of the free robot (issue 10): the human reference,
//! phase-locked to the robot's own heel strikes, tracked by computed torque with the feet's
//! measured forces (feedforward from inverse dynamics, report eq. 3.26), the trunk held in
//! the world frame through the stance hip, and SIMBICON's swing-foot placement feedback.
//!
//! Per step (0.1 ms, semi-implicit Euler), at the state (q, q̇) and the reference clock c:
//! - **State machine** from contact: the stance leg is the one whose heel struck last; a
//!   strike is the swing foot's load rising above `strike_load_n` at least
//!   `min_step_fraction`·T after the previous one. At a strike of the right (left) foot the
//!   clock should read 0 (φ_L·T): the difference, wrapped to ±T/2, is spread over the next
//!   steps with time constant `phase_blend_s` (re-phasing without a jump).
//! - **Targets**: joints q_ref(c) (human, scaled; report §4.2, or a planned consistent
//!   stride, module [`crate::balance::tracked`]) plus the tuned periodic reshaping Δq(ψ) of
//!   [`crate::balance::shape`], trunk pitch p_ref(c) + lean.
//!   The swing thigh's target is in the world frame, θ_d = p_ref + q_ref,hip + c_d (d − d_ref)
//!   plus c_v (v − v_ref) after the reference's toe-off: SIMBICON's placement law on the
//!   deviations of the COM position from the stance ankle, d, and COM velocity, v.
//! - **Desired accelerations** a = q̈_ref + kp e + kd ė for five joints and the trunk pitch;
//!   the stance hip and x_UB, y_UB are free; [`allocate_torques`] gives the six torques that
//!   realise them with the measured contact force, within the motor limits — or, with
//!   `BalanceSettings::whole_body_qp`, the QP of [`crate::balance::wbc`] gives torques and
//!   the loaded spheres' forces together (the stance hip then tracked as well), solved every
//!   `every_steps` steps with the torques held in between.
//! - **Clock**: advanced and re-phased at heel strikes (`balance/clock.rs`).
//!
//! The only forces on the robot are gravity, the four contact spheres and the six joint
//! torques (plus a push, in the push test): no residual actuator exists in this mode.

use biped_contact::contact_forces;
use biped_dyn::{Body, NQ, State, add_point_force, center_of_mass, linear_momentum, step};

use crate::balance::alloc::{AllocInput, AllocOutput, allocate_torques};
use crate::balance::params::{BalanceParams, BalanceSettings};
use crate::balance::wbc::{WbcTask, wbc_torques};
use crate::balance::wbc_sets::{GaitPhase, contact_sets};
use crate::fall::joint_rate_runaway;
use crate::pd::NJOINT;
use crate::plant::{Divergence, Plant, Workspace};
use crate::qp::DenseQp;
use crate::stride::StridePlan;

/// Samples per stride of the reference COM tables.
pub(crate) const TABLE_N: usize = 200;

/// Reference COM position relative to each ankle and COM velocity over one stride.
#[derive(Debug, Clone)]
pub(crate) struct PlacementTable {
    pub(crate) d_ref: [[f64; TABLE_N]; 2],
    pub(crate) v_ref: [f64; TABLE_N],
}

/// Everything immutable of a balanced walk, shared by every worker.
#[derive(Debug, Clone)]
pub struct Walker {
    /// Dynamics, contact, reference (the plant's PD settings are unused here).
    pub plant: Plant,
    /// The tuned parameters.
    pub params: BalanceParams,
    /// The fixed settings.
    pub settings: BalanceSettings,
    pub(crate) table: Box<PlacementTable>,
    trunk_com_local: [f64; 2],
    pub(crate) plan: Option<std::sync::Arc<StridePlan>>,
}

/// The balanced walk's state: dynamics state and the controller's memory (`Copy`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkerState {
    /// Time, q, q̇.
    pub dyn_state: State,
    /// Reference clock, s (t = 0 ↔ right heel strike of the reference).
    pub clock_s: f64,
    /// Stance leg: 0 right, 1 left.
    pub stance: usize,
    /// Time of the last heel strike, s.
    pub last_strike_s: f64,
    /// Offset added to the reference after a re-phasing (six joints, then pitch), decaying
    /// with time constant `phase_blend_s`, rad.
    pub offset: [f64; NJOINT + 1],
    /// Heel strikes so far.
    pub strikes: u32,
    /// Time the clock has waited at the current reference heel strike, s.
    pub waited_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// The whole-body QP's last allocation, held between its solves.
    pub held: Option<AllocOutput>,
}

/// Disturbances of one step (push on the trunk COM, sensor noise on the joint angles).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct External {
    /// Force on the trunk's COM, N (x, y).
    pub push_n: [f64; 2],
    /// Added to the measured joint angles, rad.
    pub angle_noise: [f64; NJOINT],
    /// Added to the measured joint rates, rad/s.
    pub rate_noise: [f64; NJOINT],
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BalanceStep {
    /// The allocation (commanded torques, demand, saturation).
    pub alloc: AllocOutput,
    /// Reference joint angles, rates at the step's start clock.
    pub q_ref: [f64; NJOINT],
    /// Reference joint rates.
    pub qd_ref: [f64; NJOINT],
    /// Reference trunk pitch (without lean), rad.
    pub pitch_ref: f64,
    /// Foot-placement offset on the swing thigh, rad.
    pub placement_rad: f64,
    /// Whether a heel strike switched the stance leg in this step (which leg struck).
    pub strike: Option<usize>,
    /// With the whole-body QP, on the steps that solve it: the engaged spheres (bit s) and
    /// the forces (f_n, f_t per sphere, N) it planned (zero on held steps and without the QP).
    pub wbc: (u8, [f64; 8]),
}

fn lerp_periodic(tab: &[f64; TABLE_N], phase: f64) -> f64 {
    let x = phase.rem_euclid(1.0) * TABLE_N as f64;
    let i = (x.floor() as usize).min(TABLE_N - 1);
    let f = x - i as f64;
    let j = (i + 1) % TABLE_N;
    tab[i] * (1.0 - f) + tab[j] * f
}

/// Smooth 0→1 ramp over [0, w].
fn ramp(x: f64, w: f64) -> f64 {
    let s = (x / w).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

impl Walker {
    /// Builds the walker; tabulates the reference COM over one stride.
    pub fn new(
        plant: Plant,
        params: BalanceParams,
        settings: BalanceSettings,
    ) -> Result<Self, crate::SimError> {
        params.validate()?;
        settings.validate()?;
        let trunk_com_local = plant.model.com_local_m[Body::Trunk as usize];
        let mut w = Walker {
            table: Box::new(PlacementTable {
                d_ref: [[0.0; TABLE_N]; 2],
                v_ref: [0.0; TABLE_N],
            }),
            plant,
            params,
            settings,
            trunk_com_local,
            plan: None,
        };
        w.tabulate();
        Ok(w)
    }

    /// The same walker with other parameters.
    pub fn with_params(&self, params: BalanceParams) -> Result<Self, crate::SimError> {
        params.validate()?;
        let mut w = self.clone();
        w.params = params;
        Ok(w)
    }

    /// Stride time T of the reference, s.
    pub fn stride_time_s(&self) -> f64 {
        self.plant.target.reference().stride_time_s()
    }

    /// Phase of the left heel strike in the reference stride.
    pub fn left_phase(&self) -> f64 {
        self.plant.target.reference().left_phase()
    }

    /// One step of the free robot; on divergence the state is left unchanged.
    pub fn step(
        &self,
        ws: &mut Workspace,
        s: &mut WalkerState,
        ext: &External,
    ) -> Result<BalanceStep, Divergence> {
        self.step_with(&self.params, ws, s, ext)
    }

    /// One step with parameters `p` instead of the walker's own (a swarm's particle).
    pub fn step_with(
        &self,
        p: &BalanceParams,
        ws: &mut Workspace,
        s: &mut WalkerState,
        ext: &External,
    ) -> Result<BalanceStep, Divergence> {
        let plant = &self.plant;
        let set = &self.settings;
        let period = self.stride_time_s();
        let phi_l = self.left_phase();
        let c = s.clock_s;
        // Reference at the clock plus the decaying re-phasing offset o: q_ref + o,
        // q̇_ref − o/τ, q̈_ref + o/τ².
        let tau_b = set.phase_blend_s;
        let o = s.offset;
        let (mut qr, mut qdr, mut qddr) = self.targets(&p.shape, c);
        let [pr0, pdr0, pddr0] = self.pitch_ref(c);
        for j in 0..NJOINT {
            qr[j] += o[j];
            qdr[j] -= o[j] / tau_b;
            qddr[j] += o[j] / (tau_b * tau_b);
        }
        let on = o[NJOINT];
        let (pr, pdr, pddr) = (pr0 + on, pdr0 - on / tau_b, pddr0 + on / (tau_b * tau_b));
        let stance = s.stance;
        let swing = 1 - stance;
        let phase = (c / period).rem_euclid(1.0);
        let swing_phase = (phase - if swing == 0 { 0.0 } else { phi_l }).rem_euclid(1.0);
        let w_place = ramp(swing_phase - set.toe_off_phase, 0.05);
        let d_ref = lerp_periodic(&self.table.d_ref[stance], phase);
        let v_ref = lerp_periodic(&self.table.v_ref, phase);
        let limit = crate::balance::limits::step_limits(set, &s.dyn_state.qd);
        let mut info = BalanceStep {
            q_ref: qr,
            qd_ref: qdr,
            pitch_ref: pr0,
            ..BalanceStep::default()
        };
        let contact = &plant.contact;
        let cdata = &mut ws.contact;
        let plan = self.plan.as_deref();
        let share = set.planned_force_share;
        let com_local = self.trunk_com_local;
        let mut placement = 0.0;
        let mut alloc = AllocOutput::default();
        // Between two solves of the whole-body QP its torques are held.
        let held = set.whole_body_qp.and_then(|w| {
            s.held
                .filter(|_| !s.steps.is_multiple_of(u64::from(w.every_steps)))
        });
        let mut wbc_info = (0u8, [0.0; 8]);
        let s_held = s.held;
        let dt = plant.dt();
        // The trailing foot is loaded in the reference until its toe-off.
        let gait = GaitPhase {
            stance,
            stance_phase: (phase - if stance == 0 { 0.0 } else { phi_l }).rem_euclid(1.0),
            trailing_loaded: swing_phase < set.toe_off_phase,
        };
        let a_com_ref = {
            let dp = 1.0 / TABLE_N as f64;
            (lerp_periodic(&self.table.v_ref, phase + dp)
                - lerp_periodic(&self.table.v_ref, phase - dp))
                / (2.0 * dp * period)
        };
        let mut force = |m: &biped_dyn::Model,
                         d: &biped_dyn::Data,
                         _t: f64,
                         q: &[f64; NQ],
                         qd: &[f64; NQ],
                         out: &mut [f64; NQ]| {
            contact_forces(contact, m, d, cdata, out);
            let mut q_contact = *out;
            if let (Some(plan), true) = (plan, share > 0.0) {
                let planned = crate::stride::sample::sphere_forces_generalised(
                    contact,
                    m,
                    d,
                    &plan.forces(c),
                );
                for i in 0..NQ {
                    q_contact[i] = (1.0 - share) * q_contact[i] + share * planned[i];
                }
            }
            // Foot placement from the COM relative to the stance ankle.
            let com = center_of_mass(m, d);
            let mom = linear_momentum(m, d);
            let ankle = d.joint_pos_m[if stance == 0 { 2 } else { 4 }];
            let dev_d = com[0] - ankle[0] - d_ref;
            let dev_v = mom[0] / m.total_mass_kg - v_ref;
            placement = w_place * (p.c_d * dev_d + p.c_v * dev_v);
            let mut acc = [f64::NAN; NQ];
            let a_pitch = pddr + p.trunk_kp * (pr + p.lean_rad - q[2]) + p.trunk_kd * (pdr - qd[2]);
            acc[2] = a_pitch;
            for j in 0..NJOINT {
                let qm = q[3 + j] + ext.angle_noise[j];
                let qdm = qd[3 + j] + ext.rate_noise[j];
                let leg = j / 3;
                if j % 3 == 0 && leg == swing {
                    // Swing thigh in the world frame.
                    let e = pr + qr[j] + placement - (q[2] + qm);
                    let ed = pdr + qdr[j] - (qd[2] + qdm);
                    let a_world = pddr + qddr[j] + p.kp[j] * e + p.kd[j] * ed;
                    acc[3 + j] = a_world - a_pitch;
                } else if j % 3 == 0 && leg == stance {
                    // Free: the stance hip holds the trunk (computed torque); tracked too by
                    // the whole-body QP, which weighs it against the trunk pitch.
                    if set.whole_body_qp.is_some() {
                        acc[3 + j] = qddr[j] + p.kp[j] * (qr[j] - qm) + p.kd[j] * (qdr[j] - qdm);
                    }
                } else if j % 3 == 2 && leg == stance {
                    // Stance ankle, its target moved by the foot's world-angle error.
                    let b = 3 * stance;
                    let foot_ref = pr + qr[b] + qr[b + 1] + qr[b + 2];
                    let foot_rate_ref = pdr + qdr[b] + qdr[b + 1] + qdr[b + 2];
                    let foot = q[2] + q[3 + b] + q[4 + b] + qm;
                    let foot_rate = qd[2] + qd[3 + b] + qd[4 + b] + qdm;
                    let e = qr[j] + p.foot_gain * (foot_ref - foot) - qm;
                    let ed = qdr[j] + p.foot_gain * (foot_rate_ref - foot_rate) - qdm;
                    acc[3 + j] = qddr[j] + p.kp[j] * e + p.kd[j] * ed;
                } else {
                    acc[3 + j] = qddr[j] + p.kp[j] * (qr[j] - qm) + p.kd[j] * (qdr[j] - qdm);
                }
            }
            let mut hh = [0.0; NQ];
            for i in 0..NQ {
                hh[i] = d.cqd[i] + d.g[i];
            }
            let wbc_alloc = set.whole_body_qp.as_ref().and_then(|wset| {
                if let Some(h) = held {
                    return Some(h);
                }
                let f_ref = plan.map_or([0.0; 8], |pl| pl.forces(c));
                let (engaged, landing) = contact_sets(wset, cdata, &f_ref, &gait);
                let task = WbcTask {
                    acc,
                    com_acc_x: a_com_ref - wset.com_kp * dev_d - wset.com_kd * dev_v,
                    engaged,
                    landing,
                    f_ref,
                    limit,
                    // The rate bound from the last solve's torques, r · (every_steps · dt).
                    prev: wset.torque_rate_nm_per_ms.and_then(|r| {
                        let per_solve_ms = f64::from(wset.every_steps) * dt * 1e3;
                        s_held.map(|h| (h.tau, r * per_solve_ms))
                    }),
                };
                // The QP's buffers only on the steps that solve it (off the heap).
                let mut qp = DenseQp::default();
                let o = wbc_torques(wset, m, contact, (d, cdata), &task, &mut qp).ok()?;
                wbc_info = (engaged, o.force);
                Some(o.alloc)
            });
            alloc = match wbc_alloc {
                Some(a) => a,
                None => {
                    let mut a = allocate_torques(&AllocInput {
                        d: &d.d,
                        h: hh,
                        q_contact,
                        acc,
                        limit,
                        stance_hip: 3 * stance,
                    });
                    // A failed QP falls back to computed torque (flagged).
                    a.singular |= set.whole_body_qp.is_some();
                    a
                }
            };
            for j in 0..NJOINT {
                out[3 + j] += alloc.tau[j];
            }
            if ext.push_n != [0.0, 0.0] {
                add_point_force(d, Body::Trunk, com_local, ext.push_n, out);
            }
        };
        let mut next = s.dyn_state;
        let t = next.t;
        if let Err(e) = step(
            &plant.model,
            &mut ws.data,
            plant.integrator(),
            &mut next,
            &mut force,
        ) {
            return Err(Divergence { t, source: Some(e) });
        }
        if joint_rate_runaway(&next.qd, plant.config.max_joint_rate_radps) {
            return Err(Divergence { t, source: None });
        }
        info.alloc = alloc;
        info.placement_rad = placement;
        info.wbc = wbc_info;
        if set.whole_body_qp.is_some() {
            s.held = Some(alloc);
        }
        let clock = self.advance_clock(p, s, ws.contact.feet[swing].normal_n, t, swing_phase);
        if s.stance != stance {
            info.strike = Some(s.stance);
        }
        s.clock_s = clock;
        s.dyn_state = next;
        s.steps += 1;
        Ok(info)
    }
}
