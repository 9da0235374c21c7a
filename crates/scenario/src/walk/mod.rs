//! The walk, one way in (issue 24): a [`WalkRequest`] ([`request`], rules in [`check`]) is
//! turned into a walker by the one builder ([`build`]: robot, limits by one precedence, the
//! parameters, plan, QP, swing fade; the swarm's re-tuning in [`tune`]) and run by
//! [`walk`]: the free walk (issue 10, [`free`]: the walk, its motor check, pushes) or the
//! report's experiment (report §4.1/§4.3, [`crate::walk_report`]). The CLI (`cargo xtask
//! walk`, `--request FILE`), Python's `biped.walk`, the sweep's walk analysis and `reproduce`
//! all build a request and call [`walk`] (or [`build_walker`] and [`run_free`] to keep the
//! walker for studies), so the same request walks the same everywhere.

pub mod build;
pub mod check;
pub mod free;
pub mod quality;
pub mod recipe;
pub mod request;
pub mod studies;
pub mod tune;

use biped_model::Robot;
use biped_sim::balance::GroundChoice;
use serde::Serialize;
use serde_json::Value;

pub use build::{
    BuiltWalker, COMMITTED_SOURCE, DEFAULT_MOTOR, build_walker, plan_deviation_from_human,
    plan_for, plan_note, request_motor, request_robot, tune_config,
};
pub use check::TUNE_WEIGHT_NAMES;
pub use free::{FreeWalk, run_free, scan_json};
pub use request::{
    PushSpec, RobotSource, TorqueLimitChoice, WALK_REQUEST_SCHEMA, WalkMode, WalkRequest,
};
pub use tune::{ROBUST_CASES, with_trunk_mass};

use crate::error::ScenarioError;
use crate::walk_report::{ReportWalk, ReportWalkRequest, report_walk};

/// Progress of a long step (planning, tuning): the CLI draws a bar on a terminal; the
/// library never prints.
pub trait Progress {
    /// A step of `total` units starts.
    fn start(&mut self, _what: &str, _total: u64) {}
    /// `position` units done; `message` says how it goes.
    fn set(&mut self, _position: u64, _message: &str) {}
    /// The step ended.
    fn finish(&mut self) {}
}

/// No progress shown.
pub struct Silent;

impl Progress for Silent {}

/// The ground of a name: `rubber` (the free walk's default, `rubber-sole` too) or `scone`;
/// the error says what was expected.
pub fn ground_of(name: &str) -> Result<GroundChoice, String> {
    match name {
        "rubber" | "rubber-sole" => Ok(GroundChoice::RubberSole),
        "scone" => Ok(GroundChoice::Scone),
        g => Err(format!("{g:?}: expected `rubber` or `scone`")),
    }
}

/// A finished walk of either kind.
pub enum Walked {
    /// The free walk.
    Free(Box<FreeWalk>),
    /// The report's experiment.
    Report(Box<ReportWalk>),
}

impl Walked {
    /// The JSON summary `walk --json` prints.
    pub fn summary(&self) -> Value {
        match self {
            Walked::Free(f) => f.summary(),
            Walked::Report(r) => crate::walk_report::report_walk_json(r),
        }
    }
}

/// The report experiment's request of a walk request.
pub fn report_request(req: &WalkRequest) -> ReportWalkRequest {
    ReportWalkRequest {
        mode: req.mode.name().into(),
        pso: req.pso.clone().unwrap_or_else(|| "online".into()),
        update: req.update.clone().unwrap_or_else(|| "printed".into()),
        derivative: req.derivative.clone().unwrap_or_else(|| "fd".into()),
        seconds: req.seconds,
        seed: req.seed,
        window_ms: req.window_ms.unwrap_or(2.0),
        advance_ms: req.advance_ms.unwrap_or(200.0),
        record_every: req.record_every,
    }
}

/// Runs a request (module header); `record`: keep the free walk's series (the report's
/// experiment records every `record_every`-th step always).
pub fn walk(
    req: &WalkRequest,
    record: bool,
    progress: &mut dyn Progress,
) -> Result<Walked, ScenarioError> {
    req.validate("request")?;
    match req.mode {
        WalkMode::Balanced => {
            let built = build_walker(req, progress)?;
            Ok(Walked::Free(Box::new(run_free(req, built, record)?)))
        }
        WalkMode::Report | WalkMode::Supported => {
            let robot = match &req.robot {
                Some(_) => Some(request_robot(req)?),
                None => None,
            };
            let r = report_walk(&report_request(req), robot.as_ref())?;
            Ok(Walked::Report(Box::new(r)))
        }
    }
}

/// A sweep's `analyses.walk` request: the free walk's rules ([`WalkRequest::validate`]),
/// mode `balanced` only (the report's experiment knows only the report's robot) and no
/// `robot` (each variant is the robot); errors name `walk.<field>`.
pub fn validate_sweep_walk(req: &WalkRequest, origin: &str) -> Result<(), ScenarioError> {
    let field = |f: &str| format!("walk.{f}");
    if req.mode != WalkMode::Balanced {
        return Err(ScenarioError::spec(
            origin,
            field("mode"),
            format!(
                "{:?}: a sweep walks in the `balanced` mode (the report and supported modes know only the report's own robot)",
                req.mode.name()
            ),
        ));
    }
    if req.robot.is_some() {
        return Err(ScenarioError::spec(
            origin,
            field("robot"),
            "each variant is the robot: give the base robot as the spec's `robot`",
        ));
    }
    req.validate(origin).map_err(|e| match e {
        ScenarioError::Spec {
            origin,
            field: f,
            message,
        } => ScenarioError::Spec {
            origin,
            field: field(&f),
            message,
        },
        other => other,
    })
}

/// A finished free walk as a design table reads it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WalkSummary {
    /// Walked the whole time without falling or diverging.
    pub completed: bool,
    /// Time of the fall (or divergence), s.
    pub stop_time_s: Option<f64>,
    /// The JSON summary of `walk --json` without `wall_s`.
    pub detail: Value,
}

/// The free walk of `robot` as `req` says (its `robot` replaced): the sweep's walk analysis.
pub fn walk_of(robot: &Robot, req: &WalkRequest) -> Result<WalkSummary, ScenarioError> {
    let mut req = req.clone();
    req.robot = Some(RobotSource::Inline(Box::new(robot.clone())));
    let built = build_walker(&req, &mut Silent)?;
    let f = run_free(&req, built, false)?;
    let mut detail = f.summary();
    if let Some(o) = detail.as_object_mut() {
        o.remove("wall_s");
    }
    let stop = f
        .run
        .fall
        .map(|x| x.0)
        .or(f.run.diverged.as_ref().map(|d| d.0));
    Ok(WalkSummary {
        completed: f.run.survived(),
        stop_time_s: stop,
        detail,
    })
}
