//! The committed tuned parameters (`fixtures/walk/balanced.json`, embedded) and the JSON
//! summary of a balanced walk, shared by the CLI (`walk --mode balanced --json`) and the
//! Python package, so both print the same fields: those of the other modes plus issue 10's
//! (stride, steps, torque peaks and limit shares, trunk pitch range, penetration, cost of
//! transport, pushes survived).

use serde_json::{Value, json};

use crate::balance::control::Walker;
use crate::balance::params::BalanceParams;
use crate::balance::push::PushResult;
use crate::balance::run::BalanceRun;
use crate::error::SimError;
use crate::pd::JOINT_NAMES;

/// `fixtures/walk/balanced.json`, embedded.
pub const BALANCED_JSON: &str = include_str!("../../../../fixtures/walk/balanced.json");

/// The committed parameters of the default robot, with the text saying how they were
/// obtained.
pub fn committed_params() -> Result<(BalanceParams, String), SimError> {
    let bad = |m: String| SimError::BadSetting {
        field: "fixtures/walk/balanced.json".into(),
        message: m,
    };
    let v: Value = serde_json::from_str(BALANCED_JSON).map_err(|e| bad(e.to_string()))?;
    let p: BalanceParams =
        serde_json::from_value(v["params"].clone()).map_err(|e| bad(e.to_string()))?;
    p.validate()?;
    Ok((p, v["obtained"].as_str().unwrap_or("").to_string()))
}

/// `fixtures/walk/stride_plan.json`, embedded: the default robot's planned stride on the
/// default ground (module [`crate::stride`]).
pub const STRIDE_PLAN_JSON: &str = include_str!("../../../../fixtures/walk/stride_plan.json");

/// The embedded plan of the default robot.
pub fn embedded_plan() -> Result<crate::stride::StridePlan, SimError> {
    let f: crate::stride::PlanFile =
        serde_json::from_str(STRIDE_PLAN_JSON).map_err(|e| SimError::BadSetting {
            field: "fixtures/walk/stride_plan.json".into(),
            message: e.to_string(),
        })?;
    crate::stride::StridePlan::from_file(&f)
}

fn num(v: f64) -> Value {
    if v.is_finite() { json!(v) } else { Value::Null }
}

fn per_joint(v: [f64; 6], f: impl Fn(f64) -> f64) -> Value {
    let mut m = serde_json::Map::new();
    for (n, x) in JOINT_NAMES.iter().zip(v) {
        m.insert((*n).into(), num(f(x)));
    }
    Value::Object(m)
}

