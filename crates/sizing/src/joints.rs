//! Checks and reads of the OpenSim joints the planar model uses (report §3.3 body layout):
//! each must be a rotation about z by its coordinate (`PinJoint`, or a `CustomJoint` whose
//! rotation1 is the coordinate about 0 0 1) with unrotated frames; a spline-driven knee is
//! turned into a hinge at the tibia origin the splines give for the chosen knee angle.

use crate::error::SizingError;
use crate::human::KneeChoice;
use crate::osim::{AxisFunction, OsimJoint, OsimModel};

pub(crate) fn missing(m: &OsimModel, body: &str) -> SizingError {
    SizingError::MissingBody {
        origin: m.origin.clone(),
        body: body.into(),
        found: m
            .bodies
            .iter()
            .map(|b| b.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
    }
}

pub(crate) fn joint_err(m: &OsimModel, j: &str, msg: impl Into<String>) -> SizingError {
    SizingError::Joint {
        origin: m.origin.clone(),
        joint: j.into(),
        message: msg.into(),
    }
}

/// The joint whose child is `child`; it must have flat (zero) frame orientations.
pub(crate) fn planar_joint<'a>(
    m: &'a OsimModel,
    child: &str,
) -> Result<&'a OsimJoint, SizingError> {
    let j = m.joint_to(child).ok_or_else(|| {
        joint_err(
            m,
            &format!("(to {child})"),
            format!("no joint has `{child}` as its child body"),
        )
    })?;
    for (which, f) in [("parent", &j.parent), ("child", &j.child)] {
        if f.orientation_rad.iter().any(|a| a.abs() > 1e-9) {
            return Err(joint_err(
                m,
                &j.name,
                format!(
                    "{which} frame orientation {:?} rad is not supported: the planar model needs \
                     joint frames aligned with their bodies (orientation 0 0 0)",
                    f.orientation_rad
                ),
            ));
        }
    }
    Ok(j)
}

/// A 1-coordinate rotation about +z: PinJoint, or CustomJoint whose rotation1 is q about z.
pub(crate) fn check_hinge(m: &OsimModel, j: &OsimJoint) -> Result<String, SizingError> {
    let coord = j
        .coordinates
        .first()
        .cloned()
        .ok_or_else(|| joint_err(m, &j.name, "has no coordinate"))?;
    match j.kind.as_str() {
        "PinJoint" => Ok(coord),
        "CustomJoint" => {
            let r1 = j.transform.iter().find(|a| a.name == "rotation1");
            let ok = r1.is_some_and(|a| {
                a.axis == [0.0, 0.0, 1.0] && a.function == AxisFunction::Linear { a: 1.0, b: 0.0 }
            });
            if ok {
                Ok(coord)
            } else {
                Err(joint_err(
                    m,
                    &j.name,
                    "a CustomJoint must rotate by its coordinate about z (rotation1, axis 0 0 1, LinearFunction 1 0)",
                ))
            }
        }
        k => Err(joint_err(
            m,
            &j.name,
            format!("joint type {k} is not supported here; expected PinJoint or CustomJoint"),
        )),
    }
}

/// Tibia origin in the femur frame for the knee choice, m.
pub(crate) fn knee_location(
    m: &OsimModel,
    j: &OsimJoint,
    choice: KneeChoice,
) -> Result<[f64; 2], SizingError> {
    let mut h = [j.parent.translation_m[0], j.parent.translation_m[1]];
    if j.kind == "CustomJoint" {
        for (k, name) in ["translation1", "translation2"].iter().enumerate() {
            let Some(ax) = j.transform.iter().find(|a| a.name == *name) else {
                continue;
            };
            let axis_ok = ax
                .axis
                .iter()
                .enumerate()
                .all(|(i, &v)| (v - if i == k { 1.0 } else { 0.0 }).abs() < 1e-12);
            if !axis_ok {
                return Err(joint_err(
                    m,
                    &j.name,
                    format!("{name} axis must be the parent's {} axis", ["x", "y"][k]),
                ));
            }
            let v = match (&ax.function, choice) {
                (AxisFunction::Spline { spline, scale }, KneeChoice::SplineMean) => {
                    scale * spline.mean()
                }
                (f, KneeChoice::AtAngle(t)) => f.value(t).ok_or_else(|| unsupported(m, j, f))?,
                (f, KneeChoice::SplineMean) => f.value(0.0).ok_or_else(|| unsupported(m, j, f))?,
            };
            h[k] += v;
        }
    }
    let c = j.child.translation_m;
    Ok([h[0] - c[0], h[1] - c[1]])
}

pub(crate) fn unsupported(m: &OsimModel, j: &OsimJoint, f: &AxisFunction) -> SizingError {
    joint_err(
        m,
        &j.name,
        format!(
            "translation function {f:?} is not supported (Constant, LinearFunction, SimmSpline, MultiplierFunction are)"
        ),
    )
}

pub(crate) fn pelvis_names(m: &OsimModel) -> Result<[String; 3], SizingError> {
    let j = m
        .joint_to("pelvis")
        .ok_or_else(|| joint_err(m, "(to pelvis)", "no joint moves the pelvis"))?;
    match j.coordinates.as_slice() {
        [a, b, c, ..] => Ok([a.clone(), b.clone(), c.clone()]),
        _ => Err(joint_err(
            m,
            &j.name,
            "the pelvis joint needs 3 coordinates (tilt, tx, ty)",
        )),
    }
}
