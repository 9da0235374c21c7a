//! Sizing numbers of every motor of the robot's 3-D leg (issue 11), from a
//! [`Robot3Record`]: per joint peak |τ|, RMS τ, peak |ω|, peak |τ ω| and the mean ± SD torque
//! cycle over the complete strides (the same rules as [`crate::stats`]), the ankle pitch
//! torque per motor (two motors in series, `share` each), the passive ankle abduction's
//! holding torque, and the motor choice for the six motors of a leg
//! ([`crate::choose_leg_motors`]: hip flexion, abduction, rotation, knee, ankle motor A, B).
//!
//! Names: `hip_flex_r`, `hip_abd_r` (= −`hip_adduction_r`, abduction positive),
//! `hip_rot_r`, `knee_r`, `ankle_r`, `ankle_abd_r` (passive: `subtalar_angle_r`), `_l` alike.

use biped_gait::{CYCLE_POINTS, Stride, mean_sd_of, normalise_interval};
use serde::Serialize;

use crate::error::SizingError;
use crate::motor::{Catalogue, Demand, LegMotors, choose_leg_motors};
use crate::robot3::Robot3Record;
use crate::stats::JointStats;

/// (output name, tree coordinate, sign) of the 3-D joints, right leg then left.
pub const JOINTS3: [(&str, &str, f64); 12] = [
    ("hip_flex_r", "hip_flexion_r", 1.0),
    ("hip_abd_r", "hip_adduction_r", -1.0),
    ("hip_rot_r", "hip_rotation_r", 1.0),
    ("knee_r", "knee_angle_r", 1.0),
    ("ankle_r", "ankle_angle_r", 1.0),
    ("ankle_abd_r", "subtalar_angle_r", 1.0),
    ("hip_flex_l", "hip_flexion_l", 1.0),
    ("hip_abd_l", "hip_adduction_l", -1.0),
    ("hip_rot_l", "hip_rotation_l", 1.0),
    ("knee_l", "knee_angle_l", 1.0),
    ("ankle_l", "ankle_angle_l", 1.0),
    ("ankle_abd_l", "subtalar_angle_l", 1.0),
];

/// One series' numbers over the strides (all of the record where there is none).
pub fn series_stats(name: &str, t: &[f64], x: &[f64], w: &[f64], strides: &[Stride]) -> JointStats {
    let inside = |ti: f64| {
        strides.is_empty()
            || strides
                .iter()
                .any(|s| ti >= s.start_s - 1e-9 && ti <= s.end_s + 1e-9)
    };
    let (mut peak, mut signed, mut s2, mut wmax, mut pmax, mut n) =
        (0.0f64, 0.0, 0.0, 0.0f64, 0.0f64, 0usize);
    let mut points = Vec::new();
    for i in (0..t.len()).filter(|&i| inside(t[i])) {
        if x[i].abs() > peak {
            peak = x[i].abs();
            signed = x[i];
        }
        s2 += x[i] * x[i];
        wmax = wmax.max(w[i].abs());
        pmax = pmax.max((x[i] * w[i]).abs());
        points.push((x[i].abs(), w[i].abs()));
        n += 1;
    }
    let curves: Vec<Vec<f64>> = if strides.is_empty() {
        vec![normalise_interval(t, x, t[0], t[t.len() - 1], CYCLE_POINTS)]
    } else {
        strides
            .iter()
            .map(|s| normalise_interval(t, x, s.start_s, s.end_s, CYCLE_POINTS))
            .collect()
    };
    let cycle = mean_sd_of(&curves);
    let kpk = (0..cycle.mean.len())
        .max_by(|&a, &b| cycle.mean[a].abs().total_cmp(&cycle.mean[b].abs()))
        .unwrap_or(0);
    JointStats {
        joint: name.into(),
        peak_nm: peak,
        peak_signed_nm: signed,
        peak_cycle_fraction: cycle.fraction(kpk),
        rms_nm: (s2 / n.max(1) as f64).sqrt(),
        peak_speed_rad_s: wmax,
        peak_power_w: pmax,
        cycle,
        points,
    }
}

/// The 3-D sizing of one record.
#[derive(Debug, Clone, Serialize)]
pub struct Sizing3 {
    /// Where the motion came from.
    pub source: String,
    /// The twelve joints (names in [`JOINTS3`]).
    pub joints: Vec<JointStats>,
    /// Ankle pitch torque per motor (larger ankle × share), N·m.
    pub ankle_per_motor_nm: f64,
    /// Peak |torque| the passive ankle abduction must hold (larger side), N·m.
    pub passive_ankle_abduction_nm: f64,
    /// The six motors of a leg (the larger side's demand for each).
    pub leg: LegMotors,
    /// Motor mass of both legs as a fraction of the robot's mass.
    pub motor_mass_fraction: f64,
}

/// Statistics and the motor choice of a 3-D record (module header).
pub fn size_robot3(
    rec: &Robot3Record,
    strides_right: &[Stride],
    strides_left: &[Stride],
    cat: &Catalogue,
    sf: f64,
    ankle_share: f64,
    robot_mass_kg: f64,
) -> Result<Sizing3, SizingError> {
    let mut joints = Vec::new();
    for (k, (name, coord, sign)) in JOINTS3.iter().enumerate() {
        let c = rec
            .tree
            .coordinate(coord)
            .ok_or_else(|| SizingError::invalid("robot tree", format!("no coordinate {coord}")))?;
        let x: Vec<f64> = rec.generalised.iter().map(|g| sign * g[c]).collect();
        let w: Vec<f64> = rec.qd.iter().map(|v| sign * v[c]).collect();
        let strides = if k < 6 { strides_right } else { strides_left };
        joints.push(series_stats(name, &rec.time, &x, &w, strides));
    }
    let demand = |a: usize, name: &str, share: f64| -> Demand {
        let (ja, jb) = (&joints[a], &joints[a + 6]);
        Demand {
            joint: name.into(),
            peak_nm: ja.peak_nm.max(jb.peak_nm) * share,
            rms_nm: ja.rms_nm.max(jb.rms_nm) * share,
            points: ja
                .points
                .iter()
                .chain(&jb.points)
                .map(|&(t, w)| (t * share, w))
                .collect(),
        }
    };
    let demands = [
        demand(0, "hip flexion", 1.0),
        demand(1, "hip abduction", 1.0),
        demand(2, "hip rotation", 1.0),
        demand(3, "knee", 1.0),
        demand(4, "ankle pitch, motor A", ankle_share),
        demand(4, "ankle pitch, motor B", 1.0 - ankle_share),
    ];
    let leg = choose_leg_motors(cat, &demands, sf)?;
    Ok(Sizing3 {
        source: rec.source.clone(),
        ankle_per_motor_nm: joints[4].peak_nm.max(joints[10].peak_nm) * ankle_share,
        passive_ankle_abduction_nm: joints[5].peak_nm.max(joints[11].peak_nm),
        motor_mass_fraction: leg.mass_both_legs_kg / robot_mass_kg,
        leg,
        joints,
    })
}
