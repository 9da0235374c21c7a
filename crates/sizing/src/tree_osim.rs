//! An OpenSim 4 model as a [`Tree`] of elementary joints, for the 3-D inverse dynamics
//! ([`crate::rnea3`]).
//!
//! Each joint `parent_offset · motion · child_offset⁻¹` becomes consecutive frames:
//! - `CustomJoint`: its `SpatialTransform`'s translations (along the joint frame's axes, in
//!   the parent offset frame: `translation1..3`) first, then `rotation1..3` about their axes as
//!   a body-fixed sequence (each axis turns with the previous rotations), the way Simbody's
//!   function-based mobiliser composes them; each axis's function is one of OpenSim's function
//!   types ([`crate::osim_function`]: `Constant`, `LinearFunction`, `PolynomialFunction`,
//!   `SimmSpline`, `PiecewiseLinearFunction`, `GCVSpline`, `MultiplierFunction` of those), of
//!   at most one coordinate. Axes whose function is the constant 0 are left out. A coordinate
//!   set by a `CoordinateCouplerConstraint` (the Rajagopal patella) stays a coordinate of the
//!   tree; [`crate::coupler`] gives its motion.
//! - `PinJoint`: a rotation about the joint frame's z axis; `WeldJoint`: fixed.
//! - Any other type (BallJoint, UniversalJoint, …) or an axis depending on two coordinates
//!   cannot be mapped: [`SizingError::Joint`] names the joint.
//!
//! The last frame of a joint carries the child body (mass, COM, full inertia tensor
//! Ixx Iyy Izz Ixy Ixz Iyz). Coordinates are numbered in the order the joints list them,
//! which is OpenSim's order of the generalised forces in `inverse_dynamics.sto`.

use crate::error::SizingError;
use crate::joints::joint_err;
use crate::osim::{AxisFunction, OsimModel};
use crate::rnea3::{Frame3, Inertia3, Iso, JointKind, Tree};

/// One elementary joint: kind, unit axis, coordinate, function of it, axis name.
type Elem = (JointKind, [f64; 3], Option<usize>, AxisFunction, String);

