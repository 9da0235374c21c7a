//! Human-to-robot scaling (report §1.3). Length ratio λ = H_human / H_robot
//! (1.8034 / 1.28 = 1.409; the report rounds to 1.4). Joint angles are unchanged; lengths
//! scale by 1/λ; ground reaction forces by the weight ratio m_robot/m_human (60/72.6); the
//! centre of pressure, taken relative to the ankle, by 1/λ.
//!
//! Time has two choices ([`TimeScaling`]):
//! * **keep cadence** (the report): stride time unchanged, so speed v_r = v_h/λ
//!   (1.10 m/s → 0.781 m/s; the report's 0.786 = 1.10/1.4) and angular rates unchanged;
//! * **Froude** dynamic similarity, Fr = v²/(g L) equal: time × 1/√λ, speed v_h/√λ,
//!   angular rates × √λ (Alexander & Jayes 1983, J. Zool. 201:135).

use crate::error::GaitError;

/// How time is scaled from human to robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimeScaling {
    /// Same stride time as the human (the report, §1.3).
    #[default]
    KeepCadence,
    /// Equal Froude number: durations × √(L_robot/L_human).
    Froude,
}

/// Human-to-robot scaling parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaling {
    /// Human height (m); subject01: 1.8034 (its scale setup).
    pub human_height_m: f64,
    /// Robot height (m); 1.28 (report §1.2).
    pub robot_height_m: f64,
    /// Human mass (kg); subject01: 72.6.
    pub human_mass_kg: f64,
    /// Robot mass (kg); 60 (report §1.2).
    pub robot_mass_kg: f64,
    /// Time-scaling rule.
    pub time: TimeScaling,
}

impl Default for Scaling {
    fn default() -> Self {
        Self::report()
    }
}

impl Scaling {
    /// subject01 → the report's robot (1.28 m, 60 kg), keeping cadence as the report does.
    pub fn report() -> Self {
        Scaling {
            human_height_m: 1.8034,
            robot_height_m: 1.28,
            human_mass_kg: 72.6,
            robot_mass_kg: 60.0,
            time: TimeScaling::KeepCadence,
        }
    }

    /// The same with Froude (dynamic-similarity) time scaling.
    pub fn froude() -> Self {
        Scaling {
            time: TimeScaling::Froude,
            ..Self::report()
        }
    }

    /// No scaling (human data as recorded).
    pub fn identity() -> Self {
        Scaling {
            robot_height_m: 1.8034,
            robot_mass_kg: 72.6,
            ..Self::report()
        }
    }

    /// subject01 → a given robot's height and mass.
    pub fn to_robot(robot: &biped_model::Robot, time: TimeScaling) -> Self {
        Scaling {
            robot_height_m: robot.height_m,
            robot_mass_kg: robot.total_mass_kg,
            time,
            ..Self::report()
        }
    }

    /// Checks that all four numbers are finite and positive.
    pub fn validate(&self) -> Result<(), GaitError> {
        for (name, v) in [
            ("human_height_m", self.human_height_m),
            ("robot_height_m", self.robot_height_m),
            ("human_mass_kg", self.human_mass_kg),
            ("robot_mass_kg", self.robot_mass_kg),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(GaitError::InvalidParameter {
                    name: format!("scaling.{name}"),
                    value: v,
                    expected: "a finite value > 0".into(),
                });
            }
        }
        Ok(())
    }

    /// λ = H_human / H_robot.
    pub fn length_ratio(&self) -> f64 {
        self.human_height_m / self.robot_height_m
    }

    /// Robot duration per human duration: 1 (cadence) or 1/√λ (Froude).
    pub fn time_factor(&self) -> f64 {
        match self.time {
            TimeScaling::KeepCadence => 1.0,
            TimeScaling::Froude => 1.0 / self.length_ratio().sqrt(),
        }
    }

    /// A human length (m) on the robot.
    pub fn length(&self, human_m: f64) -> f64 {
        human_m / self.length_ratio()
    }

    /// A human duration (s) on the robot.
    pub fn duration(&self, human_s: f64) -> f64 {
        human_s * self.time_factor()
    }

    /// A human speed (m/s) on the robot: length / time.
    pub fn speed(&self, human_mps: f64) -> f64 {
        human_mps / self.length_ratio() / self.time_factor()
    }

    /// A human angular rate (rad/s) on the robot (angles are unchanged).
    pub fn angular_rate(&self, human_radps: f64) -> f64 {
        human_radps / self.time_factor()
    }

    /// Force scale m_robot / m_human (weight ratio).
    pub fn force_factor(&self) -> f64 {
        self.robot_mass_kg / self.human_mass_kg
    }

    /// A human ground reaction force (N) on the robot.
    pub fn force(&self, human_n: f64) -> f64 {
        human_n * self.force_factor()
    }

    /// A centre-of-pressure offset from the ankle (m) on the robot's foot.
    pub fn cop_from_ankle(&self, human_m: f64) -> f64 {
        self.length(human_m)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn report_speed_and_froude() {
        let s = Scaling::report();
        // Report §1.3: ratio "≈ 1.4"; 1.10 m/s / 1.409 = 0.781 m/s (report 0.786 = 1.10/1.4).
        assert_relative_eq!(s.length_ratio(), 1.8034 / 1.28, epsilon = 1e-12);
        assert_relative_eq!(s.speed(1.10), 0.7807, epsilon = 1e-4);
        assert_relative_eq!(s.force(72.6 * 9.80665), 60.0 * 9.80665, epsilon = 1e-9);
        // Froude number v²/(gL) is preserved.
        let f = Scaling::froude();
        let v_r = f.speed(1.10);
        assert_relative_eq!(v_r * v_r / 1.28, 1.10 * 1.10 / 1.8034, epsilon = 1e-12);
        // Stride length = speed × stride time scales as a length under both rules.
        for sc in [s, f] {
            assert_relative_eq!(
                sc.speed(1.1) * sc.duration(1.226),
                sc.length(1.1 * 1.226),
                epsilon = 1e-12
            );
        }
    }
}
