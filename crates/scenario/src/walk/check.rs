//! The rules of a [`WalkRequest`] (module [`super::request`]): the schema version, the
//! fields each mode reads, every number's range (the bounds the CLI has always applied) and
//! the fields that need another (`tune_robust` needs `tune`, `qp_torque_rate` the QP, …).
//! Each error is a [`ScenarioError::Spec`] naming the field, its message starting with the
//! value and saying what would be right; the CLI shows `field` as its flag (`--slope-deg`),
//! Python as its keyword.

use crate::error::ScenarioError;
use crate::walk::request::{WALK_REQUEST_SCHEMA, WalkMode, WalkRequest};

/// The cost weights the swarm knows (`TuneConfig::weights` then `extra_weights`).
pub const TUNE_WEIGHT_NAMES: [&str; 8] = [
    "fall",
    "speed",
    "effort",
    "limit",
    "stride_time",
    "pitch",
    "worst_joint",
    "stride_length",
];

impl WalkRequest {
    /// Every field's name (as in files, flags with `-` for `_`, and Python's keywords).
    pub const FIELDS: [&'static str; 51] = [
        "schema_version",
        "mode",
        "seconds",
        "seed",
        "record_every",
        "pso",
        "update",
        "derivative",
        "window_ms",
        "advance_ms",
        "robot",
        "params",
        "ground",
        "slope_deg",
        "noise_deg",
        "joint_stops",
        "estimator",
        "sensor_delay_ms",
        "torque_limit_nm",
        "motor",
        "motor_hip",
        "motor_knee",
        "motor_ankle",
        "plan",
        "plan_stride",
        "replan",
        "planned_force_share",
        "whole_body_qp",
        "qp_torque_rate",
        "torque_rate_nm_per_ms",
        "step_timing",
        "flight",
        "shape_swing_fade",
        "tune",
        "tune_robust",
        "tune_particles",
        "tune_iterations",
        "tune_keep_shape",
        "tune_weights",
        "tune_window_s",
        "tune_pushes_n",
        "tune_pushes_mid_stance",
        "tune_push_moments",
        "tune_noise_deg",
        "tune_noise_seeds",
        "tune_init_spread",
        "push_test",
        "push",
        "push_random",
        "push_ns",
        "push_scan",
    ];

