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
//!   the stance hip and x_UB, y_UB are free (with `BalanceSettings::flight` and the stance
//!   foot unloaded, the stance hip is tracked and the pitch free: [`crate::balance::flight`]);
//!   [`allocate_torques`] gives the six torques that
//!   realise them with the measured contact force, within the motor limits — or, with
//!   `BalanceSettings::whole_body_qp`, the QP of [`crate::balance::wbc`] gives torques and
//!   the loaded spheres' forces together (the stance hip then tracked as well), solved every
//!   `every_steps` steps with the torques held in between.
//! - **Clock**: advanced and re-phased at heel strikes (`balance/clock.rs`).
//!
//! The only forces on the robot are gravity, the four contact spheres and the six joint
//! torques (plus a push, in the push test): no residual actuator exists in this mode.

use biped_contact::contact_forces;
use biped_dyn::{Body, NQ, State, add_point_force, compute_terms, step_with_terms};

use crate::balance::alloc::AllocOutput;
use crate::balance::params::{BalanceParams, BalanceSettings};
use crate::balance::view::ControlView;
use crate::fall::joint_rate_runaway;
use crate::pd::NJOINT;
use crate::plant::{Divergence, Plant, Workspace};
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
    pub(crate) trunk_com_local: [f64; 2],
    pub(crate) plan: Option<std::sync::Arc<StridePlan>>,
    /// The leg joints' ranges (min, max), rad, for the plant's joint stops
    /// ([`crate::balance::joint_stops`]; unlimited unless built from a robot).
    pub joint_ranges: [(f64, f64); NJOINT],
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
    /// Time the stance foot's load has been below `BalanceSettings::flight`'s threshold, s
    /// (0 while loaded, and without the setting).
    pub unloaded_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// The last allocation: the whole-body QP's, held between its solves; with a torque-rate
    /// bound, the torques the next step's band is centred on.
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
    /// The rate of the reference clock over this step (1 without step-timing adaptation).
    pub clock_rate: f64,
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
            joint_ranges: [(f64::NEG_INFINITY, f64::INFINITY); NJOINT],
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

    /// One step with parameters `p` instead of the walker's own (a swarm's particle): the
    /// plant's terms and contact at the step's state, the controller on that (oracle) view
    /// ([`Walker::control`]), the torques, contact and push integrated (semi-implicit Euler,
    /// `biped_dyn::step_with_terms`), then the gait clock advanced.
    pub fn step_with(
        &self,
        p: &BalanceParams,
        ws: &mut Workspace,
        s: &mut WalkerState,
        ext: &External,
    ) -> Result<BalanceStep, Divergence> {
        let plant = &self.plant;
        let st = s.dyn_state;
        let t = st.t;
        compute_terms(&plant.model, &mut ws.data, &st.q, &st.qd);
        let mut q_force = [0.0; NQ];
        contact_forces(
            &plant.contact,
            &plant.model,
            &ws.data,
            &mut ws.contact,
            &mut q_force,
        );
        let view = ControlView {
            q: st.q,
            qd: st.qd,
            joint_q: std::array::from_fn(|j| st.q[3 + j] + ext.angle_noise[j]),
            joint_qd: std::array::from_fn(|j| st.qd[3 + j] + ext.rate_noise[j]),
            data: &ws.data,
            contact: &ws.contact,
            q_contact: q_force,
            foot_load_n: [ws.contact.feet[0].normal_n, ws.contact.feet[1].normal_n],
        };
        // The metrics loop's reference at this clock, if it evaluated it (the same values).
        let base = ws
            .reference_at
            .take()
            .filter(|(c, _)| c.to_bits() == s.clock_s.to_bits())
            .map(|(_, r)| r);
        let (mut info, swing_phase) = self.control(p, &view, s, base);
        let load = view.foot_load_n;
        for j in 0..NJOINT {
            q_force[3 + j] += info.alloc.tau[j];
        }
        if self.settings.joint_stops {
            self.add_stops(&st.q, &st.qd, &mut q_force);
        }
        if ext.push_n != [0.0, 0.0] {
            add_point_force(
                &ws.data,
                Body::Trunk,
                self.trunk_com_local,
                ext.push_n,
                &mut q_force,
            );
        }
        let mut next = st;
        if let Err(e) = step_with_terms(
            &plant.model,
            &mut ws.data,
            plant.integrator(),
            &mut next,
            &q_force,
        ) {
            return Err(Divergence { t, source: Some(e) });
        }
        if joint_rate_runaway(&next.qd, plant.config.max_joint_rate_radps) {
            return Err(Divergence { t, source: None });
        }
        self.finish_step(p, s, &mut info, load, t, swing_phase);
        s.dyn_state = next;
        Ok(info)
    }

    /// Adds the plant's joint-stop torques at (q, q̇) to a generalised force.
    pub(crate) fn add_stops(&self, q: &[f64; NQ], qd: &[f64; NQ], q_force: &mut [f64; NQ]) {
        let jq: [f64; NJOINT] = std::array::from_fn(|j| q[3 + j]);
        let jqd: [f64; NJOINT] = std::array::from_fn(|j| qd[3 + j]);
        let t = crate::balance::joint_stops::stop_torques(&self.joint_ranges, &jq, &jqd);
        for j in 0..NJOINT {
            q_force[3 + j] += t[j];
        }
    }

    /// The controller's part of a step on `view` (targets, desired accelerations, the
    /// allocator): what one step commands, and the swing leg's phase for the clock.
    pub(crate) fn control(
        &self,
        p: &BalanceParams,
        view: &ControlView<'_>,
        s: &WalkerState,
        base: Option<biped_gait::JointState>,
    ) -> (BalanceStep, f64) {
        let tg = self.step_targets(p, s, base);
        let limit = crate::balance::limits::step_limits(&self.settings, &view.qd);
        let des = self.desired_accelerations(p, &tg, view, s.unloaded_s);
        let (alloc, wbc) = self.allocate(s, &tg, &des, view, limit);
        let info = BalanceStep {
            alloc,
            q_ref: tg.qr,
            qd_ref: tg.qdr,
            pitch_ref: tg.pitch_ref0,
            placement_rad: des.placement,
            strike: None,
            wbc,
            clock_rate: match &self.settings.step_timing {
                Some(st) if tg.w_place > 0.0 => st.rate(des.dcm_dev),
                _ => 1.0,
            },
        };
        (info, tg.swing_phase)
    }

    /// After the step: the QP's torques held, the gait clock advanced with the swing foot's
    /// load at the step's start (`load`, right and left), a heel strike recorded.
    pub(crate) fn finish_step(
        &self,
        p: &BalanceParams,
        s: &mut WalkerState,
        info: &mut BalanceStep,
        load: [f64; 2],
        t: f64,
        swing_phase: f64,
    ) {
        if self.settings.whole_body_qp.is_some() || self.settings.torque_rate_nm_per_ms.is_some() {
            s.held = Some(info.alloc);
        }
        if let Some(f) = &self.settings.flight {
            s.unloaded_s = if load[s.stance] < f.load_n {
                s.unloaded_s + self.plant.dt()
            } else {
                0.0
            };
        }
        let stance = s.stance;
        let clock = self.advance_clock(p, s, load[1 - stance], t, swing_phase, info.clock_rate);
        if s.stance != stance {
            info.strike = Some(s.stance);
        }
        s.clock_s = clock;
        s.steps += 1;
    }
}
