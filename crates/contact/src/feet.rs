//! The robot's four foot spheres on the ground (report §3.5, eq. 3.21–3.24): per-sphere
//! penetration, normal and friction forces, their generalised force J_GRFᵀ F_GRF, and per
//! foot the ground reaction force and centre of pressure.
//!
//! Each sphere (heel, toe of each foot, centres fixed in the foot frame) is tested against
//! the ground plane: δ = R − h(centre), δ̇ = −(v·n). The force acts at the contact point
//! c − (R − δ/2)·n (half way into the overlap, as Simbody's sphere–half-space contact) and
//! the slip velocity is that material point's tangential velocity. The generalised force of
//! F = F_N n + F_t t at that point is added with [`biped_dyn::add_point_force`], i.e.
//! J_GRFᵀ F with J_GRF the point Jacobian (eq. 3.23). The CoP of a foot is the
//! normal-force-weighted mean of its contact points projected on the ground.

use biped_dyn::{
    Body, Data, GeneralisedForce, Model, NQ, add_point_force, point_position, point_velocity,
};

use crate::error::{ContactError, check};
use crate::law::{friction_force, normal_force};
use crate::params::{ContactParams, Ground};

/// Sphere order in every array: right heel, right toe, left heel, left toe.
pub const SPHERE_NAMES: [&str; 4] = ["right_heel", "right_toe", "left_heel", "left_toe"];

/// One contact sphere fixed on a body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Body carrying the sphere.
    pub body: Body,
    /// Centre in the body frame (from the ankle for a foot), m.
    pub center_local_m: [f64; 2],
    /// Radius, m.
    pub radius_m: f64,
}

/// Immutable contact description: parameters, ground and the four spheres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    /// Law parameters.
    pub params: ContactParams,
    /// Ground plane.
    pub ground: Ground,
    /// Right heel, right toe, left heel, left toe.
    pub spheres: [Sphere; 4],
}

impl ContactModel {
    /// The robot's heel and toe spheres (from the robot description in `model`).
    pub fn new(model: &Model, params: ContactParams, ground: Ground) -> Result<Self, ContactError> {
        let radius_m = check("radius_m", model.sphere_radius_m, true)?;
        let s = |body, c| Sphere {
            body,
            center_local_m: c,
            radius_m,
        };
        Ok(ContactModel {
            params,
            ground,
            spheres: [
                s(Body::RightFoot, model.heel_m),
                s(Body::RightFoot, model.toe_m),
                s(Body::LeftFoot, model.heel_m),
                s(Body::LeftFoot, model.toe_m),
            ],
        })
    }
}

/// Per-sphere result of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SphereForce {
    /// Penetration δ, m (negative: the gap).
    pub depth_m: f64,
    /// δ̇, m/s (positive while penetrating).
    pub depth_rate_mps: f64,
    /// Normal force F_N ≥ 0, N (eq. 3.28).
    pub normal_n: f64,
    /// Friction force along the ground tangent, N (eq. 3.29, against the slip).
    pub friction_n: f64,
    /// Signed tangential slip velocity of the contact point, m/s.
    pub slip_mps: f64,
    /// Contact point (world), m.
    pub point_m: [f64; 2],
    /// Force on the foot in world coordinates, N.
    pub force_n: [f64; 2],
}

/// Per-foot ground reaction.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootForce {
    /// Ground reaction force on the foot (world x, y), N.
    pub grf_n: [f64; 2],
    /// Sum of the normal forces, N.
    pub normal_n: f64,
    /// Sum of the friction forces (along the ground), N.
    pub friction_n: f64,
    /// Centre of pressure on the ground (world), m; `None` without load.
    pub cop_m: Option<[f64; 2]>,
}

/// Outputs of the last contact evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactData {
    /// Right heel, right toe, left heel, left toe.
    pub spheres: [SphereForce; 4],
    /// Right foot, left foot.
    pub feet: [FootForce; 2],
}

/// Evaluates the four contacts from the kinematics in `data` (call
/// [`biped_dyn::kinematics`] first), writes the per-sphere and per-foot outputs into `out`
/// and adds J_GRFᵀ F_GRF into `q_out`. Allocation-free.
pub fn contact_forces(
    cm: &ContactModel,
    model: &Model,
    data: &Data,
    out: &mut ContactData,
    q_out: &mut [f64; NQ],
) {
    let n = cm.ground.normal();
    let t = cm.ground.tangent();
    for (k, sph) in cm.spheres.iter().enumerate() {
        let c = point_position(model, data, sph.body, sph.center_local_m);
        let depth = sph.radius_m - cm.ground.height_above(c);
        let so = &mut out.spheres[k];
        so.depth_m = depth;
        if depth <= 0.0 {
            *so = SphereForce {
                depth_m: depth,
                ..SphereForce::default()
            };
            continue;
        }
        let arm = sph.radius_m - 0.5 * depth;
        let p = [c[0] - arm * n[0], c[1] - arm * n[1]];
        let v = point_velocity(data, sph.body, p);
        let depth_rate = -(v[0] * n[0] + v[1] * n[1]);
        let slip = v[0] * t[0] + v[1] * t[1];
        let fn_ = normal_force(&cm.params, depth, depth_rate);
        let ft = friction_force(&cm.params, fn_, slip);
        let f = [fn_ * n[0] + ft * t[0], fn_ * n[1] + ft * t[1]];
        add_point_force(data, sph.body, p, f, q_out);
        *so = SphereForce {
            depth_m: depth,
            depth_rate_mps: depth_rate,
            normal_n: fn_,
            friction_n: ft,
            slip_mps: slip,
            point_m: p,
            force_n: f,
        };
    }
    for foot in 0..2 {
        let (a, b) = (&out.spheres[2 * foot], &out.spheres[2 * foot + 1]);
        let normal = a.normal_n + b.normal_n;
        let cop = (normal > 0.0).then(|| {
            let s = (a.normal_n * cm.ground.along(a.point_m)
                + b.normal_n * cm.ground.along(b.point_m))
                / normal;
            cm.ground.point_at(s)
        });
        out.feet[foot] = FootForce {
            grf_n: [a.force_n[0] + b.force_n[0], a.force_n[1] + b.force_n[1]],
            normal_n: normal,
            friction_n: a.friction_n + b.friction_n,
            cop_m: cop,
        };
    }
}

/// The contact as a [`GeneralisedForce`] for the integrators; `out` holds the outputs of
/// the last evaluation (for RK4: the last stage).
#[derive(Debug, Clone, Copy)]
pub struct FootContact<'a> {
    /// The contact description.
    pub model: &'a ContactModel,
    /// Outputs of the last evaluation.
    pub out: ContactData,
}

impl<'a> FootContact<'a> {
    /// A contact force source for `model`.
    pub fn new(model: &'a ContactModel) -> Self {
        FootContact {
            model,
            out: ContactData::default(),
        }
    }
}

impl GeneralisedForce for FootContact<'_> {
    fn add(
        &mut self,
        model: &Model,
        data: &Data,
        _t: f64,
        _q: &[f64; NQ],
        _qd: &[f64; NQ],
        q_out: &mut [f64; NQ],
    ) {
        contact_forces(self.model, model, data, &mut self.out, q_out);
    }
}
