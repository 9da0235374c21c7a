//! What a robot measures (issue 23), and the sensor model of our plant.
//!
//! [`Sensors`]: joint angles and rates (6 + 6: hip, knee, ankle right, then left, the
//! project's signs), a trunk IMU (pitch q₃ and its rate; the specific force at the hip centre
//! in the trunk frame, forward axis (cos q₃, sin q₃), up axis (−sin q₃, cos q₃) — at rest
//! upright it reads (0, +g)), and per foot a sole force/torque sensor: the ground's force on
//! the foot along the sole (toward the toe) and normal to it (up), N, and the centre of
//! pressure along the sole from the point below the ankle, m.
//!
//! [`read_sensors`] fills them from our plant's state: the sole frame from the foot's heel
//! and toe sphere centres (the sole runs through their lowest points), the CoP s from the
//! moment of the spheres' forces about the point o below the ankle, M_o = Σ (pᵢ − o) × fᵢ =
//! s (u × F). **Simplification**: the accelerometer reads the acceleration of the previous
//! step (0.1 ms old: the plant's q̈ is known only after a step). [`SensorModel`] adds the
//! band-limited joint noise of the robustness tests and a delay of whole steps (a ring of
//! readings, no allocation per step).

use biped_contact::{ContactData, ContactModel};
use biped_dyn::{Body, Data, Model, NQ, point_position};

use crate::balance::walk::SensorNoise;
use crate::pd::NJOINT;

/// One reading of every sensor (module header).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sensors {
    /// Time, s.
    pub t: f64,
    /// Joint angles, rad.
    pub joint_q: [f64; NJOINT],
    /// Joint rates, rad/s.
    pub joint_qd: [f64; NJOINT],
    /// Trunk pitch q₃, rad.
    pub imu_pitch: f64,
    /// Trunk pitch rate q̇₃, rad/s.
    pub imu_pitch_rate: f64,
    /// Specific force at the hip centre in the trunk frame (forward, up), m/s².
    pub imu_acc: [f64; 2],
    /// Per foot (right, left): the ground's force along the sole and normal to it, N.
    pub foot_force: [[f64; 2]; 2],
    /// Per foot: centre of pressure along the sole from the point below the ankle, m (0
    /// when the foot is unloaded).
    pub foot_cop: [f64; 2],
}

impl Sensors {
    /// The first non-finite field, by name, if any.
    pub fn non_finite(&self) -> Option<&'static str> {
        let all = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let checks: [(&'static str, bool); 8] = [
            ("t", self.t.is_finite()),
            ("joint_q", all(&self.joint_q)),
            ("joint_qd", all(&self.joint_qd)),
            ("imu_pitch", self.imu_pitch.is_finite()),
            ("imu_pitch_rate", self.imu_pitch_rate.is_finite()),
            ("imu_acc", all(&self.imu_acc)),
            (
                "foot_force",
                all(&self.foot_force[0]) && all(&self.foot_force[1]),
            ),
            ("foot_cop", all(&self.foot_cop)),
        ];
        checks.iter().find(|c| !c.1).map(|c| c.0)
    }
}

