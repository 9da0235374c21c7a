//! Step-timing adaptation of the balanced walk's clock (issue 22; Khadiv, Herzog, Moosavian,
//! Righetti, "Walking control based on step timing adaptation", IEEE T-RO 2020; Englsberger
//! et al. 2015): the reference clock's rate over the swing,
//! ρ = min(1 + k_ξ · max(|ξ − ξ_ref| − δ, 0), ρ_max), from the deviation of the divergent
//! component of motion ξ = x_COM + v_COM/ω (ω = √(g / z_COM)) from the reference's,
//! measured from the stance ankle (module [`crate::balance::accel`] computes it; the clock,
//! [`crate::balance::clock`], advances by ρ·dt).

use crate::error::SimError;

/// Step-timing adaptation (issue 22; Khadiv et al., IEEE T-RO 2020; Englsberger et al.
/// 2015): after the swing foot's reference toe-off, the reference clock runs at the rate
/// ρ = min(1 + k_ξ · max(|ξ − ξ_ref| − δ, 0), ρ_max), ξ − ξ_ref = (d − d_ref) + (v − v_ref)/ω
/// the divergent component of motion's deviation (ω = √(g / z_COM)): a push either way
/// shortens the step, and the swing foot lands sooner where the placement law puts it. The
/// deadband δ leaves the unpushed walk's deviations alone. (A signed rate, slowing the step
/// after a backward push, and the rate over the whole stride were measured worse:
/// docs/walking-notebook.md item 21.)
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepTiming {
    /// k_ξ, 1/m.
    pub gain_per_m: f64,
    /// ρ_max, the fastest clock rate (1–3).
    pub max_rate: f64,
    /// δ, m.
    pub deadband_m: f64,
}

impl StepTiming {
    /// The clock rate at the DCM deviation `dev` (m), over the swing.
    pub fn rate(&self, dev: f64) -> f64 {
        (1.0 + self.gain_per_m * (dev.abs() - self.deadband_m).max(0.0)).min(self.max_rate)
    }

    /// Checks every value; `field` names it in the error.
    pub fn validate(&self, field: &str) -> Result<(), SimError> {
        crate::balance::params::check_closed_ranges(
            field,
            &[
                ("gain_per_m", self.gain_per_m, 0.0, 100.0),
                ("max_rate", self.max_rate, 1.0, 3.0),
                ("deadband_m", self.deadband_m, 0.0, 1.0),
            ],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::balance::params::BalanceSettings;

    #[test]
    fn the_step_timing_rate_is_its_closed_form() {
        // ρ = min(1 + k (|ξ| − δ)⁺, ρ_max): k = 8/m, δ = 0.1 m, ρ_max = 2.
        let st = StepTiming {
            gain_per_m: 8.0,
            max_rate: 2.0,
            deadband_m: 0.1,
        };
        assert_eq!(st.rate(0.05), 1.0);
        assert_eq!(st.rate(-0.1), 1.0);
        assert!((st.rate(0.15) - 1.4).abs() < 1e-12);
        assert!((st.rate(-0.15) - 1.4).abs() < 1e-12);
        assert_eq!(st.rate(1.0), 2.0);
        let bad = StepTiming {
            max_rate: 0.5,
            ..st
        };
        let e = bad.validate("step_timing").expect_err("rate below 1");
        assert!(e.to_string().contains("step_timing.max_rate"), "{e}");
        let set = BalanceSettings {
            torque_rate_nm_per_ms: Some(f64::NAN),
            ..BalanceSettings::default()
        };
        let e = set.validate().expect_err("NaN rate");
        assert!(e.to_string().contains("torque_rate_nm_per_ms"), "{e}");
    }
}
