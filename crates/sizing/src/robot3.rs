//! The 3-D human walk applied to the robot's 3-D leg ([`crate::robot_tree3`]) for sizing
//! every motor (issue 11), with the report's scaling (as [`crate::scale_human_record`] in the
//! plane): lengths ÷ λ (λ = H_human / H_robot), time and angles unchanged (cadence kept),
//! forces × μ = m_robot / m_human, moments × μ/λ, the centre of pressure moved with the foot,
//! `p_robot = ankle_robot + (p_human − ankle_human) / λ`.
//!
//! Coordinate map (OpenSim → robot, same names and signs, report Fig. 1.3 axes): the base is
//! the hip centre (midpoint of the two hip joint centres), its position `o + R h` from the
//! pelvis origin o, pelvis rotation R and hip midpoint h in the pelvis frame, with
//! `v = v_o + ω × Rh`, `a = a_o + α × Rh + ω × (ω × Rh)` (then ÷ λ); pelvis tilt, list,
//! rotation → base rotations; hip_flexion/adduction/rotation → the hip's three motors (hip
//! abduction = −adduction); knee_angle → knee; ankle_angle → ankle pitch (two motors in
//! series); subtalar_angle → the passive ankle abduction. The lumbar and mtp joints have no
//! robot counterpart (the robot's trunk is rigid, its foot one body).

use biped_model::Robot;
use nalgebra::Vector3;

use crate::error::SizingError;
use crate::human3::Human3Id;
use crate::rnea3::{Tree, TreeData, Wrench3, kinematics3, rnea3};
use crate::tree_robot::{BASE3, LEG3, robot_tree3};

/// A robot 3-D record with its inverse dynamics.
#[derive(Debug, Clone)]
pub struct Robot3Record {
    /// The robot's tree.
    pub tree: Tree,
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Coordinates, rates, accelerations per sample (tree order).
    pub q: Vec<Vec<f64>>,
    /// Rates.
    pub qd: Vec<Vec<f64>>,
    /// Accelerations.
    pub qdd: Vec<Vec<f64>>,
    /// Generalised forces per sample (tree order).
    pub generalised: Vec<Vec<f64>>,
    /// Where it came from.
    pub source: String,
}

fn need(tree: &Tree, name: &str, what: &str) -> Result<usize, SizingError> {
    tree.coordinate(name).ok_or_else(|| {
        SizingError::invalid(
            what,
            format!("the 3-D model has no coordinate `{name}`: its joints cannot be mapped onto the robot's leg (pelvis 6 DOF, hip_flexion/adduction/rotation, knee_angle, ankle_angle, subtalar_angle per side)"),
        )
    })
}