/// Builds the tree of `m` (module header). `locked` coordinates are kept (OpenSim also
/// reports their generalised forces).
pub fn tree_from_osim(m: &OsimModel) -> Result<Tree, SizingError> {
    let mut tree = Tree {
        frames: Vec::new(),
        coordinates: Vec::new(),
        gravity_mps2: m.gravity_mps2,
    };
    // Body name → frame index of its last frame.
    let mut placed: Vec<(String, usize)> = Vec::new();
    let mut done = vec![false; m.joints.len()];
    loop {
        let mut progress = false;
        for (ji, j) in m.joints.iter().enumerate() {
            if done[ji] {
                continue;
            }
            let parent = if j.parent.body == "ground" {
                None
            } else {
                match placed.iter().find(|(n, _)| *n == j.parent.body) {
                    Some(&(_, f)) => Some(f),
                    None => continue,
                }
            };
            done[ji] = true;
            progress = true;
            let body = m.body(&j.child.body).ok_or_else(|| {
                joint_err(
                    m,
                    &j.name,
                    format!("child body `{}` is not in the BodySet", j.child.body),
                )
            })?;
            for c in &j.coordinates {
                tree.coordinates.push(c.clone());
            }
            let pre = Iso::from_xyz_body_fixed(j.parent.translation_m, j.parent.orientation_rad);
            let post =
                Iso::from_xyz_body_fixed(j.child.translation_m, j.child.orientation_rad).inverse();
            let mut elems: Vec<Elem> = Vec::new();
            match j.kind.as_str() {
                "CustomJoint" => {
                    let order = |n: &str| {
                        if n.starts_with("translation") { 0 } else { 1 }
                    };
                    let mut axes: Vec<_> = j.transform.iter().collect();
                    axes.sort_by_key(|a| (order(&a.name), a.name.clone()));
                    for a in axes {
                        if a.function == AxisFunction::Constant(0.0) {
                            continue;
                        }
                        if let AxisFunction::Unsupported(f) = &a.function {
                            return Err(joint_err(
                                m,
                                &j.name,
                                format!(
                                    "{}: function {f} is not supported (Constant, LinearFunction, PolynomialFunction, SimmSpline, NaturalCubicSpline, PiecewiseLinearFunction, GCVSpline, MultiplierFunction are)",
                                    a.name
                                ),
                            ));
                        }
                        let coord = match a.coordinates.as_slice() {
                            [] => None,
                            [c] => Some(tree.coordinate(c).ok_or_else(|| {
                                joint_err(
                                    m,
                                    &j.name,
                                    format!(
                                        "{}: coordinate `{c}` is not one of this joint's",
                                        a.name
                                    ),
                                )
                            })?),
                            more => {
                                return Err(joint_err(
                                    m,
                                    &j.name,
                                    format!(
                                        "{}: depends on {} coordinates ({}); one per axis can be mapped",
                                        a.name,
                                        more.len(),
                                        more.join(", ")
                                    ),
                                ));
                            }
                        };
                        let kind = if order(&a.name) == 0 {
                            JointKind::Prismatic
                        } else {
                            JointKind::Revolute
                        };
                        let n = (a.axis[0].powi(2) + a.axis[1].powi(2) + a.axis[2].powi(2)).sqrt();
                        if n.is_nan() || n <= 1e-12 {
                            return Err(joint_err(m, &j.name, format!("{}: zero axis", a.name)));
                        }
                        let axis = [a.axis[0] / n, a.axis[1] / n, a.axis[2] / n];
                        elems.push((kind, axis, coord, a.function.clone(), a.name.clone()));
                    }
                }
                "PinJoint" => {
                    let c = j
                        .coordinates
                        .first()
                        .ok_or_else(|| joint_err(m, &j.name, "a PinJoint needs one coordinate"))?;
                    let k = tree.coordinate(c).unwrap_or(0);
                    elems.push((
                        JointKind::Revolute,
                        [0.0, 0.0, 1.0],
                        Some(k),
                        AxisFunction::Linear { a: 1.0, b: 0.0 },
                        "rotation".into(),
                    ));
                }
                "WeldJoint" => {}
                k => {
                    return Err(joint_err(
                        m,
                        &j.name,
                        format!(
                            "joint type {k} cannot be mapped onto the 3-D tree (CustomJoint, PinJoint and WeldJoint can)"
                        ),
                    ));
                }
            }
            if elems.is_empty() {
                elems.push((
                    JointKind::Revolute,
                    [0.0, 0.0, 1.0],
                    None,
                    AxisFunction::Constant(0.0),
                    "weld".into(),
                ));
            }
            let last = elems.len() - 1;
            let mut prev = parent;
            for (e, (kind, axis, coordinate, function, aname)) in elems.into_iter().enumerate() {
                tree.frames.push(Frame3 {
                    name: format!("{}/{aname}", j.name),
                    parent: prev,
                    pre: if e == 0 { pre } else { Iso::identity() },
                    kind,
                    axis,
                    coordinate,
                    function,
                    post: if e == last { post } else { Iso::identity() },
                    body: (e == last)
                        .then(|| Inertia3::from_osim(body.mass_kg, body.com_m, body.inertia_kgm2)),
                });
                prev = Some(tree.frames.len() - 1);
            }
            placed.push((body.name.clone(), tree.frames.len() - 1));
        }
        if !progress {
            break;
        }
    }
    if let Some(ji) = done.iter().position(|d| !d) {
        let j = &m.joints[ji];
        return Err(joint_err(
            m,
            &j.name,
            format!(
                "its parent body `{}` is not reached from the ground",
                j.parent.body
            ),
        ));
    }
    tree.validate()?;
    Ok(tree)
}

/// The frame carrying body `name` (the last frame of the joint to it).
pub fn body_frame(m: &OsimModel, tree: &Tree, name: &str) -> Option<usize> {
    let j = m.joint_to(name)?;
    let prefix = format!("{}/", j.name);
    tree.frames
        .iter()
        .rposition(|f| f.name.starts_with(&prefix))
}
