//! # biped-contact — Hunt–Crossley foot–ground contact (report §3.5)
//!
//! Heel and toe of each foot are spheres (R = 0.03 m in the report) on a ground plane of
//! given height and slope. Per sphere: the Hunt–Crossley normal force (eq. 3.28) with δ̇
//! positive while penetrating, clamped at zero before friction, and the Simbody/OpenSim
//! friction law (eq. 3.29) evaluated on the slip speed and applied against the slip
//! direction (`contact-control-pso.md` §1). The generalised force J_GRFᵀ F_GRF
//! (eq. 3.21–3.24) uses `biped-dyn`'s point kinematics. Parameters in SI, settable as k or
//! as OpenSim's E (k = 0.4714·√R·E); preset [`ContactParams::scone_h0918m`].
//!
//! In a simulation step, [`FootContact`] is a [`biped_dyn::GeneralisedForce`]; combine it
//! with joint torques in one closure:
//! ```
//! use biped_contact::{ContactModel, ContactParams, FootContact, Ground};
//! use biped_dyn::{Data, GeneralisedForce, Integrator, Method, Model, State, step};
//! let model = Model::new(&biped_model::Robot::default_robot().unwrap()).unwrap();
//! let cm = ContactModel::new(&model, ContactParams::scone_h0918m(), Ground::flat()).unwrap();
//! let mut data = Data::new(&model);
//! let mut contact = FootContact::new(&cm);
//! let mut s = State { t: 0.0, q: model.standing_configuration(0.0), qd: [0.0; 9] };
//! let integ = Integrator::new(Method::SemiImplicitEuler, 1e-4).unwrap();
//! let mut forces = |m: &Model, d: &Data, t: f64, q: &[f64; 9], qd: &[f64; 9], out: &mut [f64; 9]| {
//!     contact.add(m, d, t, q, qd, out);
//!     for i in 3..9 { out[i] += -800.0 * q[i] - 20.0 * qd[i]; } // joint PD
//! };
//! step(&model, &mut data, &integ, &mut s, &mut forces).unwrap();
//! ```

mod error;
mod feet;
mod law;
mod params;
mod stance;

pub use error::ContactError;
pub use feet::{
    ContactData, ContactModel, FootContact, FootForce, SPHERE_NAMES, Sphere, SphereForce,
    contact_forces,
};
pub use law::{friction_coefficient, friction_force, normal_force, static_penetration};
pub use params::{ContactParams, Ground, stiffness_from_opensim};
pub use stance::{balanced_stance, leaning_pose};