/// The sole frame of `foot` (0 right, 1 left) at the kinematics in `data`: the point o
/// below the ankle on the sole line, the unit vector u along the sole (heel → toe) and the
/// sole normal n (up when the foot is flat).
pub fn sole_frame(
    model: &Model,
    contact: &ContactModel,
    data: &Data,
    foot: usize,
) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let (heel, toe) = (&contact.spheres[2 * foot], &contact.spheres[2 * foot + 1]);
    let body = heel.body;
    let ch = point_position(model, data, body, heel.center_local_m);
    let ct = point_position(model, data, body, toe.center_local_m);
    let (dx, dy) = (ct[0] - ch[0], ct[1] - ch[1]);
    let len = dx.hypot(dy);
    let u = [dx / len, dy / len];
    let n = [-u[1], u[0]];
    // Below the ankle: the ankle's point at the sole's depth (the centres' local y less the
    // radius), in the foot's frame.
    let depth = heel.center_local_m[1] - heel.radius_m;
    let o = point_position(model, data, body, [0.0, depth]);
    (o, u, n)
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The sensors of our plant at the kinematics and contact of `data` / `cdata` (evaluated at
/// `q`, `q̇`), with `qdd_prev` the generalised acceleration of the previous step (module
/// header), at time `t`.
pub fn read_sensors(
    model: &Model,
    contact: &ContactModel,
    (data, cdata): (&Data, &ContactData),
    (q, qd, qdd_prev): (&[f64; NQ], &[f64; NQ], &[f64; NQ]),
    t: f64,
) -> Sensors {
    let (s3, c3) = q[2].sin_cos();
    let f = [qdd_prev[0], qdd_prev[1] + model.gravity_mps2];
    let mut out = Sensors {
        t,
        joint_q: std::array::from_fn(|j| q[3 + j]),
        joint_qd: std::array::from_fn(|j| qd[3 + j]),
        imu_pitch: q[2],
        imu_pitch_rate: qd[2],
        imu_acc: [c3 * f[0] + s3 * f[1], -s3 * f[0] + c3 * f[1]],
        ..Sensors::default()
    };
    for foot in 0..2 {
        let (o, u, n) = sole_frame(model, contact, data, foot);
        let mut fw = [0.0; 2];
        let mut m_o = 0.0;
        for k in 2 * foot..2 * foot + 2 {
            let sp = &cdata.spheres[k];
            if sp.normal_n > 0.0 {
                fw[0] += sp.force_n[0];
                fw[1] += sp.force_n[1];
                m_o += cross([sp.point_m[0] - o[0], sp.point_m[1] - o[1]], sp.force_n);
            }
        }
        out.foot_force[foot] = [fw[0] * u[0] + fw[1] * u[1], fw[0] * n[0] + fw[1] * n[1]];
        let uxf = cross(u, fw);
        out.foot_cop[foot] = if uxf.abs() > 1e-9 { m_o / uxf } else { 0.0 };
    }
    out
}

/// Longest sensor delay, steps (10 ms at 0.1 ms).
pub const MAX_DELAY_STEPS: usize = 100;

/// Our plant's sensor model: joint noise and a delay of whole steps (module header).
#[derive(Debug, Clone)]
pub struct SensorModel {
    noise: Option<SensorNoise>,
    delay: usize,
    ring: Box<[Sensors; MAX_DELAY_STEPS + 1]>,
    written: usize,
}

impl SensorModel {
    /// Noise of `noise_rad` RMS per joint angle (seeded; 0: none) and `delay_steps` ≤
    /// [`MAX_DELAY_STEPS`] steps of delay.
    pub fn new(noise_rad: f64, seed: u64, delay_steps: usize) -> Self {
        SensorModel {
            noise: (noise_rad > 0.0).then(|| SensorNoise::new(noise_rad, seed)),
            delay: delay_steps.min(MAX_DELAY_STEPS),
            ring: Box::new([Sensors::default(); MAX_DELAY_STEPS + 1]),
            written: 0,
        }
    }

    /// Adds the noise to a true reading and returns the reading `delay` steps old (the
    /// oldest one until the delay has filled).
    pub fn measure(&mut self, truth: Sensors) -> Sensors {
        let mut s = truth;
        if let Some(nz) = &self.noise {
            let (n, nd) = nz.at(s.t);
            for j in 0..NJOINT {
                s.joint_q[j] += n[j];
                s.joint_qd[j] += nd[j];
            }
        }
        let len = self.delay + 1;
        self.ring[self.written % len] = s;
        self.written += 1;
        let oldest = self.written.saturating_sub(len);
        self.ring[oldest % len]
    }
}

/// The foot bodies, right then left.
pub const FEET: [Body; 2] = [Body::RightFoot, Body::LeftFoot];
