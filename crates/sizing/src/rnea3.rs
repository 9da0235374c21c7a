//! Three-dimensional recursive Newton–Euler inverse dynamics over a tree of elementary joints
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §5.3, written with world-frame
//! vectors; Craig, *Introduction to Robotics*, 3rd ed., §6.5).
//!
//! A [`Tree`] is a list of frames in topological order. Frame i hangs from its parent frame
//! (or the ground) by `X_i = X_parent · pre_i · motion_i(s_i) · post_i`, where `motion` is a
//! rotation about a unit axis by s or a translation along it by s, and `s = f_i(q_k)` a
//! function of one coordinate (`q + offset` for a DH joint, `a q + b` or a SimmSpline for an
//! OpenSim CustomJoint axis, a constant for a locked one). A frame may carry a rigid body
//! (mass, COM and full 3×3 inertia about the COM, in the frame).
//!
//! Forward pass (parent before child, world frame, r the offset of the new origin):
//! `ω = ω_p + u ṡ`, `α = α_p + u s̈ + ω_p × u ṡ` (revolute);
//! `a = a_p + α_p × r + ω_p × (ω_p × r)` for a rigid offset, plus `2 ω_p × u ṡ + u s̈` for a
//! prismatic one; `ṡ = f′ q̇`, `s̈ = f″ q̇² + f′ q̈`.
//! Body wrench at the COM c: `F = m (a_c − g)`, `N = I_w α + ω × I_w ω`, `I_w = R I Rᵀ`.
//! Backward pass (child before parent), about each frame origin o:
//! `f_i = F_i + Σ f_child − Σ F_ext`,
//! `n_i = N_i + (c − o) × F_i + Σ [n_child + (o_child − o) × f_child] − Σ [(x − o) × F_ext + M_ext]`.
//! Generalised force of coordinate k: `Q_k = Σ_{i: f_i uses q_k} f_i′ · (u · n_i(about the
//! joint point))` (revolute) or `f_i′ · (u · f_i)` (prismatic). With six base frames from the
//! ground (three translations, three rotations) the first six Q are the base residuals.
//! Allocation-free per sample once [`TreeData`] exists.

use nalgebra::{Matrix3, Vector3};

use crate::error::SizingError;
use crate::osim::AxisFunction;
pub use crate::spatial::{Inertia3, Iso, rot};

/// How a frame moves relative to its joint frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation by s about the axis.
    Revolute,
    /// Translation by s along the axis.
    Prismatic,
}

/// One elementary joint and the frame (and body) it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame3 {
    /// Name (for messages and outputs).
    pub name: String,
    /// Parent frame index, `None` for the ground.
    pub parent: Option<usize>,
    /// Fixed transform from the parent frame to the joint frame.
    pub pre: Iso,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Coordinate index driving s (None: s = function value at 0, fixed).
    pub coordinate: Option<usize>,
    /// s as a function of the coordinate.
    pub function: AxisFunction,
    /// Fixed transform from the moved joint frame to this frame.
    pub post: Iso,
    /// Body carried by this frame (None: massless).
    pub body: Option<Inertia3>,
}

/// A tree of elementary joints with its coordinate names.
#[derive(Debug, Clone, PartialEq)]
pub struct Tree {
    /// Frames, parents before children.
    pub frames: Vec<Frame3>,
    /// Coordinate names, in Q's order.
    pub coordinates: Vec<String>,
    /// Gravity in the world, m/s².
    pub gravity_mps2: [f64; 3],
}

/// An external load on a frame's body, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrench3 {
    /// Frame the load acts on.
    pub frame: usize,
    /// Force, N.
    pub force_n: [f64; 3],
    /// Point of application, world, m.
    pub point_m: [f64; 3],
    /// Free moment, N·m.
    pub moment_nm: [f64; 3],
}

/// Buffers of the RNEA (one per thread).
#[derive(Debug, Clone)]
pub struct TreeData {
    /// World rotation of each frame.
    pub r: Vec<Matrix3<f64>>,
    /// World origin of each frame, m.
    pub o: Vec<Vector3<f64>>,
    /// Angular velocity, rad/s.
    pub w: Vec<Vector3<f64>>,
    /// Origin velocity, m/s.
    pub v: Vec<Vector3<f64>>,
    /// Angular acceleration.
    pub al: Vec<Vector3<f64>>,
    /// Origin acceleration.
    pub a: Vec<Vector3<f64>>,
    jp: Vec<Vector3<f64>>,
    u: Vec<Vector3<f64>>,
    f: Vec<Vector3<f64>>,
    n: Vec<Vector3<f64>>,
}

