//! The motor catalogue (`fixtures/motors.json`) and the choice rule of report §1.3.
//!
//! Rule: the smallest motor (by peak torque) with `peak_nm ≥ SF · max|τ|` (report: knee
//! ≈ 70 N·m with margin → 100 N·m; default SF = 1.4 = 100 / 70) whose torque–speed
//! envelope covers every (τ, ω) point of the gait. The envelope is the straight
//! DC-motor line from (0, peak) to (no-load speed, 0): `τ_avail(ω) = peak · (1 − |ω|/ω₀)`;
//! a point is covered when `|τ| ≤ τ_avail(|ω|)`. The continuous check `RMS τ ≤ rated` is
//! reported beside the choice.

use serde::{Deserialize, Serialize};

use crate::error::SizingError;

/// The report's margin: 100 N·m motor for a ≈ 70 N·m peak (report §1.3).
pub const DEFAULT_SAFETY_FACTOR: f64 = 1.4;

/// The embedded catalogue, `fixtures/motors.json`.
pub const DEFAULT_CATALOGUE_JSON: &str = include_str!("../../../fixtures/motors.json");

/// One motor of the catalogue.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motor {
    /// Model name.
    pub name: String,
    /// Short-time peak output torque, N·m.
    pub peak_nm: f64,
    /// Continuous (rated) output torque, N·m.
    pub rated_nm: f64,
    /// No-load output speed, rad/s.
    pub no_load_speed_rad_s: f64,
    /// Mass, kg.
    #[serde(default)]
    pub mass_kg: Option<f64>,
    /// Where the numbers come from, or "example".
    pub source: String,
}

impl Motor {
    /// Torque available at speed ω on the linear envelope, N·m (≥ 0).
    pub fn available_torque_nm(&self, omega_rad_s: f64) -> f64 {
        (self.peak_nm * (1.0 - omega_rad_s.abs() / self.no_load_speed_rad_s)).max(0.0)
    }
}

/// A validated motor catalogue.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Catalogue {
    /// Free-text provenance.
    #[serde(default)]
    pub note: String,
    /// The motors.
    pub motors: Vec<Motor>,
}

impl Catalogue {
    /// The embedded default catalogue.
    pub fn default_catalogue() -> Result<Self, SizingError> {
        Self::from_json_str(DEFAULT_CATALOGUE_JSON, "fixtures/motors.json (embedded)")
    }

    /// Parses and validates a catalogue; `origin` names the source in errors.
    pub fn from_json_str(text: &str, origin: &str) -> Result<Self, SizingError> {
        let c: Catalogue = serde_json::from_str(text).map_err(|e| SizingError::json(origin, &e))?;
        if c.motors.is_empty() {
            return Err(SizingError::invalid(
                format!("{origin}: motors"),
                "the catalogue lists no motor",
            ));
        }
        for (i, m) in c.motors.iter().enumerate() {
            for (k, v) in [
                ("peak_nm", m.peak_nm),
                ("rated_nm", m.rated_nm),
                ("no_load_speed_rad_s", m.no_load_speed_rad_s),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(SizingError::invalid(
                        format!("{origin}: motors[{i}].{k}"),
                        format!("must be finite and > 0, got {v}"),
                    ));
                }
            }
            if m.rated_nm > m.peak_nm {
                return Err(SizingError::invalid(
                    format!("{origin}: motors[{i}].rated_nm"),
                    format!("rated {} N·m exceeds peak {} N·m", m.rated_nm, m.peak_nm),
                ));
            }
        }
        Ok(c)
    }
}

/// What one joint (or one ankle motor) demands.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Demand {
    /// Joint name.
    pub joint: String,
    /// Peak |τ|, N·m.
    pub peak_nm: f64,
    /// RMS τ, N·m.
    pub rms_nm: f64,
    /// (|τ| N·m, |ω| rad/s) points of the gait.
    #[serde(skip)]
    pub points: Vec<(f64, f64)>,
}

/// The chosen motor for a demand.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Choice {
    /// Joint name.
    pub joint: String,
    /// Chosen motor.
    pub motor: String,
    /// Its peak torque, N·m.
    pub motor_peak_nm: f64,
    /// Required peak = SF × peak |τ|, N·m.
    pub required_nm: f64,
    /// Smallest ratio available/demanded torque over the (τ, ω) points.
    pub envelope_margin: f64,
    /// RMS τ ≤ rated torque.
    pub continuous_ok: bool,
}

