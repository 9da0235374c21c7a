//! The typed walk request (issue 24): everything one walk needs, as a serde type that a file,
//! the CLI's flags, Python's keywords, a sweep's variant and `reproduce` all build, and that
//! [`crate::walk::walk`] runs. Flat on purpose: every field is named as its CLI flag
//! (`--slope-deg` ↔ `slope_deg`) and as Python's keyword, so `walk --print-request` writes
//! what `walk --request FILE` and `biped.walk(**request)` read.
//!
//! Rules (checked by [`WalkRequest::validate`], errors name the field): `schema_version` is
//! 1 (absent: 1); unknown fields are refused; a field of another mode is refused (the report
//! and supported modes reproduce the report's experiment on its own robot, so the free
//! walk's fields mean nothing there, and the swarm-PD fields mean nothing to the free walk);
//! every number is range-checked with the bounds the CLI has always applied.

use std::collections::BTreeMap;
use std::path::PathBuf;

use biped_model::Robot;
use biped_sim::balance::SwingFade;
use biped_sim::balance::flight::Flight;
use biped_sim::balance::params::StepTiming;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The request format this code reads and writes.
pub const WALK_REQUEST_SCHEMA: u32 = 1;

/// Which walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WalkMode {
    /// The free robot walks on its own (issue 10): the default.
    #[default]
    Balanced,
    /// Report §4.3 as written: PD tracking with online PSO, free trunk (falls in ≈ 1 s).
    Report,
    /// The report's experiment with the trunk carried by residual actuators (erratum 10).
    Supported,
}

impl WalkMode {
    /// The name in files and flags.
    pub fn name(self) -> &'static str {
        match self {
            WalkMode::Balanced => "balanced",
            WalkMode::Report => "report",
            WalkMode::Supported => "supported",
        }
    }
}

/// The robot to walk: a file (path, relative to the working directory) or a description.
#[derive(Debug, Clone, PartialEq)]
pub enum RobotSource {
    /// A robot file.
    File(PathBuf),
    /// A description given inline (Python's `Robot`, a sweep's variant).
    Inline(Box<Robot>),
}

impl Serialize for RobotSource {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            RobotSource::File(p) => p.serialize(s),
            RobotSource::Inline(r) => r.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for RobotSource {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = serde_json::Value::deserialize(d)?;
        match v {
            serde_json::Value::String(p) => Ok(RobotSource::File(p.into())),
            obj @ serde_json::Value::Object(_) => serde_json::from_value::<Robot>(obj)
                .map(|r| RobotSource::Inline(Box::new(r)))
                .map_err(serde::de::Error::custom),
            other => Err(serde::de::Error::custom(format!(
                "robot: expected a robot file's path or a robot description object, got {other}"
            ))),
        }
    }
}

/// The free walk's torque limits (`--torque-limit-nm`).
#[derive(Debug, Clone, PartialEq)]
pub enum TorqueLimitChoice {
    /// Six limits, N·m (hip, knee, ankle right, then left); one number means all six.
    Values([f64; 6]),
    /// The peak torque of the request's `motor`.
    Motor,
    /// The motor's torque–speed envelope τ_peak (1 − |ω|/ω₀) at each step's joint rates.
    Envelope,
}

impl Serialize for TorqueLimitChoice {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            TorqueLimitChoice::Values(v) if v.iter().all(|x| *x == v[0]) => v[0].serialize(s),
            TorqueLimitChoice::Values(v) => v.serialize(s),
            TorqueLimitChoice::Motor => "motor".serialize(s),
            TorqueLimitChoice::Envelope => "envelope".serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for TorqueLimitChoice {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = serde_json::Value::deserialize(d)?;
        TorqueLimitChoice::from_value(&v).map_err(serde::de::Error::custom)
    }
}

impl TorqueLimitChoice {
    /// From JSON: a number, six numbers, `"motor"` or `"envelope"`.
    pub fn from_value(v: &serde_json::Value) -> Result<Self, String> {
        let expected = "expected a number (N·m, every joint), six numbers (hip, knee, ankle \
                        right, then left), \"motor\" or \"envelope\"";
        match v {
            serde_json::Value::String(s) if s == "motor" => Ok(TorqueLimitChoice::Motor),
            serde_json::Value::String(s) if s == "envelope" => Ok(TorqueLimitChoice::Envelope),
            serde_json::Value::Number(n) => n
                .as_f64()
                .map(|x| TorqueLimitChoice::Values([x; 6]))
                .ok_or_else(|| expected.to_string()),
            serde_json::Value::Array(a) => {
                let xs: Option<Vec<f64>> = a.iter().map(serde_json::Value::as_f64).collect();
                match xs {
                    Some(xs) if xs.len() == 6 => {
                        Ok(TorqueLimitChoice::Values(std::array::from_fn(|i| xs[i])))
                    }
                    Some(xs) if xs.len() == 1 => Ok(TorqueLimitChoice::Values([xs[0]; 6])),
                    _ => Err(format!("{expected}; got {v}")),
                }
            }
            _ => Err(format!("{expected}; got {v}")),
        }
    }
}

