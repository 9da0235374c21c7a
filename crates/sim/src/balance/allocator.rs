//! The torque allocator of one control step (issue 10; split out of the step, issue 23),
//! chosen once by the settings: **computed torque** — the six torques that realise the
//! desired accelerations with the measured contact force, D q̈_d + C q̇ + G − J_cᵀ F = [0; τ]
//! (report eq. 3.26), within the motor limits ([`allocate_torques`]) — or the **whole-body
//! QP** ([`crate::balance::wbc`]), which chooses the torques and the loaded spheres' forces
//! together every `every_steps` steps, its torques held in between, with the torque-rate
//! bound from the last solve. A failed QP falls back to computed torque, flagged.
//!
//! With `BalanceSettings::torque_rate_nm_per_ms` the computed torque keeps each torque
//! within r·dt of the last step's (the allocation's box, not a filter after it).
//!
//! With a planned stride and `planned_force_share` s > 0, the contact force in the computed
//! torque is (1 − s) × measured + s × the plan's sphere forces at the clock.

use biped_dyn::NQ;

use crate::balance::accel::Desired;
use crate::balance::alloc::{AllocInput, AllocOutput, allocate_torques};
use crate::balance::control::{Walker, WalkerState};
use crate::balance::targets::StepTargets;
use crate::balance::view::ControlView;
use crate::balance::wbc::{WbcTask, wbc_torques};
use crate::balance::wbc_sets::contact_sets;
use crate::pd::NJOINT;
use crate::qp::DenseQp;

/// The allocation and, on the steps that solve the QP, its engaged spheres and forces.
pub(crate) type Allocation = (AllocOutput, (u8, [f64; 8]));

impl Walker {
    /// The torques of one step (module header); `limit`: this step's torque limits.
    pub(crate) fn allocate(
        &self,
        s: &WalkerState,
        tg: &StepTargets,
        des: &Desired,
        v: &ControlView<'_>,
        limit: [f64; NJOINT],
    ) -> Allocation {
        let set = &self.settings;
        let m = &self.plant.model;
        let contact = &self.plant.contact;
        let d = v.data;
        let c = s.clock_s;
        let plan = self.plan.as_deref();
        let share = set.planned_force_share;
        let mut q_contact = v.q_contact;
        if let (Some(plan), true) = (plan, share > 0.0) {
            let planned =
                crate::stride::sample::sphere_forces_generalised(contact, m, d, &plan.forces(c));
            for i in 0..NQ {
                q_contact[i] = (1.0 - share) * q_contact[i] + share * planned[i];
            }
        }
        // Between two solves of the whole-body QP its torques are held.
        let held = set.whole_body_qp.and_then(|w| {
            s.held
                .filter(|_| !s.steps.is_multiple_of(u64::from(w.every_steps)))
        });
        let mut wbc_info = (0u8, [0.0; 8]);
        let dt = self.plant.dt();
        let wbc_alloc = set.whole_body_qp.as_ref().and_then(|wset| {
            if let Some(h) = held {
                return Some(h);
            }
            let f_ref = plan.map_or([0.0; 8], |pl| pl.forces(c));
            let (engaged, landing) = contact_sets(wset, v.contact, &f_ref, &tg.gait);
            let task = WbcTask {
                acc: des.acc,
                com_acc_x: tg.a_com_ref - wset.com_kp * des.dev_d - wset.com_kd * des.dev_v,
                engaged,
                landing,
                f_ref,
                limit,
                // The rate bound from the last solve's torques, r · (every_steps · dt).
                // The QP's own bound, else the allocation's (`torque_rate_nm_per_ms`).
                prev: wset
                    .torque_rate_nm_per_ms
                    .or(set.torque_rate_nm_per_ms)
                    .and_then(|r| {
                        let per_solve_ms = f64::from(wset.every_steps) * dt * 1e3;
                        s.held.map(|h| (h.tau, r * per_solve_ms))
                    }),
            };
            // The QP's buffers only on the steps that solve it (off the heap).
            let mut qp = DenseQp::default();
            let o = wbc_torques(wset, m, contact, (d, v.contact), &task, &mut qp).ok()?;
            wbc_info = (engaged, o.force);
            Some(o.alloc)
        });
        let alloc = match wbc_alloc {
            Some(a) => a,
            None => {
                let mut hh = [0.0; NQ];
                for i in 0..NQ {
                    hh[i] = d.cqd[i] + d.g[i];
                }
                let mut a = allocate_torques(&AllocInput {
                    d: &d.d,
                    h: hh,
                    q_contact,
                    acc: des.acc,
                    limit,
                    stance_hip: des.stance_hip_free.then_some(3 * tg.stance),
                    // The rate bound from the last step's torques, r · dt.
                    band: set.torque_rate_nm_per_ms.and_then(|r| {
                        s.held
                            .map(|h| crate::balance::alloc::rate_band(&h.tau, r * dt * 1e3, &limit))
                    }),
                });
                // A failed QP falls back to computed torque (flagged).
                a.singular |= set.whole_body_qp.is_some();
                a
            }
        };
        (alloc, wbc_info)
    }
}
