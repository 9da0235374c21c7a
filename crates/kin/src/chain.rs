//! A serial revolute chain built once from its DH description (report Table 2.1): forward
//! kinematics `T = Π T(i−1,i)(qi + offset_i)` (eq. 2.1–2.4) of all frames or of the end
//! frame, and joint-limit checks.
//!
//! Forward kinematics accepts any finite q (the report's own example, eq. 2.4, has the knee
//! at +π/3, outside Table 2.1's range −π…0: erratum 12); limits are enforced only where
//! asked ([`Chain::check_limits`], workspace sampling).

use biped_model::{ChainDesc, LengthUnit};

use crate::dh::{Convention, link_transform_cs};
use crate::error::KinError;
use crate::pose::Pose;

/// One joint with its constant trigonometric values precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Link length a (chain unit).
    pub a: f64,
    /// cos α.
    pub ca: f64,
    /// sin α.
    pub sa: f64,
    /// Link offset d (chain unit).
    pub d: f64,
    /// Joint offset, rad (θ = q + offset).
    pub offset: f64,
    /// Lower limit of q, rad.
    pub min: f64,
    /// Upper limit of q, rad.
    pub max: f64,
}

/// A joint value outside its range.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitViolation {
    /// Joint index.
    pub index: usize,
    /// Joint name.
    pub joint: String,
    /// Value, rad.
    pub value: f64,
    /// Lower limit, rad.
    pub min: f64,
    /// Upper limit, rad.
    pub max: f64,
}

/// An immutable serial chain (build once, share across threads).
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// Name.
    pub name: String,
    /// DH convention.
    pub convention: Convention,
    /// Unit of lengths and of positions returned.
    pub unit: LengthUnit,
    /// Joints, base to tip.
    pub joints: Vec<Joint>,
}

