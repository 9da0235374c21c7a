//! The controller's state estimate from [`Sensors`] alone (issue 23): stance-leg kinematics
//! fused with the IMU, then the model's terms at the estimate.
//!
//! - Pitch and joints as measured: q₃ = IMU pitch, q̇₃ = gyro, q₄…₉ and their rates from the
//!   joint sensors.
//! - Base velocity: a loaded foot's centre of pressure does not move (no slip), so the hip's
//!   velocity is minus that point's velocity at zero base velocity, v_kin = −J_p,rot q̇_rot
//!   (the point's Jacobian without the two base columns), weighted by the feet's normal loads
//!   (feet below `CONTACT_N` ignored). The IMU predicts v⁻ = v + h (R(q₃) f + g) (f the
//!   specific force in the trunk frame); the estimate is the complementary blend v = v⁻ +
//!   (h/τ)(v_kin − v⁻) in contact, v⁻ in flight (τ = [`BLEND_S`]).
//! - Base position: integrated from the velocity; it enters nothing the controller computes
//!   (D, C q̇, G and the COM's offset from the ankle are translation-invariant), so its drift
//!   is harmless.
//! - Contact: the generalised force J_copᵀ F of each foot's sensed force at its CoP; for the
//!   whole-body QP, each foot's force split between its heel and toe spheres by the CoP, the
//!   sphere depths from the static penetration of their loads and, unloaded, from their
//!   height above the ground line through the lowest loaded sphere (level ground assumed:
//!   **simplification**, the estimator knows no slope).

use biped_contact::{ContactData, ContactModel, SphereForce, static_penetration};
use biped_dyn::{
    Data, Model, NQ, add_point_force, compute_terms, kinematics, point_position, point_velocity,
};

use crate::balance::sensors::{FEET, Sensors, sole_frame};
use crate::balance::view::ControlView;

/// A foot whose normal load is below this is not a stance anchor, N.
pub const CONTACT_N: f64 = 30.0;
/// Time constant of the kinematic correction of the IMU's velocity, s.
pub const BLEND_S: f64 = 0.02;

/// The estimator's memory and buffers (allocated once).
#[derive(Debug, Clone)]
pub struct KinematicEstimator {
    /// Estimated q, q̇.
    pub q: [f64; NQ],
    /// Estimated q̇.
    pub qd: [f64; NQ],
    data: Data,
    cdata: ContactData,
    q_contact: [f64; NQ],
    last_t: Option<f64>,
}

impl KinematicEstimator {
    /// An estimator for `model`.
    pub fn new(model: &Model) -> Self {
        KinematicEstimator {
            q: [0.0; NQ],
            qd: [0.0; NQ],
            data: Data::new(model),
            cdata: ContactData::default(),
            q_contact: [0.0; NQ],
            last_t: None,
        }
    }

    /// Forgets the past: the next [`Self::update`] starts from the kinematic velocity alone.
    pub fn reset(&mut self) {
        self.last_t = None;
        self.q = [0.0; NQ];
        self.qd = [0.0; NQ];
    }

    /// The velocity of a stance point of each loaded foot at zero base velocity, weighted by
    /// load: −Σ wᵢ v_pᵢ (module header); `None` with no foot loaded.
    fn kinematic_velocity(
        &mut self,
        model: &Model,
        contact: &ContactModel,
        s: &Sensors,
    ) -> Option<[f64; 2]> {
        let mut qd0 = self.qd;
        qd0[0] = 0.0;
        qd0[1] = 0.0;
        kinematics(model, &mut self.data, &self.q, &qd0);
        let mut v = [0.0; 2];
        let mut w = 0.0;
        for foot in 0..2 {
            let load = s.foot_force[foot][1];
            if load < CONTACT_N {
                continue;
            }
            let (o, u, _) = sole_frame(model, contact, &self.data, foot);
            let p = [
                o[0] + s.foot_cop[foot] * u[0],
                o[1] + s.foot_cop[foot] * u[1],
            ];
            let vp = point_velocity(&self.data, FEET[foot], p);
            v[0] -= load * vp[0];
            v[1] -= load * vp[1];
            w += load;
        }
        (w > 0.0).then(|| [v[0] / w, v[1] / w])
    }