/// One push of a user's schedule (`walk --push FORCE_N@START_S[:DURATION_S]`): a horizontal
/// force on the trunk COM, + forward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushSpec {
    /// Force, N (+ forward).
    pub force_n: f64,
    /// Start, s.
    pub start_s: f64,
    /// Duration, s (default 0.1).
    #[serde(default = "tenth")]
    pub duration_s: f64,
}

fn tenth() -> f64 {
    0.1
}

fn schema1() -> u32 {
    WALK_REQUEST_SCHEMA
}
fn ten() -> f64 {
    10.0
}
fn seed1() -> u64 {
    1
}
fn every10() -> u64 {
    10
}
fn is_false(b: &bool) -> bool {
    !*b
}

/// How to walk (module header). `None` / `false`: the default, stated at each field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkRequest {
    /// Format version ([`WALK_REQUEST_SCHEMA`]; absent: 1).
    #[serde(default = "schema1")]
    pub schema_version: u32,
    /// Which walk (default: the free walk, `balanced`).
    #[serde(default)]
    pub mode: WalkMode,
    /// Simulated time, s, in (0, 3600] (default 10).
    #[serde(default = "ten")]
    pub seconds: f64,
    /// Seed of the swarm (tuning, the report's PD gains) and of the sensor noise (default 1).
    #[serde(default = "seed1")]
    pub seed: u64,
    /// Record every N-th 0.1 ms step in the series (default 10; series only, no number moves).
    #[serde(default = "every10")]
    pub record_every: u64,

    // --- report / supported modes -----------------------------------------------------
    /// `online` (the report's, default) or `snapshot`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pso: Option<String>,
    /// `printed` (eq. 4.3 as printed, default) or `standard`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub update: Option<String>,
    /// `fd` (the report's finite difference, default) or `measured`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub derivative: Option<String>,
    /// Window each particle is judged over, ms (default 2, the report's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window_ms: Option<f64>,
    /// Snapshot scheme: live time advanced per iteration, ms (default 200).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub advance_ms: Option<f64>,

    /// The robot (default: the embedded default robot; the report's modes scale the human
    /// reference to it, keeping cadence).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<RobotSource>,

    // --- the free walk (mode balanced) ------------------------------------------------
    /// A tuned-parameter file (default: the embedded committed set `fixtures/walk/balanced.json`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub params: Option<PathBuf>,
    /// `rubber` (Shore-A 80 sole, default) or `scone` (E = 2e6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground: Option<String>,
    /// Ground slope, degrees, + uphill, within ±20 (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slope_deg: Option<f64>,
    /// Joint-angle sensor noise, degrees RMS, in [0, 10] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_deg: Option<f64>,
    /// The plant's joint stops: the leg joints limited to the robot's ranges, as the exported
    /// MJCF limits them (default: off, the committed sets' walks).
    #[serde(default, skip_serializing_if = "is_false")]
    pub joint_stops: bool,
    /// The controller's state: `oracle` (the plant's true state, default: the committed
    /// sets' walks) or `sensors` (estimated from the sensors alone, issue 23).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimator: Option<String>,
    /// With `estimator: sensors`: the sensors' delay, ms, in [0, 10] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_delay_ms: Option<f64>,
    /// Torque limits (default: the precedence of [`crate::walk::build_walker`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit_nm: Option<TorqueLimitChoice>,
    /// The motor (`fixtures/motors.json`) the walk is checked against, and whose peak or
    /// envelope `torque_limit_nm: "motor" | "envelope"` takes (default: the one `sizing`
    /// chooses for the default robot, [`crate::walk::DEFAULT_MOTOR`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<String>,
    /// The hips' motor, where it differs from `motor` (issue 22: "the motor chosen for each
    /// joint kind — hip, knee, ankle may differ"): its peak, envelope and ratings apply to
    /// both hips.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_hip: Option<String>,
    /// The knees' motor, where it differs from `motor`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_knee: Option<String>,
    /// The ankles' motor, where it differs from `motor`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_ankle: Option<String>,
    /// Track this planned stride (`stride_plan.json`) instead of the parameters' own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan: Option<PathBuf>,
    /// Plan this robot's periodic stride first (about a minute), then track it.
    #[serde(default, skip_serializing_if = "is_false")]
    pub plan_stride: bool,
    /// A parameter file's plan that does not fit this robot is planned afresh (default: the
    /// walk is refused with what to do).
    #[serde(default, skip_serializing_if = "is_false")]
    pub replan: bool,
    /// With a plan: share (0–1) of the planned sphere forces in the computed torque
    /// (default: the parameter file's, 0 without one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planned_force_share: Option<f64>,
    /// Allocate torques by the whole-body QP (default: the parameter file's choice).
    #[serde(default, skip_serializing_if = "is_false")]
    pub whole_body_qp: bool,
    /// Whole-body QP: bound on each torque's change, N·m per ms, 0.1–1e4 (default: the file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub qp_torque_rate: Option<f64>,
    /// Bound on each torque's change, N·m per ms, 0.1–1e4, in every allocation: computed
    /// torque (also the QP's fallback) and the whole-body QP unless `qp_torque_rate` is
    /// given (default: the `params` file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_rate_nm_per_ms: Option<f64>,
    /// Step-timing adaptation from the DCM (`biped_sim::balance::params::StepTiming`:
    /// `gain_per_m`, `max_rate`, `deadband_m`; default: the `params` file's, else none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_timing: Option<StepTiming>,
    /// The unloaded-stance rule (`biped_sim::balance::flight::Flight`: `load_n`, `min_s`;
    /// default: the `params` file's, else none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<Flight>,
    /// Joint kinds whose reshaping fades out over the swing (default: the file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape_swing_fade: Option<SwingFade>,
    /// Re-tune the balance parameters with the swarm first.
    #[serde(default, skip_serializing_if = "is_false")]
    pub tune: bool,
    /// With `tune`: also judge every particle on ±2° slopes and trunk mass ±20 %.
    #[serde(default, skip_serializing_if = "is_false")]
    pub tune_robust: bool,
    /// With `tune`: swarm size, 2–1000 (default 32).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_particles: Option<usize>,
    /// With `tune`: swarm iterations, 1–10000 (default 30).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_iterations: Option<usize>,
    /// With `tune`: keep the 12 reshaping coefficients as given.
    #[serde(default, skip_serializing_if = "is_false")]
    pub tune_keep_shape: bool,
    /// With `tune`: cost weights by name (fall, speed, effort, limit, stride_time, pitch,
    /// worst_joint, stride_length), each in [0, 1e6]; the others stay the standard ones.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_weights: Option<BTreeMap<String, f64>>,
    /// With `tune`: the rollout window, s, 0.5–30 (default 6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_window_s: Option<f64>,
    /// With `tune`: the 0.1 s horizontal pushes (N) each particle must recover from, at
    /// most 8 of at most 5000 N (default 200, −200). A study setting: no CLI flag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_pushes_n: Option<Vec<f64>>,
    /// With `tune`: push at the push test's moment instead of the second snapshot (study).
    #[serde(default, skip_serializing_if = "is_false")]
    pub tune_pushes_mid_stance: bool,
    /// With `tune`: apply each of `tune_pushes_n` at this many moments spread over one stride
    /// (1–24; `TuneConfig::push_moments`) instead of at one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_push_moments: Option<usize>,
    /// With `tune`: the joint-angle noise of the noise scenarios, degrees RMS, in (0, 5]
    /// (needs `tune_noise_seeds`; `TuneConfig::noise_rad`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_noise_deg: Option<f64>,
    /// With `tune`: one scenario per seed (at most 8), the start walked with
    /// `tune_noise_deg` of joint-angle noise of that seed (`TuneConfig::noise_seeds`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_noise_seeds: Option<Vec<u64>>,
    /// With `tune`: start the other particles within ± this share of each parameter's
    /// range around the start set, in (0, 1] (`TuneConfig::init_spread`; default: over the
    /// whole bounds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_init_spread: Option<f64>,
    /// Also find the largest 0.1 s pushes survived at mid-stance, both ways.
    #[serde(default, skip_serializing_if = "is_false")]
    pub push_test: bool,
    /// A user's pushes (at most 8), applied in the walk.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub push: Option<Vec<PushSpec>>,
    /// Pushes of `push_ns` at this many moments spread over one stride (issue 22's
    /// protocol, both ways), 1–96: the share survived.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub push_random: Option<usize>,
    /// With `push_random`: each push's impulse, N·s (0.1 s long), in (0, 1000].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub push_ns: Option<f64>,
    /// Repeat the push test at this many successive right mid-stances, 1–50.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub push_scan: Option<usize>,
}

impl Default for WalkRequest {
    fn default() -> Self {
        // Every field at its serde default: the free walk of the default robot for 10 s.
        serde_json::from_str("{}").unwrap_or_else(|_| unreachable!("an empty request parses"))
    }
}