impl Chain {
    /// Builds the chain from a validated description.
    pub fn new(desc: &ChainDesc) -> Self {
        let joints = desc
            .joints
            .iter()
            .map(|j| {
                let (sa, ca) = j.alpha_rad.sin_cos();
                Joint {
                    name: j.name.clone(),
                    a: j.a,
                    ca,
                    sa,
                    d: j.d,
                    offset: j.offset_rad,
                    min: j.min_rad,
                    max: j.max_rad,
                }
            })
            .collect();
        Chain {
            name: desc.name.clone(),
            convention: desc.convention,
            unit: desc.length_unit,
            joints,
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Checks the length and finiteness of q (not the limits).
    pub fn check_q(&self, q: &[f64]) -> Result<(), KinError> {
        if q.len() != self.joints.len() {
            return Err(KinError::WrongJointCount {
                chain: self.name.clone(),
                expected: self.joints.len(),
                got: q.len(),
            });
        }
        for (i, (&v, j)) in q.iter().zip(&self.joints).enumerate() {
            if !v.is_finite() {
                return Err(KinError::NonFinite {
                    index: i,
                    joint: j.name.clone(),
                    value: v,
                });
            }
        }
        Ok(())
    }

    /// Every joint value outside its range (empty when all are inside).
    pub fn limit_violations(&self, q: &[f64]) -> Vec<LimitViolation> {
        q.iter()
            .zip(&self.joints)
            .enumerate()
            .filter(|(_, (v, j))| **v < j.min || **v > j.max)
            .map(|(i, (&v, j))| LimitViolation {
                index: i,
                joint: j.name.clone(),
                value: v,
                min: j.min,
                max: j.max,
            })
            .collect()
    }

    /// Errors at the first joint value outside its range.
    pub fn check_limits(&self, q: &[f64]) -> Result<(), KinError> {
        self.check_q(q)?;
        match self.limit_violations(q).into_iter().next() {
            None => Ok(()),
            Some(v) => Err(KinError::OutOfLimits {
                index: v.index,
                joint: v.joint,
                value: v.value,
                min: v.min,
                max: v.max,
            }),
        }
    }

    /// The link transform T(i−1,i) of joint `i` at joint value `qi`.
    #[inline]
    pub fn link(&self, i: usize, qi: f64) -> Pose {
        let j = &self.joints[i];
        let (st, ct) = crate::trig::sin_cos(qi + j.offset);
        link_transform_cs(self.convention, j.a, j.ca, j.sa, j.d, ct, st)
    }

    /// Pose of the end frame in the base frame. Errors for a wrong length or non-finite q.
    pub fn fk(&self, q: &[f64]) -> Result<Pose, KinError> {
        self.check_q(q)?;
        Ok(self.fk_unchecked(q))
    }

    /// Pose of the end frame, without checks (hot loops; `q.len()` must equal `dof()`).
    ///
    /// The product is expanded per convention instead of multiplying 3×3 matrices: for
    /// modified DH `R ← R·Rx(α)·Rz(θ)`, `p ← p + a·R₀ + d·(R·Rx(α))₂`; for standard DH
    /// `R ← R·Rz(θ)·Rx(α)`, `p ← p + d·R₂ + a·(R·Rz(θ))₀` (Rₖ: column k). Tested equal to the
    /// plain product of link transforms.
    #[inline]
    pub fn fk_unchecked(&self, q: &[f64]) -> Pose {
        let (r, p) = self.product(q);
        Pose {
            rotation: nalgebra::Matrix3::from_columns(&[
                nalgebra::Vector3::from(r[0]),
                nalgebra::Vector3::from(r[1]),
                nalgebra::Vector3::from(r[2]),
            ]),
            translation: nalgebra::Vector3::from(p),
        }
    }

    /// Position of the end frame only, without checks.
    #[inline]
    pub fn end_position_unchecked(&self, q: &[f64]) -> [f64; 3] {
        self.product(q).1
    }

    /// Columns of R and p of the end frame.
    #[inline]
    fn product(&self, q: &[f64]) -> ([[f64; 3]; 3], [f64; 3]) {
        #[inline]
        fn lin(a: f64, x: &[f64; 3], b: f64, y: &[f64; 3]) -> [f64; 3] {
            [
                a * x[0] + b * y[0],
                a * x[1] + b * y[1],
                a * x[2] + b * y[2],
            ]
        }
        let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut p = [0.0f64; 3];
        for (&qi, j) in q.iter().zip(&self.joints) {
            let (st, ct) = crate::trig::sin_cos(qi + j.offset);
            match self.convention {
                Convention::Modified => {
                    for k in 0..3 {
                        p[k] += j.a * r[0][k];
                    }
                    let c1 = lin(j.ca, &r[1], j.sa, &r[2]);
                    let c2 = lin(-j.sa, &r[1], j.ca, &r[2]);
                    for k in 0..3 {
                        p[k] += j.d * c2[k];
                    }
                    let c0 = lin(ct, &r[0], st, &c1);
                    let c1 = lin(-st, &r[0], ct, &c1);
                    r = [c0, c1, c2];
                }
                Convention::Standard => {
                    for k in 0..3 {
                        p[k] += j.d * r[2][k];
                    }
                    let c0 = lin(ct, &r[0], st, &r[1]);
                    let c1 = lin(-st, &r[0], ct, &r[1]);
                    for k in 0..3 {
                        p[k] += j.a * c0[k];
                    }
                    let n1 = lin(j.ca, &c1, j.sa, &r[2]);
                    let n2 = lin(-j.sa, &c1, j.ca, &r[2]);
                    r = [c0, n1, n2];
                }
            }
        }
        (r, p)
    }

    /// Poses of every frame {1}…{n} in the base frame, written into `out` (length n).
    pub fn fk_all(&self, q: &[f64], out: &mut [Pose]) -> Result<(), KinError> {
        self.check_q(q)?;
        if out.len() != self.joints.len() {
            return Err(KinError::WrongJointCount {
                chain: format!("{} (output buffer)", self.name),
                expected: self.joints.len(),
                got: out.len(),
            });
        }
        let mut t = Pose::IDENTITY;
        for (i, (&qi, o)) in q.iter().zip(out.iter_mut()).enumerate() {
            t = t.compose(&self.link(i, qi));
            *o = t;
        }
        Ok(())
    }
}