/// Scales the 3-D human record onto `robot` and runs the 3-D inverse dynamics (module
/// header). `human_height_m` is the subject's standing height (not in an `.osim` file).
pub fn scale_human3_to_robot(
    hid: &Human3Id,
    robot: &Robot,
    human_mass_kg: f64,
    human_height_m: f64,
) -> Result<Robot3Record, SizingError> {
    let h = &hid.tree;
    let what = "3-D model";
    let lambda = human_height_m / robot.height_m;
    let mu = robot.total_mass_kg / human_mass_kg;
    let rt = robot_tree3(robot);
    rt.validate()?;
    let pelvis_frame = h
        .frames
        .iter()
        .rposition(|f| f.coordinate == Some(need(h, "pelvis_rotation", what).unwrap_or(usize::MAX)))
        .ok_or_else(|| SizingError::invalid(what, "no frame is turned by pelvis_rotation"))?;
    // Hip midpoint in the pelvis frame: the hips' joint offsets.
    let hip_pre = |side: &str| {
        h.frames
            .iter()
            .find(|f| f.name.starts_with(&format!("hip_{side}/")))
            .map(|f| f.pre.p)
    };
    let (Some(hr), Some(hl)) = (hip_pre("r"), hip_pre("l")) else {
        return Err(SizingError::invalid(what, "needs joints hip_r and hip_l"));
    };
    let hmid = 0.5 * (hr + hl);
    let map: Vec<(usize, usize)> = {
        let mut v = Vec::new();
        for n in ["pelvis_tilt", "pelvis_list", "pelvis_rotation"] {
            v.push((need(h, n, what)?, need(&rt, n, "robot tree")?));
        }
        for side in ["r", "l"] {
            for n in LEG3 {
                let name = format!("{n}_{side}");
                v.push((need(h, &name, what)?, need(&rt, &name, "robot tree")?));
            }
        }
        v
    };
    let ankle_h = |side: &str| {
        h.frames
            .iter()
            .position(|f| f.name.starts_with(&format!("ankle_{side}/")))
    };
    let (Some(ah_r), Some(ah_l)) = (ankle_h("r"), ankle_h("l")) else {
        return Err(SizingError::invalid(
            what,
            "needs joints ankle_r and ankle_l",
        ));
    };
    let calcn = |side: &str| {
        h.frames
            .iter()
            .rposition(|f| f.name.starts_with(&format!("subtalar_{side}/")))
    };
    let (Some(c_r), Some(c_l)) = (calcn("r"), calcn("l")) else {
        return Err(SizingError::invalid(
            what,
            "needs joints subtalar_r and subtalar_l (calcn)",
        ));
    };
    let (ar_r, ar_l) = (
        rt.frame("ankle_angle_r").unwrap_or(0),
        rt.frame("ankle_angle_l").unwrap_or(0),
    );
    let (fr_r, fr_l) = (
        rt.frame("foot_r").unwrap_or(0),
        rt.frame("foot_l").unwrap_or(0),
    );
    let mut hd = TreeData::new(h);
    let mut rd = TreeData::new(&rt);
    let nr = rt.coordinates.len();
    let mut out = Robot3Record {
        tree: rt.clone(),
        time: hid.time.clone(),
        q: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
        generalised: Vec::new(),
        source: format!(
            "recorded 3-D human walk scaled to the robot (λ = {lambda:.4}, μ = {mu:.4})"
        ),
    };
    let grf = &hid.grf;
    for i in 0..hid.time.len() {
        kinematics3(h, &mut hd, &hid.q[i], &hid.qd[i], &hid.qdd[i])?;
        let (r, o, w, v, al, a) = (
            hd.r[pelvis_frame],
            hd.o[pelvis_frame],
            hd.w[pelvis_frame],
            hd.v[pelvis_frame],
            hd.al[pelvis_frame],
            hd.a[pelvis_frame],
        );
        let rh = r * hmid;
        let p = (o + rh) / lambda;
        let pv = (v + w.cross(&rh)) / lambda;
        let pa = (a + al.cross(&rh) + w.cross(&w.cross(&rh))) / lambda;
        let (mut q, mut qd, mut qdd) = (vec![0.0; nr], vec![0.0; nr], vec![0.0; nr]);
        for k in 0..3 {
            let j = need(&rt, BASE3[k], "robot tree")?;
            q[j] = p[k];
            qd[j] = pv[k];
            qdd[j] = pa[k];
        }
        for &(src, dst) in &map {
            q[dst] = hid.q[i][src];
            qd[dst] = hid.qd[i][src];
            qdd[dst] = hid.qdd[i][src];
        }
        // Robot kinematics for the ankle positions.
        kinematics3(&rt, &mut rd, &q, &qd, &qdd)?;
        let mut loads = Vec::with_capacity(2);
        for (foot, ah, ar, fr, cf) in [
            (&grf.right, ah_r, ar_r, fr_r, c_r),
            (&grf.left, ah_l, ar_l, fr_l, c_l),
        ] {
            if let Some(wh) = crate::human3::wrench_at(&grf.time, foot, hid.time[i], cf) {
                let ankle_h = hd.o[ah];
                let ankle_r = rd.o[ar];
                let pt = ankle_r + (Vector3::from(wh.point_m) - ankle_h) / lambda;
                loads.push(Wrench3 {
                    frame: fr,
                    force_n: wh.force_n.map(|f| f * mu),
                    point_m: [pt[0], pt[1], pt[2]],
                    moment_nm: wh.moment_nm.map(|m| m * mu / lambda),
                });
            }
        }
        let mut g = vec![0.0; nr];
        rnea3(&rt, &mut rd, &q, &qd, &qdd, &loads, &mut g)?;
        out.q.push(q);
        out.qd.push(qd);
        out.qdd.push(qdd);
        out.generalised.push(g);
    }
    Ok(out)
}