impl TreeData {
    /// Buffers sized for `tree`.
    pub fn new(tree: &Tree) -> Self {
        let n = tree.frames.len();
        let z = vec![Vector3::zeros(); n];
        TreeData {
            r: vec![Matrix3::identity(); n],
            o: z.clone(),
            w: z.clone(),
            v: z.clone(),
            al: z.clone(),
            a: z.clone(),
            jp: z.clone(),
            u: z.clone(),
            f: z.clone(),
            n: z,
        }
    }
}

/// s, f′, f″ of a function at q (second derivative of a SimmSpline by a central difference of
/// its exact slope, h = 1e-6 rad).
pub fn function_derivatives(f: &AxisFunction, q: f64) -> Result<(f64, f64, f64), SizingError> {
    Ok(match f {
        AxisFunction::Constant(v) => (*v, 0.0, 0.0),
        AxisFunction::Linear { a, b } => (a * q + b, *a, 0.0),
        AxisFunction::Spline { spline, scale } => {
            let h = 1e-6;
            (
                scale * spline.value(q),
                scale * spline.slope(q),
                scale * (spline.slope(q + h) - spline.slope(q - h)) / (2.0 * h),
            )
        }
        AxisFunction::Unsupported(n) => {
            return Err(SizingError::invalid(
                "tree",
                format!("function {n} cannot be evaluated"),
            ));
        }
        // OpenSim's other function types (`crate::osim_function`): exact derivatives.
        other => other
            .derivatives(q)
            .ok_or_else(|| SizingError::invalid("tree", "a function cannot be evaluated"))?,
    })
}

impl Tree {
    /// Checks indices, axes and masses; the error names the frame.
    pub fn validate(&self) -> Result<(), SizingError> {
        for (i, f) in self.frames.iter().enumerate() {
            let field = || format!("tree.frames[{i}] ({})", f.name);
            if f.parent.is_some_and(|p| p >= i) {
                return Err(SizingError::invalid(
                    field(),
                    "parent must come before its child",
                ));
            }
            if f.coordinate.is_some_and(|c| c >= self.coordinates.len()) {
                return Err(SizingError::invalid(
                    field(),
                    "coordinate index out of range",
                ));
            }
            let n = Vector3::from(f.axis).norm();
            if !n.is_finite() || (n - 1.0).abs() >= 1e-6 {
                return Err(SizingError::invalid(
                    field(),
                    format!("axis {:?} must be a unit vector", f.axis),
                ));
            }
            if let Some(b) = &f.body
                && !(b.mass_kg >= 0.0 && b.mass_kg.is_finite())
            {
                return Err(SizingError::invalid(field(), "mass must be finite and ≥ 0"));
            }
        }
        Ok(())
    }

    /// Frame index by name.
    pub fn frame(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// Coordinate index by name.
    pub fn coordinate(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c == name)
    }
}

