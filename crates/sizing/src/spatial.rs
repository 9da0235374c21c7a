//! Small rigid-body types of the 3-D inverse dynamics ([`crate::rnea3`]): a rigid transform
//! `x_parent = R x_child + p` (OpenSim's frame orientation is a body-fixed x-y-z rotation,
//! `R = Rx(a) Ry(b) Rz(c)`), the rotation about a unit axis (Rodrigues' formula, through
//! `nalgebra::Rotation3::from_axis_angle`), and a body's mass, COM and inertia tensor about
//! the COM (OpenSim's six numbers Ixx Iyy Izz Ixy Ixz Iyz).

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

/// A rigid transform: `x_parent = r · x_child + p`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iso {
    /// Rotation.
    pub r: Matrix3<f64>,
    /// Translation, m.
    pub p: Vector3<f64>,
}

impl Iso {
    /// The identity.
    pub fn identity() -> Self {
        Iso {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
        }
    }
    /// A pure translation.
    pub fn translation(p: [f64; 3]) -> Self {
        Iso {
            r: Matrix3::identity(),
            p: Vector3::from(p),
        }
    }
    /// OpenSim's frame: translation, then body-fixed x-y-z rotation (rad).
    pub fn from_xyz_body_fixed(p: [f64; 3], xyz: [f64; 3]) -> Self {
        let r = rot(Vector3::x(), xyz[0]) * rot(Vector3::y(), xyz[1]) * rot(Vector3::z(), xyz[2]);
        Iso {
            r,
            p: Vector3::from(p),
        }
    }
    /// `self · other`.
    pub fn compose(&self, o: &Iso) -> Iso {
        Iso {
            r: self.r * o.r,
            p: self.r * o.p + self.p,
        }
    }
    /// The inverse transform.
    pub fn inverse(&self) -> Iso {
        let rt = self.r.transpose();
        Iso {
            r: rt,
            p: -(rt * self.p),
        }
    }
}

/// Rotation matrix about a unit axis.
pub fn rot(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle).into_inner()
}

/// A rigid body: mass, COM and inertia about the COM, in its frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia3 {
    /// Mass, kg.
    pub mass_kg: f64,
    /// COM in the frame, m.
    pub com_m: [f64; 3],
    /// Inertia tensor about the COM in the frame's axes, kg·m².
    pub inertia_kgm2: [[f64; 3]; 3],
}

impl Inertia3 {
    /// From OpenSim's six numbers Ixx Iyy Izz Ixy Ixz Iyz.
    pub fn from_osim(mass_kg: f64, com_m: [f64; 3], i: [f64; 6]) -> Self {
        Inertia3 {
            mass_kg,
            com_m,
            inertia_kgm2: [[i[0], i[3], i[4]], [i[3], i[1], i[5]], [i[4], i[5], i[2]]],
        }
    }
}
