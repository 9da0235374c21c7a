//! Denavit–Hartenberg link transforms (report §2.1).
//!
//! - Standard (distal) DH, report eq. 2.1 as printed:
//!   `T(i−1,i) = Rz(θi)·Tz(di)·Tx(ai)·Rx(αi)`.
//! - Modified (proximal, Craig) DH, the convention of Table 2.1's header (α(i−1), a(i−1)) and
//!   of the report's MATLAB check `Link(..., 'modified')`:
//!   `T(i−1,i) = Rx(αi−1)·Tx(ai−1)·Rz(θi)·Tz(di)`.
//!
//! θi = qi + offset_i (Robotics Toolbox's and Table 2.1's joint offset). See `docs/errata.md`,
//! erratum 2, for why both conventions exist here.

use nalgebra::{Matrix3, Vector3};

pub use biped_model::DhConvention as Convention;

use crate::pose::Pose;

/// The link transform of one joint with its trigonometric values of α precomputed.
///
/// `ca`, `sa` are cos α and sin α; `ct`, `st` cos θ and sin θ.
#[inline]
pub fn link_transform_cs(
    convention: Convention,
    a: f64,
    ca: f64,
    sa: f64,
    d: f64,
    ct: f64,
    st: f64,
) -> Pose {
    match convention {
        Convention::Standard => Pose {
            rotation: Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            translation: Vector3::new(a * ct, a * st, d),
        },
        Convention::Modified => Pose {
            rotation: Matrix3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca),
            translation: Vector3::new(a, -sa * d, ca * d),
        },
    }
}

/// The link transform for DH parameters (a, α, d) and joint angle θ (offset included).
pub fn link_transform(convention: Convention, a: f64, alpha: f64, d: f64, theta: f64) -> Pose {
    let (sa, ca) = alpha.sin_cos();
    let (st, ct) = theta.sin_cos();
    link_transform_cs(convention, a, ca, sa, d, ct, st)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::FRAC_PI_2;

    /// The modified transform equals the product of its four elementary factors
    /// Rx(α)·Tx(a)·Rz(θ)·Tz(d), built here from the elementary matrices (second method).
    #[test]
    fn modified_equals_elementary_product() {
        let (a, alpha, d, theta) = (0.3, 0.7, -0.2, 1.1);
        let rx = link_transform(Convention::Standard, 0.0, alpha, 0.0, 0.0); // Rx(α)
        let tx = link_transform(Convention::Standard, a, 0.0, 0.0, 0.0); // Tx(a)
        let rz_tz = link_transform(Convention::Standard, 0.0, 0.0, d, theta); // Rz(θ)Tz(d)
        let product = rx.compose(&tx).compose(&rz_tz);
        let direct = link_transform(Convention::Modified, a, alpha, d, theta);
        assert_relative_eq!(product.rotation, direct.rotation, epsilon = 1e-15);
        assert_relative_eq!(product.translation, direct.translation, epsilon = 1e-15);
    }

    /// Standard DH with α = 90°: the textbook matrix (Spong, Hutchinson, Vidyasagar eq. 3.10).
    #[test]
    fn standard_twist_closed_form() {
        let t = link_transform(Convention::Standard, 2.0, FRAC_PI_2, 3.0, 0.0);
        // θ = 0: R = Rx(90°), p = (a, 0, d).
        assert_relative_eq!(t.translation, Vector3::new(2.0, 0.0, 3.0), epsilon = 1e-15);
        assert_relative_eq!(t.rotation[(1, 2)], -1.0, epsilon = 1e-15);
        assert_relative_eq!(t.rotation[(2, 1)], 1.0, epsilon = 1e-15);
    }
}
