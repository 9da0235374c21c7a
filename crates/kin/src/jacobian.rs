//! The 6×n geometric Jacobian of the end frame: column i is `[zᵢ × (p_e − oᵢ); zᵢ]` for a
//! revolute joint (Siciliano et al., *Robotics*, eq. 3.30), with zᵢ, oᵢ the axis and a point
//! of joint i in the base frame. Rows 0–2: linear velocity of the end-frame origin; rows 3–5:
//! angular velocity.
//!
//! Standard DH: joint i turns about z of frame {i−1}. Modified DH: about z of frame {i}
//! (its origin lies on the axis, since Rz(θ)·Tz(d) keeps z).

use nalgebra::{Matrix6xX, Vector3};

use crate::chain::Chain;
use crate::dh::Convention;
use crate::error::KinError;
use crate::pose::Pose;

/// The geometric Jacobian at q (6 rows, one column per joint).
pub fn geometric_jacobian(chain: &Chain, q: &[f64]) -> Result<Matrix6xX<f64>, KinError> {
    chain.check_q(q)?;
    let n = chain.dof();
    let mut frames = vec![Pose::IDENTITY; n];
    chain.fk_all(q, &mut frames)?;
    let pe = frames
        .last()
        .map(|f| f.translation)
        .unwrap_or_else(Vector3::zeros);
    let mut jac = Matrix6xX::zeros(n);
    for i in 0..n {
        let axis_frame = match chain.convention {
            Convention::Modified => frames[i],
            Convention::Standard => {
                if i == 0 {
                    Pose::IDENTITY
                } else {
                    frames[i - 1]
                }
            }
        };
        let z = axis_frame.rotation.column(2).into_owned();
        let lin = z.cross(&(pe - axis_frame.translation));
        for r in 0..3 {
            jac[(r, i)] = lin[r];
            jac[(r + 3, i)] = z[r];
        }
    }
    Ok(jac)
}
