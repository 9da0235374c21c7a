//! Robot sizing records (report §1.3): the human walk applied to the robot.
//!
//! Scaling, as the report does it: lengths ÷ λ (λ = H_human / H_robot), walking speed ÷ λ
//! with the cadence kept (time unchanged, so joint angles and rates are the human's),
//! ground reaction forces × the weight ratio μ = m_robot / m_human, the centre of pressure
//! moved onto the robot's foot: `p_robot = ankle_robot + (p_human − ankle_human) / λ`,
//! free moments × μ/λ.
//!
//! Two sources: a recorded human walk ([`scale_human_record`], from the pipeline's
//! [`HumanId`]) and the embedded gait fixture ([`embedded_record`]: the periodic mean stride
//! of `biped_gait::ReferenceTrajectory` with the mean stance force of
//! `biped_gait::StanceGrf`, the same stance for both feet, its CoP `x` ahead of the ankle on the
//! ground line, the lowest contact-sphere bottom over the record; rates and accelerations by
//! the same 6 Hz filter and differences as recorded data).

use biped_dyn::{Body, Data, Model, NQ, kinematics, point_position};
use biped_gait::{
    DEFAULT_CUTOFF_HZ, ReferenceTrajectory, Scaling, StanceGrf, Stride, TimeScaling, derivatives,
    interpolate_linear,
};
use biped_model::Robot;

use crate::error::SizingError;
use crate::inverse::{FootLoad2, Loads, Motion};
use crate::pipeline::HumanId;

/// A robot record ready for inverse dynamics, with its strides.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotRecord {
    /// Motion in the robot's q.
    pub motion: Motion,
    /// Scaled loads.
    pub loads: Loads,
    /// Right strides (heel strike to heel strike), s.
    pub strides_right: Vec<Stride>,
    /// Left strides, s.
    pub strides_left: Vec<Stride>,
    /// Where the record came from.
    pub source: String,
}

/// Scales a recorded human walk to `robot` (module header). `strides` are the human strides
/// (time is unchanged by the scaling).
pub fn scale_human_record(
    hid: &HumanId,
    robot: &Robot,
    strides_right: Vec<Stride>,
    strides_left: Vec<Stride>,
) -> Result<RobotRecord, SizingError> {
    let lambda = hid.human.robot.height_m / robot.height_m;
    let mu = robot.total_mass_kg / hid.human.robot.total_mass_kg;
    let hm = Model::new(&hid.human.robot)?;
    let rm = Model::new(robot)?;
    let (mut hd, mut rd) = (Data::new(&hm), Data::new(&rm));
    let d = hid.human.thigh_offset_rad;
    let m = &hid.motion;
    let mut out = Motion {
        time: m.time.clone(),
        ..Default::default()
    };
    let mut loads = Loads::default();
    for i in 0..m.time.len() {
        let (mut q, mut qd, mut qdd) = (m.q[i], m.qd[i], m.qdd[i]);
        for k in 0..2 {
            q[k] /= lambda;
            qd[k] /= lambda;
            qdd[k] /= lambda;
        }
        // Back to OpenSim's joint angles (the robot's angles equal them).
        q[3] -= d;
        q[4] += d;
        q[6] -= d;
        q[7] += d;
        kinematics(&hm, &mut hd, &m.q[i], &m.qd[i]);
        kinematics(&rm, &mut rd, &q, &qd);
        for (foot, src, dst) in [
            (Body::RightFoot, &hid.loads.right, &mut loads.right),
            (Body::LeftFoot, &hid.loads.left, &mut loads.left),
        ] {
            dst.push(src[i].map(|l| {
                let ah = point_position(&hm, &hd, foot, [0.0, 0.0]);
                let ar = point_position(&rm, &rd, foot, [0.0, 0.0]);
                FootLoad2 {
                    force_n: [l.force_n[0] * mu, l.force_n[1] * mu],
                    cop_m: [
                        ar[0] + (l.cop_m[0] - ah[0]) / lambda,
                        ar[1] + (l.cop_m[1] - ah[1]) / lambda,
                    ],
                    free_moment_nm: l.free_moment_nm * mu / lambda,
                }
            }));
        }
        out.q.push(q);
        out.qd.push(qd);
        out.qdd.push(qdd);
    }
    Ok(RobotRecord {
        motion: out,
        loads,
        strides_right,
        strides_left,
        source: format!("recorded human walk scaled to the robot (λ = {lambda:.4}, μ = {mu:.4})"),
    })
}

