//! Regenerable tuning (issue 22: "a committed, machine-readable recipe … that `walk --tune
//! --recipe FILE` replays from scratch to the committed set bit for bit"). A recipe is a
//! free-walk request (the robot, ground, limits, torque-rate bound, step timing, … every stage
//! shares) and a list of swarm stages, each with its own seed, budget, weights and scenarios.
//! Stage k tunes from stage k − 1's parameters (stage 1 from the recipe's `start`), through
//! the same builder and swarm as `walk --tune` ([`crate::walk::build_walker`]), and writes
//! its tuned file; the last stage's file is the recipe's product. The swarm is deterministic
//! for a seed whatever the thread count, so the product is the same to the last bit on any
//! machine that runs the same code.
//!
//! Every written file records the recipe's FNV-1a fingerprint, the stage and the commit
//! (`TunedFile::recipe`). With `reproduces`, the product's parameters and settings are
//! compared bit for bit with that committed file.
//!
//! Paths in a recipe (`start`, the request's `robot`, `params`, `plan`, `reproduces`) are
//! relative to the recipe file's folder.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub use biped_sim::balance::tuned::RecipeStamp;
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;

mod run;
use crate::sweep::spec::fnv1a;
use crate::walk::request::{RobotSource, WalkMode, WalkRequest};
pub use run::{RecipeOutcome, StageOutcome, run_recipe, tuned_differences, tuned_file_of};

/// The recipe format this code reads.
pub const RECIPE_SCHEMA: u32 = 1;

/// Where stage 1 starts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RecipeStart {
    /// The controller's hand-set initial parameters (`BalanceParams::default()`: from scratch).
    Initial,
    /// A tuned file (relative to the recipe's folder).
    File(PathBuf),
}

/// One stage: a swarm stage (the `tune_*` fields of a request, and its seed), or, with
/// `tune: false`, a stage that moves no parameter and only adds a setting (`flight`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecipeStage {
    /// Its name (the file it writes is `stage_<name>.json`).
    pub name: String,
    /// Why it exists, one line.
    #[serde(default)]
    pub about: String,
    /// Whether the swarm runs (default true); false: the parameters stay as they are.
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub tune: bool,
    /// The swarm's seed (a tuning stage needs one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// The unloaded-stance rule from this stage on (`biped_sim::balance::flight::Flight`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<biped_sim::balance::flight::Flight>,
    /// Swarm size (default 32).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_particles: Option<usize>,
    /// Iterations (default 30).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_iterations: Option<usize>,
    /// Cost weights by name (the others as `walk --tune`'s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_weights: Option<BTreeMap<String, f64>>,
    /// Rollout window, s (default 6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_window_s: Option<f64>,
    /// Also the ±2° slopes and trunk mass ±20 %.
    #[serde(default)]
    pub tune_robust: bool,
    /// Keep the 12 reshaping coefficients.
    #[serde(default)]
    pub tune_keep_shape: bool,
    /// The pushes each particle must survive, N for 0.1 s (default ±200).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_pushes_n: Option<Vec<f64>>,
    /// The pushes at the push test's mid-stance moment.
    #[serde(default)]
    pub tune_pushes_mid_stance: bool,
    /// The pushes at this many moments spread over one stride.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_push_moments: Option<usize>,
    /// The noise scenarios' joint-angle noise, degrees RMS (with `tune_noise_seeds`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_noise_deg: Option<f64>,
    /// One noise scenario per seed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_noise_seeds: Option<Vec<u64>>,
    /// The other particles start within ± this share of each range around the stage's
    /// start (default: over the whole bounds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune_init_spread: Option<f64>,
}

fn yes() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

/// A recipe file (module header).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recipe {
    /// Must be [`RECIPE_SCHEMA`].
    pub schema_version: u32,
    /// Its name.
    pub name: String,
    /// What it makes and why one would pick it, one line.
    pub about: String,
    /// Where stage 1 starts.
    pub start: RecipeStart,
    /// The request every stage shares (mode balanced; no `params`, no `tune*` field: the
    /// stages give those).
    #[serde(default)]
    pub request: WalkRequest,
    /// The stages, in order (at least one).
    pub stages: Vec<RecipeStage>,
    /// The committed file the product must equal bit for bit (relative to the recipe).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reproduces: Option<PathBuf>,
}

/// A loaded recipe: the recipe, its folder and fingerprint.
#[derive(Debug, Clone)]
pub struct LoadedRecipe {
    /// The recipe.
    pub recipe: Recipe,
    /// Its file.
    pub path: PathBuf,
    /// FNV-1a 64 of its bytes (hex).
    pub fnv1a: String,
}

pub(crate) fn err(origin: &Path, field: &str, m: impl Into<String>) -> ScenarioError {
    ScenarioError::spec(&origin.display().to_string(), field, m)
}

/// Reads and checks a recipe file: JSON errors give the line and column; every stage's
/// request is validated, naming `stages[k].<field>`.
pub fn read_recipe(path: &Path) -> Result<LoadedRecipe, ScenarioError> {
    let bytes = std::fs::read(path).map_err(|e| err(path, "file", format!("cannot read: {e}")))?;
    let text = std::str::from_utf8(&bytes).map_err(|_| err(path, "file", "is not UTF-8 text"))?;
    let recipe: Recipe = serde_json::from_str(text).map_err(|e| {
        err(
            path,
            "file",
            format!("line {}, column {}: {e}", e.line(), e.column()),
        )
    })?;
    let loaded = LoadedRecipe {
        recipe,
        path: path.to_path_buf(),
        fnv1a: format!("{:016x}", fnv1a(&bytes)),
    };
    check(&loaded)?;
    Ok(loaded)
}