    /// The estimate at `s` and the view the controller reads (module header).
    pub fn update<'a>(
        &'a mut self,
        model: &Model,
        contact: &ContactModel,
        s: &Sensors,
    ) -> ControlView<'a> {
        self.q[2] = s.imu_pitch;
        self.qd[2] = s.imu_pitch_rate;
        for j in 0..6 {
            self.q[3 + j] = s.joint_q[j];
            self.qd[3 + j] = s.joint_qd[j];
        }
        let v_kin = self.kinematic_velocity(model, contact, s);
        let v = match (self.last_t, v_kin) {
            (None, Some(vk)) => vk,
            (None, None) => [0.0; 2],
            (Some(t0), vk) => {
                let h = (s.t - t0).max(0.0);
                let (s3, c3) = s.imu_pitch.sin_cos();
                let f = s.imu_acc;
                let a = [
                    c3 * f[0] - s3 * f[1],
                    s3 * f[0] + c3 * f[1] - model.gravity_mps2,
                ];
                let pred = [self.qd[0] + h * a[0], self.qd[1] + h * a[1]];
                match vk {
                    Some(vk) => {
                        let k = (h / BLEND_S).min(1.0);
                        [
                            pred[0] + k * (vk[0] - pred[0]),
                            pred[1] + k * (vk[1] - pred[1]),
                        ]
                    }
                    None => pred,
                }
            }
        };
        if let Some(t0) = self.last_t {
            let h = (s.t - t0).max(0.0);
            self.q[0] += h * v[0];
            self.q[1] += h * v[1];
        }
        self.qd[0] = v[0];
        self.qd[1] = v[1];
        self.last_t = Some(s.t);
        compute_terms(model, &mut self.data, &self.q, &self.qd);
        self.contact_from_sensors(model, contact, s);
        ControlView {
            q: self.q,
            qd: self.qd,
            joint_q: s.joint_q,
            joint_qd: s.joint_qd,
            data: &self.data,
            contact: &self.cdata,
            q_contact: self.q_contact,
            foot_load_n: [s.foot_force[0][1], s.foot_force[1][1]],
        }
    }

    /// The generalised contact force and the per-sphere contact of the sensed feet.
    fn contact_from_sensors(&mut self, model: &Model, contact: &ContactModel, s: &Sensors) {
        self.q_contact = [0.0; NQ];
        let mut ground_y = f64::INFINITY;
        let mut bottoms = [[0.0; 2]; 4];
        for (k, sph) in contact.spheres.iter().enumerate() {
            let c = point_position(model, &self.data, sph.body, sph.center_local_m);
            bottoms[k] = [c[0], c[1] - sph.radius_m];
        }
        for foot in 0..2 {
            let [f_along, f_normal] = s.foot_force[foot];
            let (o, u, n) = sole_frame(model, contact, &self.data, foot);
            let fw = [
                f_along * u[0] + f_normal * n[0],
                f_along * u[1] + f_normal * n[1],
            ];
            let p = [
                o[0] + s.foot_cop[foot] * u[0],
                o[1] + s.foot_cop[foot] * u[1],
            ];
            if f_normal > 0.0 {
                add_point_force(&self.data, FEET[foot], p, fw, &mut self.q_contact);
            }
            // Heel/toe split by the CoP between the two spheres' positions along the sole.
            let (h, t) = (2 * foot, 2 * foot + 1);
            let along = |k: usize| (bottoms[k][0] - o[0]) * u[0] + (bottoms[k][1] - o[1]) * u[1];
            let (sh, st) = (along(h), along(t));
            let w_toe = ((s.foot_cop[foot] - sh) / (st - sh)).clamp(0.0, 1.0);
            for (k, w) in [(h, 1.0 - w_toe), (t, w_toe)] {
                let fk = [w * fw[0], w * fw[1]];
                let nk = (w * f_normal).max(0.0);
                self.cdata.spheres[k] = SphereForce {
                    normal_n: nk,
                    friction_n: w * f_along,
                    point_m: bottoms[k],
                    force_n: fk,
                    depth_m: if nk > 0.0 {
                        static_penetration(&contact.params, nk)
                    } else {
                        -1.0
                    },
                    ..SphereForce::default()
                };
                if nk > CONTACT_N {
                    ground_y = ground_y.min(bottoms[k][1] + self.cdata.spheres[k].depth_m);
                }
            }
        }
        if ground_y.is_finite() {
            for k in 0..4 {
                if self.cdata.spheres[k].normal_n <= 0.0 {
                    self.cdata.spheres[k].depth_m = ground_y - bottoms[k][1];
                }
            }
        }
        for foot in 0..2 {
            self.cdata.feet[foot].normal_n = s.foot_force[foot][1];
        }
    }
}