    /// The fields given that belong to the report's experiment (modes report, supported).
    pub fn report_fields_given(&self) -> Vec<&'static str> {
        let mut f = Vec::new();
        let given = [
            ("pso", self.pso.is_some()),
            ("update", self.update.is_some()),
            ("derivative", self.derivative.is_some()),
            ("window_ms", self.window_ms.is_some()),
            ("advance_ms", self.advance_ms.is_some()),
        ];
        f.extend(given.iter().filter(|g| g.1).map(|g| g.0));
        f
    }

    /// The fields given that belong to the free walk (mode balanced).
    pub fn free_fields_given(&self) -> Vec<&'static str> {
        let given = [
            ("params", self.params.is_some()),
            ("ground", self.ground.is_some()),
            ("slope_deg", self.slope_deg.is_some()),
            ("noise_deg", self.noise_deg.is_some()),
            ("joint_stops", self.joint_stops),
            ("estimator", self.estimator.is_some()),
            ("sensor_delay_ms", self.sensor_delay_ms.is_some()),
            ("torque_limit_nm", self.torque_limit_nm.is_some()),
            ("motor", self.motor.is_some()),
            ("motor_hip", self.motor_hip.is_some()),
            ("motor_knee", self.motor_knee.is_some()),
            ("motor_ankle", self.motor_ankle.is_some()),
            ("plan", self.plan.is_some()),
            ("plan_stride", self.plan_stride),
            ("replan", self.replan),
            ("planned_force_share", self.planned_force_share.is_some()),
            ("whole_body_qp", self.whole_body_qp),
            ("qp_torque_rate", self.qp_torque_rate.is_some()),
            (
                "torque_rate_nm_per_ms",
                self.torque_rate_nm_per_ms.is_some(),
            ),
            ("step_timing", self.step_timing.is_some()),
            ("flight", self.flight.is_some()),
            ("shape_swing_fade", self.shape_swing_fade.is_some()),
            ("tune", self.tune),
            ("tune_robust", self.tune_robust),
            ("tune_particles", self.tune_particles.is_some()),
            ("tune_iterations", self.tune_iterations.is_some()),
            ("tune_keep_shape", self.tune_keep_shape),
            ("tune_weights", self.tune_weights.is_some()),
            ("tune_window_s", self.tune_window_s.is_some()),
            ("tune_pushes_n", self.tune_pushes_n.is_some()),
            ("tune_pushes_mid_stance", self.tune_pushes_mid_stance),
            ("tune_push_moments", self.tune_push_moments.is_some()),
            ("tune_noise_deg", self.tune_noise_deg.is_some()),
            ("tune_noise_seeds", self.tune_noise_seeds.is_some()),
            ("tune_init_spread", self.tune_init_spread.is_some()),
            ("push_test", self.push_test),
            ("push", self.push.is_some()),
            ("push_random", self.push_random.is_some()),
            ("push_ns", self.push_ns.is_some()),
            ("push_scan", self.push_scan.is_some()),
        ];
        given.iter().filter(|g| g.1).map(|g| g.0).collect()
    }

    /// Checks every rule (module header); `origin` names the request in errors (a file's
    /// path, `flags`, `walk()`).
    pub fn validate(&self, origin: &str) -> Result<(), ScenarioError> {
        let err = |field: &str, m: String| ScenarioError::spec(origin, field, m);
        if self.schema_version != WALK_REQUEST_SCHEMA {
            return Err(err(
                "schema_version",
                format!(
                    "{}: this biped reads walk requests of schema_version {WALK_REQUEST_SCHEMA}",
                    self.schema_version
                ),
            ));
        }
        if !(self.seconds.is_finite() && self.seconds > 0.0 && self.seconds <= 3600.0) {
            return Err(err(
                "seconds",
                format!("{}: must be in (0, 3600]", self.seconds),
            ));
        }
        if self.record_every == 0 {
            return Err(err("record_every", "0: must be >= 1".into()));
        }
        let other = match self.mode {
            WalkMode::Balanced => self.report_fields_given(),
            WalkMode::Report | WalkMode::Supported => self.free_fields_given(),
        };
        if let Some(f) = other.first() {
            let owner = if self.mode == WalkMode::Balanced {
                "the report's experiment (mode report or supported)"
            } else {
                "the free walk (mode balanced)"
            };
            return Err(err(
                f,
                format!("is a setting of {owner}, not of mode {}", self.mode.name()),
            ));
        }
        match self.mode {
            WalkMode::Balanced => self.validate_free(origin),
            WalkMode::Report | WalkMode::Supported => Ok(()),
        }
    }

    fn validate_free(&self, origin: &str) -> Result<(), ScenarioError> {
        let err = |field: &str, m: String| ScenarioError::spec(origin, field, m);
        if let Some(s) = self.slope_deg
            && !(s.is_finite() && s.abs() <= 20.0)
        {
            return Err(err("slope_deg", format!("{s}: must be within ±20°")));
        }
        if let Some(n) = self.noise_deg
            && !(n.is_finite() && (0.0..=10.0).contains(&n))
        {
            return Err(err("noise_deg", format!("{n}: must be in [0, 10]")));
        }
        match self.estimator.as_deref() {
            None | Some("oracle") => {
                if self.sensor_delay_ms.is_some() {
                    return Err(err(
                        "sensor_delay_ms",
                        "needs `estimator`: \"sensors\"".into(),
                    ));
                }
            }
            Some("sensors") => {}
            Some(e) => {
                return Err(err(
                    "estimator",
                    format!("{e:?}: expected \"oracle\" (the plant's true state) or \"sensors\""),
                ));
            }
        }
        if let Some(d) = self.sensor_delay_ms
            && !(d.is_finite() && (0.0..=10.0).contains(&d))
        {
            return Err(err(
                "sensor_delay_ms",
                format!("{d}: must be in [0, 10] ms"),
            ));
        }
        if let Some(g) = &self.ground {
            crate::walk::ground_of(g).map_err(|m| err("ground", m))?;
        }
        if let Some(n) = self.push_scan
            && !(1..=50).contains(&n)
        {
            return Err(err(
                "push_scan",
                format!("{n}: the number of mid-stances to push at must be 1–50"),
            ));
        }
        self.validate_pushes(origin)?;
        if let Some(st) = &self.step_timing {
            st.validate("step_timing")
                .map_err(|e| err("step_timing", e.to_string()))?;
        }
        if let Some(f) = &self.flight {
            f.validate("flight")
                .map_err(|e| err("flight", e.to_string()))?;
        }
        for (field, rate) in [
            ("qp_torque_rate", self.qp_torque_rate),
            ("torque_rate_nm_per_ms", self.torque_rate_nm_per_ms),
        ] {
            if let Some(r) = rate
                && !(r.is_finite() && (0.1..=1e4).contains(&r))
            {
                return Err(err(
                    field,
                    format!("{r}: the torque rate bound must be 0.1–10000 N·m per ms"),
                ));
            }
        }
        if let Some(s) = self.planned_force_share
            && !(s.is_finite() && (0.0..=1.0).contains(&s))
        {
            return Err(err(
                "planned_force_share",
                format!("{s}: the share must be in [0, 1]"),
            ));
        }
        if self.plan.is_some() && self.plan_stride {
            return Err(err("plan_stride", "with `plan`: give one".into()));
        }
        if let Some(p) = &self.tune_pushes_n
            && (p.len() > 8 || p.iter().any(|f| !(f.is_finite() && f.abs() <= 5000.0)))
        {
            return Err(err(
                "tune_pushes_n",
                format!("{p:?}: at most 8 pushes of at most 5000 N each"),
            ));
        }
        if let Some(n) = self.tune_push_moments {
            if !(1..=24).contains(&n) {
                return Err(err(
                    "tune_push_moments",
                    format!("{n}: 1 to 24 moments over the stride"),
                ));
            }
            if self.tune_pushes_mid_stance {
                return Err(err(
                    "tune_push_moments",
                    "with `tune_pushes_mid_stance`: give one".into(),
                ));
            }
        }
        self.validate_tune_noise(origin)?;
        self.validate_tune(origin)
    }

    fn validate_tune_noise(&self, origin: &str) -> Result<(), ScenarioError> {
        let err = |field: &str, m: String| ScenarioError::spec(origin, field, m);
        match (self.tune_noise_deg, &self.tune_noise_seeds) {
            (Some(d), _) if !(d.is_finite() && d > 0.0 && d <= 5.0) => Err(err(
                "tune_noise_deg",
                format!("{d}: the noise must be in (0, 5] degrees RMS"),
            )),
            (Some(_), None) => Err(err(
                "tune_noise_deg",
                "needs `tune_noise_seeds` (one scenario per seed)".into(),
            )),
            (None, Some(_)) => Err(err(
                "tune_noise_seeds",
                "needs `tune_noise_deg` (the noise of those scenarios)".into(),
            )),
            (Some(_), Some(s)) if s.is_empty() || s.len() > 8 => Err(err(
                "tune_noise_seeds",
                format!("{} seeds: give 1 to 8", s.len()),
            )),
            _ => Ok(()),
        }
    }

    fn validate_pushes(&self, origin: &str) -> Result<(), ScenarioError> {
        let err = |field: &str, m: String| ScenarioError::spec(origin, field, m);
        if let Some(list) = &self.push {
            if list.len() > biped_sim::balance::MAX_SCHEDULED_PUSHES {
                return Err(err(
                    "push",
                    format!(
                        "{} pushes: at most {}",
                        list.len(),
                        biped_sim::balance::MAX_SCHEDULED_PUSHES
                    ),
                ));
            }
            for p in list {
                let at = format!("{}@{}:{}", p.force_n, p.start_s, p.duration_s);
                if !(p.force_n.is_finite() && p.force_n.abs() <= 1e4) {
                    return Err(err(
                        "push",
                        format!("{at}: the force must be finite, at most 10 kN"),
                    ));
                }
                if !(p.duration_s.is_finite() && p.duration_s > 0.0 && p.duration_s <= 10.0) {
                    return Err(err(
                        "push",
                        format!("{at}: the duration must be in (0, 10] s"),
                    ));
                }
                if !(p.start_s.is_finite() && p.start_s >= 0.0 && p.start_s < self.seconds) {
                    return Err(err(
                        "push",
                        format!(
                            "{at}: the start must be within the walk, [0, {}) s",
                            self.seconds
                        ),
                    ));
                }
            }
        }
        match (self.push_random, self.push_ns) {
            (Some(n), Some(j)) => {
                if !(1..=96).contains(&n) {
                    return Err(err(
                        "push_random",
                        format!("{n}: the moments over a stride must be 1–96"),
                    ));
                }
                if !(j.is_finite() && j > 0.0 && j <= 1000.0) {
                    return Err(err(
                        "push_ns",
                        format!("{j}: the impulse must be in (0, 1000] N·s"),
                    ));
                }
            }
            (Some(_), None) => {
                return Err(err("push_random", "needs `push_ns`, the impulse".into()));
            }
            (None, Some(_)) => {
                return Err(err("push_ns", "needs `push_random`, the moments".into()));
            }
            (None, None) => {}
        }
        Ok(())
    }

    fn validate_tune(&self, origin: &str) -> Result<(), ScenarioError> {
        let err = |field: &str, m: String| ScenarioError::spec(origin, field, m);
        if !self.tune {
            let needs = [
                ("tune_robust", self.tune_robust),
                ("tune_weights", self.tune_weights.is_some()),
                ("tune_pushes_mid_stance", self.tune_pushes_mid_stance),
                ("tune_push_moments", self.tune_push_moments.is_some()),
                ("tune_window_s", self.tune_window_s.is_some()),
                ("tune_keep_shape", self.tune_keep_shape),
                ("tune_particles", self.tune_particles.is_some()),
                ("tune_iterations", self.tune_iterations.is_some()),
                ("tune_pushes_n", self.tune_pushes_n.is_some()),
                ("tune_push_moments", self.tune_push_moments.is_some()),
                ("tune_noise_deg", self.tune_noise_deg.is_some()),
                ("tune_noise_seeds", self.tune_noise_seeds.is_some()),
                ("tune_init_spread", self.tune_init_spread.is_some()),
            ];
            if let Some((f, _)) = needs.iter().find(|n| n.1) {
                return Err(err(f, "needs `tune`".into()));
            }
            return Ok(());
        }
        let p = self.tune_particles.unwrap_or(32);
        let i = self.tune_iterations.unwrap_or(30);
        if !(2..=1000).contains(&p) {
            return Err(err("tune_particles", format!("{p}: need 2–1000 particles")));
        }
        if !(1..=10_000).contains(&i) {
            return Err(err(
                "tune_iterations",
                format!("{i}: need 1–10000 iterations"),
            ));
        }
        if let Some(r) = self.tune_init_spread
            && !(r.is_finite() && r > 0.0 && r <= 1.0)
        {
            return Err(err(
                "tune_init_spread",
                format!(
                    "{r}: the start spread must be in (0, 1], a share of each parameter's range"
                ),
            ));
        }
        if let Some(w) = self.tune_window_s
            && !(w.is_finite() && (0.5..=30.0).contains(&w))
        {
            return Err(err(
                "tune_window_s",
                format!("{w}: the rollout window must be 0.5–30 s"),
            ));
        }
        if let Some(ws) = &self.tune_weights {
            for (k, v) in ws {
                if !TUNE_WEIGHT_NAMES.contains(&k.as_str()) {
                    return Err(err(
                        "tune_weights",
                        format!(
                            "unknown weight {k:?}; expected one of {}",
                            TUNE_WEIGHT_NAMES.join(", ")
                        ),
                    ));
                }
                if !(v.is_finite() && (0.0..=1e6).contains(v)) {
                    return Err(err(
                        "tune_weights",
                        format!("{k} = {v}: a weight must be finite and in [0, 1e6]"),
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
#[path = "check_tests.rs"]
mod tests;
