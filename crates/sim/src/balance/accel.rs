//! The desired accelerations of one control step (issue 10; split out of the step, issue 23):
//! a = q̈_ref + k_p e + k_d ė for five joints and the trunk pitch, from the step's targets
//! ([`crate::balance::targets`]) and what the controller knows ([`ControlView`]):
//!
//! - trunk pitch: a₃ = p̈_ref + k_p,trunk (p_ref + lean − q₃) + k_d,trunk (ṗ_ref − q̇₃);
//! - swing thigh in the world frame (SIMBICON): θ_d = p_ref + q_ref,hip + c_d (d − d_ref) +
//!   c_v (v − v_ref) after the reference toe-off, d and v the COM's position from the stance
//!   ankle and its velocity (Yin, Loken, van de Panne 2007);
//! - stance hip: free under computed torque (it holds the trunk), tracked under the QP — and
//!   under computed torque too while the stance foot is unloaded (the unloaded-stance rule,
//!   [`crate::balance::flight`]), the trunk pitch then free instead;
//! - stance ankle: its target moved by the foot's world-angle error × `foot_gain`;
//! - the others: joint PD on the measured joint angles and rates.
//!
//! The joint errors use the *measured* joint values (`ControlView::joint_q`, noise
//! included); the base and the COM come from the estimate.

use biped_dyn::{NQ, center_of_mass, linear_momentum};

use crate::balance::control::Walker;
use crate::balance::params::BalanceParams;
use crate::balance::targets::StepTargets;
use crate::balance::view::ControlView;
use crate::pd::NJOINT;

/// The desired accelerations and the placement law's terms.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Desired {
    /// Desired q̈ (NaN where free: x_UB, y_UB and, under computed torque, the stance hip).
    pub(crate) acc: [f64; NQ],
    /// Foot-placement offset on the swing thigh, rad.
    pub(crate) placement: f64,
    /// COM position from the stance ankle minus its reference, m.
    pub(crate) dev_d: f64,
    /// COM velocity minus its reference, m/s.
    pub(crate) dev_v: f64,
    /// The divergent component of motion's deviation, ξ − ξ_ref = (d − d_ref) + (v − v_ref)/ω,
    /// ω = √(g / z_COM), m.
    pub(crate) dcm_dev: f64,
    /// Whether the stance hip's acceleration is free (computed torque, stance foot loaded).
    pub(crate) stance_hip_free: bool,
}

impl Walker {
    /// The desired accelerations (module header).
    pub(crate) fn desired_accelerations(
        &self,
        p: &BalanceParams,
        tg: &StepTargets,
        v: &ControlView<'_>,
        unloaded_s: f64,
    ) -> Desired {
        let m = &self.plant.model;
        let d = v.data;
        let (q, qd) = (&v.q, &v.qd);
        let (qr, qdr, qddr) = (&tg.qr, &tg.qdr, &tg.qddr);
        let (pr, pdr, pddr) = (tg.pr, tg.pdr, tg.pddr);
        let (stance, swing) = (tg.stance, tg.swing);
        // Foot placement from the COM relative to the stance ankle.
        let com = center_of_mass(m, d);
        let mom = linear_momentum(m, d);
        let ankle = d.joint_pos_m[if stance == 0 { 2 } else { 4 }];
        let dev_d = com[0] - ankle[0] - tg.d_ref;
        let dev_v = mom[0] / m.total_mass_kg - tg.v_ref;
        let placement = tg.w_place * (p.c_d * dev_d + p.c_v * dev_v);
        let omega = (m.gravity_mps2 / com[1].max(0.05)).sqrt();
        let dcm_dev = dev_d + dev_v / omega;
        let mut acc = [f64::NAN; NQ];
        let qp = self.settings.whole_body_qp.is_some();
        let unloaded = !qp
            && self
                .settings
                .flight
                .is_some_and(|f| f.active(v.foot_load_n[stance], unloaded_s));
        let stance_hip_free = !unloaded;
        let a_pitch = pddr + p.trunk_kp * (pr + p.lean_rad - q[2]) + p.trunk_kd * (pdr - qd[2]);
        acc[2] = a_pitch;
        for j in 0..NJOINT {
            let qm = v.joint_q[j];
            let qdm = v.joint_qd[j];
            let leg = j / 3;
            if j % 3 == 0 && leg == swing {
                // Swing thigh in the world frame.
                let e = pr + qr[j] + placement - (q[2] + qm);
                let ed = pdr + qdr[j] - (qd[2] + qdm);
                let a_world = pddr + qddr[j] + p.kp[j] * e + p.kd[j] * ed;
                acc[3 + j] = a_world - a_pitch;
            } else if j % 3 == 0 && leg == stance {
                // Free: the stance hip holds the trunk (computed torque); tracked too by the
                // whole-body QP, which weighs it against the trunk pitch.
                if qp || unloaded {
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
        if unloaded {
            acc[2] = f64::NAN;
        }
        Desired {
            stance_hip_free,
            acc,
            placement,
            dev_d,
            dev_v,
            dcm_dev,
        }
    }
}
