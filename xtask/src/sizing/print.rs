//! The human-readable output of `cargo xtask sizing` (without `--json`): per joint peak,
//! RMS, speed and power; the motor choice; the bracket stresses (a linear scaling of the
//! report's FEA); `torque_check` of a `--motion`; for `--3d` every motor of the leg with its
//! RMS against the rated torque, the motor mass and the passive ankle abduction's load.

use serde_json::Value;

use super::Outcome;

/// Prints a `--3d` result.
pub(crate) fn print_3d(v: &Value) {
    println!("{}", v["source"].as_str().unwrap_or(""));
    if let Some(p) = v["peaks_signed_nm"].as_object() {
        for (k, x) in p {
            println!(
                "{k:12} peak {:7.1} N·m  rms {:6.1} N·m  |ω| {:5.2} rad/s  power {:6.1} W",
                x.as_f64().unwrap_or(f64::NAN),
                v["rms_nm"][k].as_f64().unwrap_or(f64::NAN),
                v["peak_speed_rad_s"][k].as_f64().unwrap_or(f64::NAN),
                v["peak_power_w"][k].as_f64().unwrap_or(f64::NAN)
            );
        }
    }
    if let Some(m) = v["motors"]["per_leg"].as_array() {
        for c in m {
            println!(
                "{:22} {} ({} N·m peak ≥ {:.1}; rms {:.1} ≤ rated {}: {})",
                c["motor_of"].as_str().unwrap_or(""),
                c["motor"].as_str().unwrap_or(""),
                c["peak_nm"],
                c["required_nm"].as_f64().unwrap_or(f64::NAN),
                c["rms_nm"].as_f64().unwrap_or(f64::NAN),
                c["rated_nm"],
                c["continuous_ok"]
            );
        }
        println!(
            "motor mass, both legs: {:.2} kg ({:.1} % of the robot)",
            v["motors"]["mass_both_legs_kg"]
                .as_f64()
                .unwrap_or(f64::NAN),
            100.0
                * v["motors"]["fraction_of_robot_mass"]
                    .as_f64()
                    .unwrap_or(f64::NAN)
        );
        println!(
            "passive ankle abduction must hold {:.1} N·m",
            v["passive_ankle_abduction_nm"]["peak_nm"]
                .as_f64()
                .unwrap_or(f64::NAN)
        );
    }
}

/// Prints a planar result.
pub(crate) fn print_planar(o: &Outcome, sf: f64) {
    {
        let s = &o.sizing;
        println!("{}", s.source);
        for j in &s.joints {
            println!(
                "{:8} peak {:7.1} N·m  rms {:6.1} N·m  |ω| {:5.2} rad/s  power {:6.1} W",
                j.joint, j.peak_signed_nm, j.rms_nm, j.peak_speed_rad_s, j.peak_power_w
            );
        }
        println!(
            "ankle per motor {:.1} N·m; motor {} ({} N·m peak ≥ {:.1} N·m = {:.2} × peak)",
            s.ankle_per_motor_nm,
            s.robot_motor.motor,
            s.robot_motor.motor_peak_nm,
            s.robot_motor.required_nm,
            sf
        );
        println!(
            "brackets (linear scaling of the report's FEA): hip {:.1} MPa, knee {:.1} MPa vs 205 MPa",
            s.hip_bracket.stress_mpa, s.knee_bracket.stress_mpa
        );
        if let Some(c) = o.extra.as_ref().and_then(|e| e.get("torque_check")) {
            println!("torque_check (ID − file): {}", c["joints_nm"]);
            println!("base residual (ID − file residuals): {}", c["base"]);
        }
        if let Some(m) = o.extra.as_ref().and_then(|e| e.get("motion")) {
            println!("derivatives: {}", m["derivation"].as_str().unwrap_or(""));
        }
    }
}