/// The embedded gait fixture on `robot`: `n_strides` periodic strides sampled at
/// `sample_hz` (module header).
pub fn embedded_record(
    robot: &Robot,
    sample_hz: f64,
    n_strides: usize,
) -> Result<RobotRecord, SizingError> {
    if !(sample_hz.is_finite() && sample_hz >= 20.0) || n_strides == 0 {
        return Err(SizingError::invalid(
            "embedded_record",
            format!("needs sample_hz ≥ 20 and ≥ 1 stride, got {sample_hz} Hz, {n_strides}"),
        ));
    }
    let scaling = Scaling::to_robot(robot, TimeScaling::KeepCadence);
    let reference = ReferenceTrajectory::embedded(scaling)?;
    let stance = StanceGrf::embedded(scaling)?;
    let period = reference.stride_time_s();
    let stance_frac = stance.stance_time_s / period;
    let left_phase = reference.left_phase();
    let model = Model::new(robot)?;
    let mut data = Data::new(&model);
    let n = (n_strides as f64 * period * sample_hz).round() as usize + 1;
    // Ground line: the hip height standing straight below the mean hip height is not it
    // (the knee bends in stance); take the lowest contact-sphere bottom of either foot over
    // the record.
    let ground = lowest_sole(robot, &reference, sample_hz, n)?;
    let mut rec = RobotRecord {
        motion: Motion::default(),
        loads: Loads::default(),
        strides_right: (0..n_strides).map(|k| Stride { start_s: k as f64 * period, end_s: (k + 1) as f64 * period, toe_off_s: Some((k as f64 + stance_frac) * period) }).collect(),
        strides_left: (0..n_strides.saturating_sub(1))
            .map(|k| Stride { start_s: (k as f64 + left_phase) * period, end_s: (k as f64 + 1.0 + left_phase) * period, toe_off_s: Some((k as f64 + left_phase + stance_frac) * period) })
            .collect(),
        source: "embedded gait fixture (fixtures/gait: subject01 mean stride and mean stance GRF) scaled to the robot".into(),
    };
    // Positions from the periodic reference; rates and accelerations from the same 6 Hz
    // zero-lag filter and differences as the recorded data (this also smooths the small
    // kink the periodic fit leaves at heel strike).
    let mut cols = (0..NQ)
        .map(|_| Vec::with_capacity(n))
        .collect::<Vec<Vec<f64>>>();
    for i in 0..n {
        let t = i as f64 / sample_hz;
        let (j, _, _) = reference.eval(t);
        let (p, _, _) = reference.pelvis(t).ok_or_else(|| {
            SizingError::invalid(
                "embedded gait fixture",
                "has no pelvis path (pelvis_tilt, hip_tx, hip_ty)",
            )
        })?;
        for k in 0..3 {
            cols[k].push(p[k]);
        }
        for k in 0..6 {
            cols[3 + k].push(j[k]);
        }
    }
    let ders = cols
        .iter()
        .map(|c| derivatives(c, 1.0 / sample_hz, DEFAULT_CUTOFF_HZ))
        .collect::<Result<Vec<_>, _>>()?;
    for i in 0..n {
        let t = i as f64 / sample_hz;
        let q: [f64; NQ] = std::array::from_fn(|k| ders[k].q[i]);
        let qd: [f64; NQ] = std::array::from_fn(|k| ders[k].qd[i]);
        let qdd: [f64; NQ] = std::array::from_fn(|k| ders[k].qdd[i]);
        kinematics(&model, &mut data, &q, &qd);
        for (foot, phase, dst) in [
            (Body::RightFoot, 0.0, &mut rec.loads.right),
            (Body::LeftFoot, left_phase, &mut rec.loads.left),
        ] {
            let u = (t / period - phase).rem_euclid(1.0) / stance_frac;
            dst.push((u <= 1.0).then(|| {
                let fx = interpolate_linear(&stance.fraction, &stance.fx_n, u);
                let fy = interpolate_linear(&stance.fraction, &stance.fy_n, u);
                let cx = interpolate_linear(&stance.fraction, &stance.cop_x_from_ankle_m, u);
                // CoP cx ahead of the ankle (world x), on the ground line below the foot.
                let a = point_position(&model, &data, foot, [0.0, 0.0]);
                FootLoad2 {
                    force_n: [fx, fy],
                    cop_m: [a[0] + cx, ground],
                    free_moment_nm: 0.0,
                }
            }));
        }
        rec.motion.time.push(t);
        rec.motion.q.push(q);
        rec.motion.qd.push(qd);
        rec.motion.qdd.push(qdd);
    }
    Ok(rec)
}

/// Lowest contact-sphere bottom (world y) of either foot over `n` samples of `reference`.
fn lowest_sole(
    robot: &Robot,
    reference: &ReferenceTrajectory,
    sample_hz: f64,
    n: usize,
) -> Result<f64, SizingError> {
    let model = Model::new(robot)?;
    let mut data = Data::new(&model);
    let mut low = f64::INFINITY;
    for i in 0..n {
        let t = i as f64 / sample_hz;
        let (j, _, _) = reference.eval(t);
        let Some((p, _, _)) = reference.pelvis(t) else {
            break;
        };
        let mut q = [0.0; NQ];
        q[..3].copy_from_slice(&p);
        q[3..].copy_from_slice(&j);
        kinematics(&model, &mut data, &q, &[0.0; NQ]);
        for foot in [Body::RightFoot, Body::LeftFoot] {
            for c in [robot.contact.heel_m, robot.contact.toe_m] {
                low = low.min(point_position(&model, &data, foot, c)[1] - robot.contact.radius_m);
            }
        }
    }
    Ok(low)
}