/// Forward kinematics with velocities and accelerations into `d` (module header).
pub fn kinematics3(
    tree: &Tree,
    d: &mut TreeData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<(), SizingError> {
    for (i, fr) in tree.frames.iter().enumerate() {
        let (rp, op, wp, vp, alp, ap) = match fr.parent {
            Some(p) => (d.r[p], d.o[p], d.w[p], d.v[p], d.al[p], d.a[p]),
            None => (
                Matrix3::identity(),
                Vector3::zeros(),
                Vector3::zeros(),
                Vector3::zeros(),
                Vector3::zeros(),
                Vector3::zeros(),
            ),
        };
        let (s, ds, dds) = match fr.coordinate {
            Some(k) => {
                let (s, f1, f2) = function_derivatives(&fr.function, q[k])?;
                (s, f1 * qd[k], f2 * qd[k] * qd[k] + f1 * qdd[k])
            }
            None => (function_derivatives(&fr.function, 0.0)?.0, 0.0, 0.0),
        };
        // Joint frame.
        let r_off = rp * fr.pre.p;
        let rj = rp * fr.pre.r;
        let oj = op + r_off;
        let vj = vp + wp.cross(&r_off);
        let aj = ap + alp.cross(&r_off) + wp.cross(&wp.cross(&r_off));
        let u = rj * Vector3::from(fr.axis);
        let (rm, om, w, vm, al, am) = match fr.kind {
            JointKind::Revolute => (
                rj * rot(Vector3::from(fr.axis), s),
                oj,
                wp + u * ds,
                vj,
                alp + u * dds + wp.cross(&(u * ds)),
                aj,
            ),
            JointKind::Prismatic => {
                let e = u * s;
                (
                    rj,
                    oj + e,
                    wp,
                    vj + wp.cross(&e) + u * ds,
                    alp,
                    aj + alp.cross(&e)
                        + wp.cross(&wp.cross(&e))
                        + 2.0 * wp.cross(&(u * ds))
                        + u * dds,
                )
            }
        };
        let r2 = rm * fr.post.p;
        d.jp[i] = om;
        d.u[i] = u;
        d.r[i] = rm * fr.post.r;
        d.o[i] = om + r2;
        d.w[i] = w;
        d.v[i] = vm + w.cross(&r2);
        d.al[i] = al;
        d.a[i] = am + al.cross(&r2) + w.cross(&w.cross(&r2));
    }
    Ok(())
}

/// Generalised forces `Q` (length = number of coordinates) at one instant (module header).
pub fn rnea3(
    tree: &Tree,
    d: &mut TreeData,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    loads: &[Wrench3],
    out: &mut [f64],
) -> Result<(), SizingError> {
    let nc = tree.coordinates.len();
    if q.len() != nc || qd.len() != nc || qdd.len() != nc || out.len() != nc {
        return Err(SizingError::invalid(
            "rnea3",
            format!("q, q̇, q̈ and the output need {nc} values (the tree's coordinates)"),
        ));
    }
    kinematics3(tree, d, q, qd, qdd)?;
    let g = Vector3::from(tree.gravity_mps2);
    for (i, fr) in tree.frames.iter().enumerate() {
        let (mut f, mut n) = (Vector3::zeros(), Vector3::zeros());
        if let Some(b) = &fr.body {
            let rc = d.r[i] * Vector3::from(b.com_m);
            let ac = d.a[i] + d.al[i].cross(&rc) + d.w[i].cross(&d.w[i].cross(&rc));
            let iw = d.r[i] * Matrix3::from(b.inertia_kgm2).transpose() * d.r[i].transpose();
            f = b.mass_kg * (ac - g);
            n = iw * d.al[i] + d.w[i].cross(&(iw * d.w[i])) + rc.cross(&f);
        }
        d.f[i] = f;
        d.n[i] = n;
    }
    for l in loads {
        let i = l.frame;
        if i >= tree.frames.len() {
            return Err(SizingError::invalid(
                "rnea3",
                "load on a frame that does not exist",
            ));
        }
        let fe = Vector3::from(l.force_n);
        let arm = Vector3::from(l.point_m) - d.o[i];
        d.f[i] -= fe;
        d.n[i] -= arm.cross(&fe) + Vector3::from(l.moment_nm);
    }
    out.iter_mut().for_each(|x| *x = 0.0);
    for i in (0..tree.frames.len()).rev() {
        let fr = &tree.frames[i];
        // Moment about the joint point.
        let nj = d.n[i] + (d.o[i] - d.jp[i]).cross(&d.f[i]);
        if let Some(k) = fr.coordinate {
            let (_, f1, _) = function_derivatives(&fr.function, q[k])?;
            let t = match fr.kind {
                JointKind::Revolute => d.u[i].dot(&nj),
                JointKind::Prismatic => d.u[i].dot(&d.f[i]),
            };
            out[k] += f1 * t;
        }
        if let Some(p) = fr.parent {
            let (fi, ni) = (d.f[i], d.n[i]);
            d.f[p] += fi;
            d.n[p] += ni + (d.o[i] - d.o[p]).cross(&fi);
        }
    }
    Ok(())
}

/// Kinetic energy ½ Σ (m |v_c|² + ωᵀ I_w ω) and potential energy −Σ m g·c from the forward
/// kinematics only (for the energy checks of the tests and the docs).
pub fn energies3(
    tree: &Tree,
    d: &mut TreeData,
    q: &[f64],
    qd: &[f64],
) -> Result<(f64, f64), SizingError> {
    let z = vec![0.0; q.len()];
    kinematics3(tree, d, q, qd, &z)?;
    let g = Vector3::from(tree.gravity_mps2);
    let (mut t, mut v) = (0.0, 0.0);
    for (i, fr) in tree.frames.iter().enumerate() {
        if let Some(b) = &fr.body {
            let rc = d.r[i] * Vector3::from(b.com_m);
            let vc = d.v[i] + d.w[i].cross(&rc);
            let iw = d.r[i] * Matrix3::from(b.inertia_kgm2).transpose() * d.r[i].transpose();
            t += 0.5 * (b.mass_kg * vc.norm_squared() + d.w[i].dot(&(iw * d.w[i])));
            v -= b.mass_kg * g.dot(&(d.o[i] + rc));
        }
    }
    Ok((t, v))
}
