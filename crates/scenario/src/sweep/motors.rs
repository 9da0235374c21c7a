//! The sweep's co-design analysis (issue 25): `"motors": {"fit": "own_walk", "walk": {…}}`
//! runs [`crate::codesign::fit_motors`] on every variant — the motors that hold the design's
//! own walk, per joint kind, climbing the catalogue from the human-gait sizing — and writes
//! its columns `motors.*`: per kind the motor, whether it holds and its peak, RMS and
//! envelope margins, the six motors' mass, the walk's speed, cost of transport and (with
//! `walk.push_test`) the largest pushes survived, so that a Pareto front of motor mass
//! against push robustness or cost of transport can be drawn from the table.

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::codesign::{KINDS, fit_motors};
use crate::error::ScenarioError;
use crate::json_num as num;
use crate::sizing::SizingRequest;
use crate::walk::WalkRequest;

/// `analyses.motors` of a sweep spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorsSpec {
    /// What the motors are fitted to: `own_walk` (the design's own free walk).
    pub fit: String,
    /// The walk each fit runs (balanced mode; its motor and torque-limit fields are the
    /// loop's own and may not be given).
    #[serde(default)]
    pub walk: WalkRequest,
    /// Safety factor of the human-gait sizing that gives the start (report: 1.4).
    #[serde(default = "default_sf")]
    pub safety_factor: f64,
}

fn default_sf() -> f64 {
    biped_sizing::DEFAULT_SAFETY_FACTOR
}

/// Checks the spec's `analyses.motors`; `origin` names the spec file.
pub fn validate(m: &MotorsSpec, origin: &str) -> Result<(), ScenarioError> {
    if m.fit != "own_walk" {
        return Err(ScenarioError::spec(
            origin,
            "analyses.motors.fit",
            format!("{:?}: the one fit is \"own_walk\"", m.fit),
        ));
    }
    if !(m.safety_factor.is_finite() && (1.0..=10.0).contains(&m.safety_factor)) {
        return Err(ScenarioError::spec(
            origin,
            "analyses.motors.safety_factor",
            format!("must be in [1, 10], got {}", m.safety_factor),
        ));
    }
    let w = &m.walk;
    let taken = [
        ("motor", w.motor.is_some()),
        ("motor_hip", w.motor_hip.is_some()),
        ("motor_knee", w.motor_knee.is_some()),
        ("motor_ankle", w.motor_ankle.is_some()),
        ("torque_limit_nm", w.torque_limit_nm.is_some()),
    ];
    if let Some((f, _)) = taken.iter().find(|(_, given)| *given) {
        return Err(ScenarioError::spec(
            origin,
            format!("analyses.motors.walk.{f}"),
            "the co-design loop chooses the motors and walks on their envelopes; leave it out",
        ));
    }
    crate::walk::validate_sweep_walk(w, origin).map_err(|e| e.under("analyses.motors"))
}

/// The columns of the analysis, in table order.
pub fn columns(m: &MotorsSpec) -> Vec<String> {
    let mut c = Vec::new();
    for k in KINDS {
        for q in [
            "",
            "_holds",
            "_peak_margin",
            "_rms_margin",
            "_envelope_margin",
        ] {
            c.push(format!("motors.{k}{q}"));
        }
    }
    for q in [
        "mass_kg",
        "all_hold",
        "rounds",
        "walk_completed",
        "walk_stop_time_s",
        "mean_speed_mps",
        "cost_of_transport",
    ] {
        c.push(format!("motors.{q}"));
    }
    if m.walk.push_test {
        c.push("motors.push_forward_ns".into());
        c.push("motors.push_backward_ns".into());
    }
    c.push("motors.outcome".into());
    c
}

/// Fits the motors of one variant's robot and fills the columns.
pub fn evaluate(
    m: &MotorsSpec,
    robot: &biped_model::Robot,
    cat: &biped_sizing::Catalogue,
    out: &mut Map<String, Value>,
) -> Result<(), ScenarioError> {
    let sizing = SizingRequest {
        safety_factor: m.safety_factor,
        speed_factor: 1.0,
        motor: None,
    };
    let fit = fit_motors(robot, &m.walk, &sizing, cat)?;
    for k in &fit.kinds {
        let c = |q: &str| format!("motors.{}{q}", k.kind);
        out.insert(c(""), Value::String(k.motor.clone()));
        out.insert(c("_holds"), Value::Bool(k.holds));
        out.insert(c("_peak_margin"), num(k.peak_margin));
        out.insert(c("_rms_margin"), num(k.rms_margin));
        out.insert(
            c("_envelope_margin"),
            k.envelope_margin.map_or(Value::Null, num),
        );
    }
    out.insert("motors.mass_kg".into(), num(fit.motor_mass_kg));
    out.insert("motors.all_hold".into(), Value::Bool(fit.all_hold));
    out.insert("motors.rounds".into(), Value::from(fit.rounds));
    out.insert(
        "motors.walk_completed".into(),
        Value::Bool(fit.walk_completed),
    );
    out.insert(
        "motors.walk_stop_time_s".into(),
        fit.walk_stop_time_s.map_or(Value::Null, num),
    );
    let g = |k: &str| fit.walk.get(k).cloned().unwrap_or(Value::Null);
    out.insert("motors.mean_speed_mps".into(), g("mean_speed_mps"));
    out.insert("motors.cost_of_transport".into(), g("cost_of_transport"));
    if m.walk.push_test {
        let p = g("pushes_survived");
        for (col, key) in [("forward", "forward_Ns"), ("backward", "backward_Ns")] {
            out.insert(
                format!("motors.push_{col}_ns"),
                p.get(key).cloned().unwrap_or(Value::Null),
            );
        }
    }
    out.insert("motors.outcome".into(), Value::String(fit.outcome));
    Ok(())
}