/// The JSON summary of a balanced walk.
pub fn summary_json(
    w: &Walker,
    r: &BalanceRun,
    push: Option<&PushResult>,
    robot_name: &str,
    params_source: &str,
    wall_s: f64,
) -> Value {
    let m = &r.metrics;
    let settle = r.settle_s;
    let stride = m.stride(settle);
    let reference = w.plant.target.reference();
    json!({
        "mode": "balanced",
        "robot": robot_name,
        "params_source": params_source,
        "tracks": if w.plan().is_some() { "planned stride (biped_sim::stride)" } else { "scaled human reference" },
        "planned_force_share": w.settings.planned_force_share,
        "allocation": if w.settings.whole_body_qp.is_some() { "whole-body QP (biped_sim::balance::wbc)" } else { "computed torque with the measured contact force (biped_sim::balance::alloc)" },
        "whole_body_qp": w.settings.whole_body_qp,
        "shape_swing_fade": w.settings.shape_swing_fade,
        "torque_rate_nm_per_ms": w.settings.torque_rate_nm_per_ms,
        "step_timing": w.settings.step_timing,
        "flight": w.settings.flight,
        "fallback_steps": m.fallback_steps,
        "estimator": match r.estimator_error {
            None => "oracle: the plant's true state (our walk's reference)",
            Some(_) => "sensors only: stance-leg kinematics fused with the IMU (biped_sim::balance::estimator)",
        },
        "estimator_trunk_velocity_error_mps": r.estimator_error.map(|e| json!({
            "rms": e.rms_mps().map(num), "max": e.max.map(num), "steps": e.n,
        })).unwrap_or(Value::Null),
        "completed": r.survived(),
        "fell": r.fall.is_some(),
        "fall_time_s": r.fall.map(|f| num(f.0)).unwrap_or(Value::Null),
        "fall_reason": r.fall.map(|f| Value::String(f.1.describe())).unwrap_or(Value::Null),
        "diverged": r.diverged.as_ref().map(|d| Value::String(format!("t = {:.4} s: {}", d.0, d.1))).unwrap_or(Value::Null),
        "distance_m": num(r.distance_m()),
        "simulated_s": num(r.last.dyn_state.t - r.initial.dyn_state.t),
        "settle_s": settle,
        "mean_speed_mps": m.speed_mps(settle).map(num).unwrap_or(Value::Null),
        "reference_speed_mps": num(reference.speed_mps()),
        "stride_time_s": stride.map(|s| num(s.0)).unwrap_or(Value::Null),
        "reference_stride_time_s": num(reference.stride_time_s()),
        "stride_length_m": stride.map(|s| num(s.1)).unwrap_or(Value::Null),
        "reference_stride_length_m": num(reference.speed_mps() * reference.stride_time_s()),
        "step_count": m.strikes.len(),
        "rms_deg": per_joint(m.rms_error_reported().0, f64::to_degrees),
        "rms_deg_window": m.rms_error_reported().1,
        "max_deg": per_joint(m.max_e, f64::to_degrees),
        "trunk_pitch_range_deg": [num(m.pitch_range.0.to_degrees()), num(m.pitch_range.1.to_degrees())],
        "trunk_pitch_rms_error_deg": num(m.rms_pitch_error_rad().to_degrees()),
        "trunk_pitch_max_error_deg": num(m.max_pitch_dev.to_degrees()),
        "torque_peak_nm": per_joint(m.torque_peak_nm, |x| x),
        "torque_limit_nm": per_joint(w.settings.torque_limit_nm, |x| x),
        "torque_speed_envelope_no_load_radps": w.settings.envelope_no_load_radps,
        "commanded_over_limit_fraction": per_joint(m.commanded_over_limit_fraction(), |x| x),
        "demand_peak_nm": per_joint(m.demand_peak_nm, |x| x),
        "demand_over_limit_fraction": per_joint(m.demand_over_limit_fraction(), |x| x),
        "at_limit_fraction": per_joint(m.at_limit_fraction(), |x| x),
        "rate_limited_fraction": per_joint(m.rate_limited_fraction(), |x| x),
        "rate_peak_radps": per_joint(m.rate_peak_radps, |x| x),
        "torque_change_rms_nm_per_ms": per_joint(m.torque_change_rms_nm_per_ms(), |x| x),
        "torque_change_max_nm_per_ms": per_joint(m.torque_change_max_nm_per_ms(), |x| x),
        "max_penetration_mm": num(m.max_penetration_m * 1e3),
        "cost_of_transport": num(r.cost_of_transport(w)),
        "residual": { "rms": { "x_N": 0.0, "y_N": 0.0, "pitch_Nm": 0.0 }, "peak": { "x_N": 0.0, "y_N": 0.0, "pitch_Nm": 0.0 },
                      "note": "no residual actuator exists in the balanced mode: only gravity, contact and the six joint torques act" },
        "pushes_survived": push.map(|p| json!({"forward_Ns": num(p.forward_ns), "backward_Ns": num(p.backward_ns), "push_time_s": num(p.push_time_s)})).unwrap_or(Value::Null),
        "steps": r.last.steps,
        "wall_s": num(wall_s),
        "params": w.params,
        "settings": {
            "dt_s": w.plant.dt(), "integrator": format!("{:?}", w.plant.config.method),
            "ground_stiffness_n_per_m1_5": w.plant.contact.params.stiffness_n_per_m1_5,
            "ground_dissipation_s_per_m": w.plant.contact.params.dissipation_s_per_m,
            "slope_deg": w.plant.contact.ground.slope_rad.to_degrees(),
            "torque_limits": "planned within the limits by the controller's allocation (no actuator clip acts)",
        },
    })
}
