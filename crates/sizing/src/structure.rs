//! Structural margin of the hip and knee brackets (report §1.4), as a **linear scaling of
//! the report's finite-element result**, not a new analysis.
//!
//! The report's ANSYS run loads each 316 stainless-steel L-bracket with 80 N·m and finds a
//! maximum von Mises stress of 37.538 MPa (hip) and 36.991 MPa (knee). Linear elasticity
//! scales stress with load: `σ(τ) = σ_FEA · τ / 80 N·m`. The margin is the 0.2 % proof
//! strength of 316 stainless steel, 205 MPa minimum (ASTM A240), divided by σ(τ).

use serde::Serialize;

use crate::error::SizingError;

/// 0.2 % proof strength of 316 stainless steel, minimum, MPa (ASTM A240).
pub const PROOF_STRENGTH_316_MPA: f64 = 205.0;

/// One bracket's scaled stress and margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BracketMargin {
    /// Torque the bracket carries, N·m.
    pub torque_nm: f64,
    /// Scaled von Mises stress, MPa.
    pub stress_mpa: f64,
    /// Proof strength / stress.
    pub safety_factor: f64,
}

/// `σ = σ_fea · τ / τ_fea` and the margin against [`PROOF_STRENGTH_316_MPA`].
pub fn bracket_margin(
    fea_stress_mpa: f64,
    fea_torque_nm: f64,
    torque_nm: f64,
) -> Result<BracketMargin, SizingError> {
    if !(fea_stress_mpa > 0.0
        && fea_torque_nm > 0.0
        && torque_nm >= 0.0
        && torque_nm.is_finite()
        && fea_stress_mpa.is_finite())
    {
        return Err(SizingError::invalid(
            "bracket_margin",
            format!(
                "needs FEA stress > 0, FEA torque > 0 and torque ≥ 0; got {fea_stress_mpa} MPa, {fea_torque_nm} N·m, {torque_nm} N·m"
            ),
        ));
    }
    let stress = fea_stress_mpa * torque_nm.abs() / fea_torque_nm;
    Ok(BracketMargin {
        torque_nm,
        stress_mpa: stress,
        safety_factor: PROOF_STRENGTH_316_MPA / stress,
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn report_load_gives_report_stress() {
        // At the FEA's own 80 N·m the stress is the report's 37.538 MPa (§1.4).
        let m = bracket_margin(37.538, 80.0, 80.0).unwrap();
        assert_relative_eq!(m.stress_mpa, 37.538, epsilon = 1e-12);
        assert_relative_eq!(m.safety_factor, 205.0 / 37.538, epsilon = 1e-12);
        // Linear: half the torque, half the stress.
        assert_relative_eq!(
            bracket_margin(36.991, 80.0, 40.0).unwrap().stress_mpa,
            18.4955,
            epsilon = 1e-12
        );
        assert!(bracket_margin(37.5, 0.0, 10.0).is_err());
    }
}