/// The smallest motor covering `demand` with safety factor `sf` (rule in the module header).
pub fn choose_motor(cat: &Catalogue, demand: &Demand, sf: f64) -> Result<Choice, SizingError> {
    if !(sf.is_finite() && sf >= 1.0) {
        return Err(SizingError::invalid(
            "safety_factor",
            format!("must be ≥ 1, got {sf}"),
        ));
    }
    let required = sf * demand.peak_nm;
    let mut sorted: Vec<&Motor> = cat.motors.iter().collect();
    sorted.sort_by(|a, b| a.peak_nm.total_cmp(&b.peak_nm));
    for m in sorted {
        if m.peak_nm < required {
            continue;
        }
        let margin = demand
            .points
            .iter()
            .map(|&(t, w)| {
                if t > 0.0 {
                    m.available_torque_nm(w) / t
                } else {
                    f64::INFINITY
                }
            })
            .fold(f64::INFINITY, f64::min);
        if margin >= 1.0 {
            return Ok(Choice {
                joint: demand.joint.clone(),
                motor: m.name.clone(),
                motor_peak_nm: m.peak_nm,
                required_nm: required,
                envelope_margin: margin,
                continuous_ok: demand.rms_nm <= m.rated_nm,
            });
        }
    }
    Err(SizingError::NoMotor {
        joint: demand.joint.clone(),
        needed_nm: required,
        peak_nm: demand.peak_nm,
        safety: sf,
        largest_nm: cat.motors.iter().map(|m| m.peak_nm).fold(0.0, f64::max),
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn demand(peak: f64, w: f64) -> Demand {
        Demand {
            joint: "knee".into(),
            peak_nm: peak,
            rms_nm: peak / 3.0,
            points: vec![(peak, 0.0), (peak / 2.0, w)],
        }
    }

    #[test]
    fn report_knee_70_gives_100() {
        // Report §1.3: knee ≈ 70 N·m, SF 1.4 → 98 N·m → the 100 N·m motor.
        let cat = Catalogue::default_catalogue().unwrap();
        let c = choose_motor(&cat, &demand(70.0, 2.0), DEFAULT_SAFETY_FACTOR).unwrap();
        assert_eq!(c.motor_peak_nm, 100.0);
        // 72 N·m × 1.4 = 100.8 > 100: the next size up.
        let c = choose_motor(&cat, &demand(72.0, 2.0), DEFAULT_SAFETY_FACTOR).unwrap();
        assert_eq!(c.motor_peak_nm, 150.0);
    }

    #[test]
    fn speed_envelope_can_force_a_bigger_motor() {
        // 100 N·m motor, ω0 = 18 rad/s: at 16 rad/s only 11.1 N·m are available < 35 N·m.
        let cat = Catalogue::default_catalogue().unwrap();
        let c = choose_motor(&cat, &demand(70.0, 16.0), DEFAULT_SAFETY_FACTOR);
        assert!(matches!(c, Err(SizingError::NoMotor { .. })) || c.unwrap().motor_peak_nm > 100.0);
    }

    #[test]
    fn bad_catalogue_and_factor_are_errors() {
        let e = Catalogue::from_json_str(r#"{"motors":[{"name":"x","peak_nm":-1,"rated_nm":1,"no_load_speed_rad_s":1,"source":"s"}]}"#, "t").unwrap_err();
        assert!(e.to_string().contains("motors[0].peak_nm"), "{e}");
        let e =
            Catalogue::from_json_str(r#"{"motors":[{"name":"x","peek_nm":1}]}"#, "t").unwrap_err();
        assert!(e.to_string().contains("line 1"), "{e}");
        let cat = Catalogue::default_catalogue().unwrap();
        assert!(choose_motor(&cat, &demand(70.0, 0.0), 0.5).is_err());
        let e = choose_motor(&cat, &demand(1000.0, 0.0), 1.4).unwrap_err();
        assert!(e.to_string().contains("1400.0"), "{e}");
    }
}
