//! The balanced free walk of one robot (issue 10; `biped_sim::balance`): computed-torque
//! control with the torques allocated within the limits, the human reference phase-locked to
//! the robot's heel strikes, SIMBICON foot placement; parameters either the committed set
//! (`fixtures/walk/balanced.json`, tuned for the default robot) or re-tuned by the swarm for
//! this robot. Result: the summary of `walk --mode balanced --json` (minus wall time, which
//! is not a property of the robot) and the numbers a design table shows.
//!
//! Only the balanced mode runs on a robot other than the embedded one: the report and
//! supported modes reproduce the report's experiment on its own robot.

use biped_model::Robot;
use biped_sim::balance::{
    BalanceSettings, GroundChoice, PushProtocol, Quiet, RunOptions, TuneConfig, balanced_walker,
    committed_params, push_test, run_balanced, summary_json, tune,
};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::ScenarioError;

/// How to walk.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkRequest {
    /// `balanced` (the only mode that walks a robot other than the report's).
    #[serde(default = "balanced")]
    pub mode: String,
    /// Simulated time, s.
    #[serde(default = "ten")]
    pub seconds: f64,
    /// Seed of the swarm (with `tune`).
    #[serde(default = "seed1")]
    pub seed: u64,
    /// `rubber` (default) or `scone`.
    #[serde(default = "rubber")]
    pub ground: String,
    /// Re-tune the balance parameters by the swarm for this robot (≈ 100 s per variant).
    #[serde(default)]
    pub tune: bool,
    /// Also find the largest pushes survived (bisection, ≈ 20 walks).
    #[serde(default)]
    pub push_test: bool,
}

fn balanced() -> String {
    "balanced".into()
}
fn rubber() -> String {
    "rubber".into()
}
fn ten() -> f64 {
    10.0
}
fn seed1() -> u64 {
    1
}

impl Default for WalkRequest {
    fn default() -> Self {
        WalkRequest {
            mode: balanced(),
            seconds: 10.0,
            seed: 1,
            ground: rubber(),
            tune: false,
            push_test: false,
        }
    }
}

impl WalkRequest {
    /// Checks the fields (errors name the field).
    pub fn validate(&self, origin: &str) -> Result<(), ScenarioError> {
        if self.mode != "balanced" {
            return Err(ScenarioError::spec(
                origin,
                "walk.mode",
                format!(
                    "{:?}: a sweep walks in the `balanced` mode (the report and supported modes know only the report's own robot)",
                    self.mode
                ),
            ));
        }
        if !(self.seconds.is_finite() && self.seconds > 0.0 && self.seconds <= 3600.0) {
            return Err(ScenarioError::spec(
                origin,
                "walk.seconds",
                format!("must be in (0, 3600] s, got {}", self.seconds),
            ));
        }
        ground_of(&self.ground).map_err(|m| ScenarioError::spec(origin, "walk.ground", m))?;
        Ok(())
    }
}

/// The ground of a name: `rubber` (the free walk's default, `rubber-sole` too) or `scone`;
/// the error says what was expected.
pub fn ground_of(name: &str) -> Result<GroundChoice, String> {
    match name {
        "rubber" | "rubber-sole" => Ok(GroundChoice::RubberSole),
        "scone" => Ok(GroundChoice::Scone),
        g => Err(format!("{g:?}: expected `rubber` or `scone`")),
    }
}

/// A finished walk.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WalkSummary {
    /// Walked the whole time without falling or diverging.
    pub completed: bool,
    /// Time of the fall (or divergence), s.
    pub stop_time_s: Option<f64>,
    /// The JSON summary of `walk --mode balanced --json` without `wall_s`.
    pub detail: Value,
}

/// Walks `robot` (module header).
pub fn walk_of(robot: &Robot, req: &WalkRequest) -> Result<WalkSummary, ScenarioError> {
    req.validate("walk")?;
    let ground = ground_of(&req.ground).map_err(|m| ScenarioError::spec("walk", "ground", m))?;
    let (params, mut source) = committed_params()?;
    source = format!("fixtures/walk/balanced.json (tuned for the default robot): {source}");
    let mut walker = balanced_walker(
        robot,
        ground,
        0.0,
        params,
        BalanceSettings::for_robot(robot),
    )?;
    if req.tune {
        let mut cfg = TuneConfig::standard(req.seed);
        cfg.start = params;
        let out = tune(&walker, &cfg, |_, _| {})?;
        walker = walker.with_params(out.params)?;
        source = format!(
            "tuned for this robot: {} particles × {} iterations, seed {}, cost {:.4}",
            cfg.particles, cfg.iterations, cfg.seed, out.cost
        );
    }
    let start = walker.initial_state(0.2);
    let run = run_balanced(&walker, &start, &RunOptions::plain(req.seconds), &mut Quiet);
    let push = if req.push_test {
        push_test(&walker, &walker.params, &start, &PushProtocol::default())
    } else {
        None
    };
    let mut detail = summary_json(&walker, &run, push.as_ref(), &robot.name, &source, 0.0);
    if let Some(o) = detail.as_object_mut() {
        o.remove("wall_s");
    }
    let stop = run.fall.map(|f| f.0).or(run.diverged.as_ref().map(|d| d.0));
    Ok(WalkSummary {
        completed: run.survived(),
        stop_time_s: stop,
        detail,
    })
}
