//! What the balance controller knows at one control step (issue 23): the estimated
//! generalised state (q, q̇ of eq. 3.1 — the base x_UB, y_UB, pitch and the six joints), the
//! *measured* joint angles and rates its PD errors use, the model's terms evaluated at the
//! estimate (D, C q̇, G, point kinematics: [`biped_dyn::Data`]), the contact (per sphere and
//! as the generalised force J_cᵀ F on eq. 3.26's right-hand side) and each foot's normal load
//! (the heel-strike detector's input).
//!
//! Two sources fill it: the oracle — our plant's true state and its own contact model, which
//! reproduces the walk of the step function it was split from bit for bit — and a state
//! estimator fed only by [`crate::balance::sensors::Sensors`] (module
//! [`crate::balance::estimator`]).

use biped_contact::ContactData;
use biped_dyn::{Data, NQ};

use crate::pd::NJOINT;

/// The controller's view of one step (module header).
#[derive(Debug, Clone, Copy)]
pub struct ControlView<'a> {
    /// Estimated q (eq. 3.1).
    pub q: [f64; NQ],
    /// Estimated q̇.
    pub qd: [f64; NQ],
    /// Measured joint angles (hip, knee, ankle right, then left), rad.
    pub joint_q: [f64; NJOINT],
    /// Measured joint rates, rad/s.
    pub joint_qd: [f64; NJOINT],
    /// The model's terms and kinematics at (q, q̇).
    pub data: &'a Data,
    /// The contact of each sphere at (q, q̇) (the whole-body QP's contact sets read it).
    pub contact: &'a ContactData,
    /// The generalised contact force, N / N·m (eq. 3.26's J_GRFᵀ F).
    pub q_contact: [f64; NQ],
    /// Normal load of each foot (right, left), N.
    pub foot_load_n: [f64; 2],
}
