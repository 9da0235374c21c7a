//! # biped-dyn — planar 9-DOF floating-base dynamics (report chapter 3)
//!
//! The sagittal model of the report: seven bodies (trunk, two thighs, shanks, feet), nine
//! generalised coordinates in the report's order (eq. 3.1)
//! q = (x_UB, y_UB, q_UB, q_rh, q_rk, q_ra, q_lh, q_lk, q_la) with (x_UB, y_UB) the hip
//! centre in the world, and the Lagrange equations D(q) q̈ + C(q, q̇) q̇ + G(q) = Q
//! (eq. 3.26), with
//! - D(q) = Σ_j I_j Jθ_jᵀ Jθ_j + Jᵀ M J (eq. 3.11–3.12, 3.27) — [`mass_matrix`],
//! - C(q, q̇) = Jᵀ M J̇ (eq. 3.27) — [`coriolis_matrix`], and C q̇ with G(q) = J_yᵀ (m g)
//!   (eq. 3.17–3.19) — [`bias_forces`],
//! - J = ∂x_seg/∂qᵀ (eq. 3.13) and J̇q̇ from the tree — [`kinematics`],
//! - Q = τ_joint + J_GRFᵀ F_GRF (eq. 3.20–3.24) — [`add_point_force`] and
//!   [`GeneralisedForce`].
//!
//! Model/Data split: a [`Model`] is built once from a [`biped_model::Robot`] and shared; a
//! [`Data`] holds every buffer (one per thread), so [`step`] allocates nothing. The 9×9
//! Cholesky is faer's in-place factorisation ([`solve`]).
//!
//! ```
//! use biped_dyn::{Data, Integrator, Method, Model, State, step};
//! let robot = biped_model::Robot::default_robot().unwrap();
//! let model = Model::new(&robot).unwrap();
//! let mut data = Data::new(&model);
//! let integ = Integrator::new(Method::Rk4, 1e-4).unwrap();
//! let mut s = State { t: 0.0, q: model.standing_configuration(0.5), qd: [0.0; 9] };
//! // Joint torques (and contact) go in through a closure adding into Q.
//! let mut torques = |_: &Model, _: &Data, _t: f64, q: &[f64; 9], qd: &[f64; 9], out: &mut [f64; 9]| {
//!     for i in 3..9 { out[i] += -100.0 * q[i] - 5.0 * qd[i]; }
//! };
//! step(&model, &mut data, &integ, &mut s, &mut torques).unwrap();
//! assert!(s.qd[1] < 0.0); // falling
//! ```

mod bias;
mod composite;
mod data;
mod dynamics;
mod energy;
mod error;
mod integrate;
mod kinematics;
mod mass;
mod mjcf;
mod model;
pub mod solve;
mod urdf;
mod validate;

pub use bias::bias_forces;
pub use composite::composite_terms;
pub use data::{Data, State, check_finite};
pub use dynamics::{
    compute_terms, forward_dynamics, inverse_dynamics, joint_torque_vector, solve_accelerations,
};
pub use energy::{angular_momentum_about_com, kinetic_energy, linear_momentum, potential_energy};
pub use error::DynError;
pub use integrate::{
    DEFAULT_MAX_KINETIC_ENERGY_J, GeneralisedForce, Integrator, Method, NoForce, accelerations,
    run, step, step_with_terms,
};
pub use kinematics::{
    add_point_force, angle_jacobian, center_of_mass, kinematics, point_bias_acceleration,
    point_jacobian, point_position, point_velocity,
};
pub use mass::{com_jacobian_dot, coriolis_matrix, mass_matrix, mass_matrix_body_sum};
pub use mjcf::{
    CAPSULE_SOLIMP, CAPSULE_SOLREF, LIMIT_SOLIMP, LIMIT_SOLREF, MJCF_TIMESTEP_S, MjcfGround,
    MujocoContact, SOLIMP, mjcf, mujoco_contact, sole_height_m, sole_invweight0,
};
pub use model::{Body, COORD_NAMES, Model, NB, NJ, NQ, to_array};
pub use urdf::{leg_joint_limits, urdf};
pub use validate::{Validation, validate};
