//! Full 3-D segment inertias of the robot's four segment types from an OpenSim model's bodies
//! (issue 11; the planar counterpart is `tools/derive_robot.py` / [`crate::HumanModel`]).
//! `fixtures/robot.json` uses `planar/subject01.osim`, the model its planar table comes from
//! (its bodies carry full tensors), so the tensors' Izz are the planar table's inertias.
//!
//! Same grouping as the planar table: trunk = pelvis + torso (lumbar 0), thigh = femur, shank
//! = tibia, foot = talus + calcn + toes (right side; the left mirrors Ixz, Iyz), merged about
//! the group's COM by the parallel-axis theorem in 3-D,
//! `I_c = Σ_i [I_i + m_i (|d_i|² E − d_i d_iᵀ)]`, `d_i = c_i − c`, with the bodies placed by
//! the joint offsets at zero angles (all joint frames of subject01 are unrotated). The robot's
//! values are these × k·l² (k = m_robot/m_human, l = H_robot/H_human: geometric similarity,
//! [`crate::scale_body`]); `fixtures/robot.json` holds them as `segments.*.inertia_3d_kgm2`
//! (checked in `tests/inertia3.rs`).

use nalgebra::{Matrix3, Vector3};

use crate::error::SizingError;
use crate::joints::{joint_err, missing};
use crate::osim::OsimModel;

/// One body placed in a group frame: mass, COM, inertia about its COM.
type Part = (f64, Vector3<f64>, Matrix3<f64>);

fn tensor(i: [f64; 6]) -> Matrix3<f64> {
    Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2])
}

/// Mass, COM and inertia about the COM of several parts (3-D parallel axes).
pub fn merge3(parts: &[Part]) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let m: f64 = parts.iter().map(|p| p.0).sum();
    let c = parts.iter().map(|p| p.0 * p.1).sum::<Vector3<f64>>() / m;
    let mut i = Matrix3::zeros();
    for (mi, ci, ii) in parts {
        let d = ci - c;
        i += ii + *mi * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    }
    (m, c, i)
}

/// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` of a tensor.
pub fn six(i: &Matrix3<f64>) -> [f64; 6] {
    [
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 2)],
    ]
}

/// Human-size 3-D inertias (trunk, thigh, shank, foot) about each group's COM (module header).
pub fn segment_inertias_3d(m: &OsimModel) -> Result<[[f64; 6]; 4], SizingError> {
    let body = |n: &str| m.body(n).ok_or_else(|| missing(m, n));
    let joint = |child: &str| {
        m.joint_to(child).ok_or_else(|| {
            joint_err(
                m,
                &format!("(to {child})"),
                format!("no joint has `{child}` as its child"),
            )
        })
    };
    let part = |n: &str, origin: Vector3<f64>| -> Result<Part, SizingError> {
        let b = body(n)?;
        Ok((
            b.mass_kg,
            origin + Vector3::from(b.com_m),
            tensor(b.inertia_kgm2),
        ))
    };
    let v = Vector3::from;
    let back = joint("torso")?;
    let torso_o = v(back.parent.translation_m) - v(back.child.translation_m);
    let trunk = merge3(&[part("pelvis", Vector3::zeros())?, part("torso", torso_o)?]);
    let thigh = part("femur_r", Vector3::zeros())?;
    let shank = part("tibia_r", Vector3::zeros())?;
    let ankle = joint("talus_r")?;
    let talus_o = -v(ankle.child.translation_m);
    let sub = joint("calcn_r")?;
    let calcn_o = talus_o + v(sub.parent.translation_m) - v(sub.child.translation_m);
    let mut parts = vec![part("talus_r", talus_o)?, part("calcn_r", calcn_o)?];
    if m.body("toes_r").is_some() {
        let mtp = joint("toes_r")?;
        let toes_o = calcn_o + v(mtp.parent.translation_m) - v(mtp.child.translation_m);
        parts.push(part("toes_r", toes_o)?);
    }
    let foot = merge3(&parts);
    Ok([six(&trunk.2), six(&thigh.2), six(&shank.2), six(&foot.2)])
}