fn check(l: &LoadedRecipe) -> Result<(), ScenarioError> {
    let r = &l.recipe;
    let p = &l.path;
    if r.schema_version != RECIPE_SCHEMA {
        return Err(err(
            p,
            "schema_version",
            format!(
                "{}: this biped reads recipes of schema_version {RECIPE_SCHEMA}",
                r.schema_version
            ),
        ));
    }
    if r.stages.is_empty() {
        return Err(err(p, "stages", "empty: a recipe needs at least one stage"));
    }
    let q = &r.request;
    if q.mode != WalkMode::Balanced {
        return Err(err(
            p,
            "request.mode",
            "a recipe tunes the free walk (mode balanced)",
        ));
    }
    for (field, given) in [
        ("params", q.params.is_some()),
        ("tune", q.tune),
        ("tune_robust", q.tune_robust),
        ("tune_particles", q.tune_particles.is_some()),
        ("tune_iterations", q.tune_iterations.is_some()),
        ("tune_weights", q.tune_weights.is_some()),
        ("tune_window_s", q.tune_window_s.is_some()),
        ("tune_keep_shape", q.tune_keep_shape),
        ("tune_pushes_n", q.tune_pushes_n.is_some()),
        ("tune_pushes_mid_stance", q.tune_pushes_mid_stance),
        ("tune_push_moments", q.tune_push_moments.is_some()),
        ("tune_noise_deg", q.tune_noise_deg.is_some()),
        ("tune_noise_seeds", q.tune_noise_seeds.is_some()),
        ("tune_init_spread", q.tune_init_spread.is_some()),
        ("plan_stride", q.plan_stride),
        ("replan", q.replan),
    ] {
        if given {
            return Err(err(
                p,
                &format!("request.{field}"),
                "is set by the recipe itself (`start`, the stages); remove it from `request`",
            ));
        }
    }
    let mut names = std::collections::BTreeSet::new();
    for (k, s) in r.stages.iter().enumerate() {
        let ok_name = !s.name.is_empty()
            && s.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if !ok_name || !names.insert(s.name.clone()) {
            return Err(err(
                p,
                &format!("stages[{k}].name"),
                format!(
                    "{:?}: a stage needs a unique name of letters, digits, _ or -",
                    s.name
                ),
            ));
        }
        let at = |field: &str| format!("stages[{k}].{field}");
        match (s.tune, s.seed) {
            (true, None) => {
                return Err(err(p, &at("seed"), "a tuning stage needs its swarm's seed"));
            }
            (false, Some(_)) => {
                return Err(err(
                    p,
                    &at("seed"),
                    "a stage with \"tune\": false runs no swarm; remove the seed",
                ));
            }
            _ => {}
        }
        if !s.tune {
            let untuned = RecipeStage {
                name: s.name.clone(),
                about: s.about.clone(),
                tune: false,
                seed: None,
                flight: s.flight,
                ..empty_stage()
            };
            if *s != untuned {
                return Err(err(
                    p,
                    &at("tune"),
                    "a stage with \"tune\": false moves no parameter: it takes no tune_* field",
                ));
            }
            if s.flight.is_none() {
                return Err(err(
                    p,
                    &at("tune"),
                    "a stage with \"tune\": false must add a setting (flight)",
                ));
            }
        }
        let req = stage_request(l, s, Path::new("start.json"));
        req.validate(&p.display().to_string())
            .map_err(|e| e.under(&format!("stages[{k}]")))?;
    }
    Ok(())
}

/// A path of the recipe, relative to its folder.
pub(crate) fn beside(l: &LoadedRecipe, rel: &Path) -> PathBuf {
    if rel.is_absolute() {
        rel.to_path_buf()
    } else {
        l.path.parent().unwrap_or(Path::new(".")).join(rel)
    }
}

/// The request of stage `s`, tuning from the tuned file `from`.
pub(crate) fn stage_request(l: &LoadedRecipe, s: &RecipeStage, from: &Path) -> WalkRequest {
    let mut req = l.recipe.request.clone();
    if let Some(RobotSource::File(f)) = &req.robot {
        req.robot = Some(RobotSource::File(beside(l, f)));
    }
    if let Some(p) = &req.plan {
        req.plan = Some(beside(l, p));
    }
    req.params = Some(from.to_path_buf());
    req.tune = s.tune;
    if let Some(seed) = s.seed {
        req.seed = seed;
    }
    if s.flight.is_some() {
        req.flight = s.flight;
    }
    req.tune_particles = s.tune_particles;
    req.tune_iterations = s.tune_iterations;
    req.tune_weights = s.tune_weights.clone();
    req.tune_window_s = s.tune_window_s;
    req.tune_robust = s.tune_robust;
    req.tune_keep_shape = s.tune_keep_shape;
    req.tune_pushes_n = s.tune_pushes_n.clone();
    req.tune_pushes_mid_stance = s.tune_pushes_mid_stance;
    req.tune_push_moments = s.tune_push_moments;
    req.tune_noise_deg = s.tune_noise_deg;
    req.tune_noise_seeds = s.tune_noise_seeds.clone();
    req.tune_init_spread = s.tune_init_spread;
    req
}

/// A stage with no field set (what a `"tune": false` stage may differ from).
fn empty_stage() -> RecipeStage {
    RecipeStage {
        name: String::new(),
        about: String::new(),
        tune: true,
        seed: None,
        flight: None,
        tune_particles: None,
        tune_iterations: None,
        tune_weights: None,
        tune_window_s: None,
        tune_robust: false,
        tune_keep_shape: false,
        tune_pushes_n: None,
        tune_pushes_mid_stance: false,
        tune_push_moments: None,
        tune_noise_deg: None,
        tune_noise_seeds: None,
        tune_init_spread: None,
    }
}
