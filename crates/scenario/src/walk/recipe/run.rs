//! Replaying a recipe (module [`super`]): each stage through [`build_walker`] with `tune`,
//! its tuned file written with the recipe's stamp, the product compared with the file it
//! reproduces ([`tuned_differences`]: parameters bit for bit, every setting).

use std::path::{Path, PathBuf};

use biped_sim::balance::{BalanceParams, TunedFile, read_tuned};
use serde::Serialize;

use super::{LoadedRecipe, RecipeStamp, RecipeStart, beside, err, stage_request};
use crate::error::ScenarioError;
use crate::walk::Progress;
use crate::walk::build::{BuiltWalker, build_walker};

/// One stage's result.
#[derive(Debug, Clone)]
pub struct StageOutcome {
    /// Its name.
    pub name: String,
    /// The file it wrote.
    pub file: PathBuf,
    /// How the swarm ran (cost, budget, wall time).
    pub source: String,
}

/// A replayed recipe.
#[derive(Debug, Clone)]
pub struct RecipeOutcome {
    /// Each stage, in order.
    pub stages: Vec<StageOutcome>,
    /// The product (`DIR/<recipe name>.json`).
    pub product: PathBuf,
    /// With `reproduces`: the file compared and the fields that differ (empty: bit for bit).
    pub reproduces: Option<(PathBuf, Vec<String>)>,
}

/// The tuned file of a built (tuned) walker, with its recipe stamp.
pub fn tuned_file_of(built: &BuiltWalker, ground: &str, recipe: Option<RecipeStamp>) -> TunedFile {
    let w = &built.walker;
    TunedFile {
        robot: built.robot.name.clone(),
        ground: ground.to_string(),
        obtained: built.params_source.clone(),
        params: w.params,
        plan: w.plan().map(|_| "stride_plan.json".to_string()),
        planned_force_share: w.settings.planned_force_share,
        whole_body_qp: w.settings.whole_body_qp,
        shape_swing_fade: w.settings.shape_swing_fade,
        torque_limit_nm: Some(w.settings.torque_limit_nm),
        torque_rate_nm_per_ms: w.settings.torque_rate_nm_per_ms,
        step_timing: w.settings.step_timing,
        flight: w.settings.flight,
        recipe,
    }
}

fn write_json<T: Serialize>(path: &Path, v: &T) -> Result<(), ScenarioError> {
    let text = serde_json::to_string_pretty(v)
        .map_err(|e| err(path, "file", format!("cannot serialise: {e}")))?;
    std::fs::write(path, text + "\n").map_err(|e| err(path, "file", format!("cannot write: {e}")))
}

/// A file's torque limits, the report's ±100 N·m where it names none.
fn limits(f: &TunedFile) -> [f64; 6] {
    f.torque_limit_nm
        .unwrap_or([biped_sim::pd::DEFAULT_TORQUE_LIMIT_NM; 6])
}

/// The fields where two tuned files differ in what a walk reads (parameters bit for bit, the
/// settings), ignoring `obtained` and the stamp.
pub fn tuned_differences(a: &TunedFile, b: &TunedFile) -> Vec<String> {
    let mut d = Vec::new();
    let (pa, pb) = (a.params.to_array(), b.params.to_array());
    for (i, name) in biped_sim::balance::PARAM_NAMES.iter().enumerate() {
        if pa[i].to_bits() != pb[i].to_bits() {
            d.push(format!("params.{name}: {} vs {}", pa[i], pb[i]));
        }
    }
    let fields: [(&str, bool); 8] = [
        ("plan", a.plan == b.plan),
        (
            "planned_force_share",
            a.planned_force_share.to_bits() == b.planned_force_share.to_bits(),
        ),
        ("whole_body_qp", a.whole_body_qp == b.whole_body_qp),
        ("shape_swing_fade", a.shape_swing_fade == b.shape_swing_fade),
        // Absent means the report's ±100 N·m (`TunedFile::torque_limit_nm`).
        ("torque_limit_nm", limits(a) == limits(b)),
        (
            "torque_rate_nm_per_ms",
            a.torque_rate_nm_per_ms == b.torque_rate_nm_per_ms,
        ),
        ("step_timing", a.step_timing == b.step_timing),
        ("flight", a.flight == b.flight),
    ];
    for (name, same) in fields {
        if !same {
            d.push(name.to_string());
        }
    }
    d
}

/// Replays `l` into `dir` (created): the start file, each stage's file, the product; then the
/// comparison with `reproduces`. `commit` is stamped into every file.
pub fn run_recipe(
    l: &LoadedRecipe,
    dir: &Path,
    commit: &str,
    progress: &mut dyn Progress,
) -> Result<RecipeOutcome, ScenarioError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| err(dir, "out", format!("cannot create the folder: {e}")))?;
    let r = &l.recipe;
    let stamp = |stage: &str| RecipeStamp {
        recipe: r.name.clone(),
        fnv1a: l.fnv1a.clone(),
        stage: stage.to_string(),
        commit: commit.to_string(),
    };
    let ground = r.request.ground.clone().unwrap_or_else(|| "rubber".into());
    let mut from = match &r.start {
        RecipeStart::File(f) => beside(l, f),
        RecipeStart::Initial => {
            let start = dir.join("start.json");
            let file = TunedFile {
                robot: "any".into(),
                ground: ground.clone(),
                obtained: "the controller's hand-set initial parameters (BalanceParams::default)"
                    .into(),
                params: BalanceParams::default(),
                plan: None,
                planned_force_share: 0.0,
                whole_body_qp: None,
                shape_swing_fade: Default::default(),
                torque_limit_nm: None,
                torque_rate_nm_per_ms: None,
                step_timing: None,
                flight: None,
                recipe: Some(stamp("start")),
            };
            write_json(&start, &file)?;
            start
        }
    };
    let mut stages = Vec::new();
    for s in &r.stages {
        let req = stage_request(l, s, &from);
        let mut labelled = Labelled {
            inner: progress,
            stage: &s.name,
        };
        let built = build_walker(&req, &mut labelled)?;
        if let Some(plan) = built.walker.plan() {
            write_json(&dir.join("stride_plan.json"), &plan.to_file())?;
        }
        let file = dir.join(format!("stage_{}.json", s.name));
        let mut tuned = tuned_file_of(&built, &ground, Some(stamp(&s.name)));
        if !s.tune {
            // No parameter moved: they were obtained as the previous stage says.
            let prev = read_tuned(&from).map_err(|e| err(&from, "file", e.to_string()))?;
            tuned.obtained = format!(
                "{}; stage {} moved no parameter, it adds the unloaded-stance rule",
                prev.obtained, s.name
            );
        }
        write_json(&file, &tuned)?;
        stages.push(StageOutcome {
            name: s.name.clone(),
            file: file.clone(),
            source: built.params_source.clone(),
        });
        from = file;
    }
    let product = dir.join(format!("{}.json", r.name));
    let last = read_tuned(&from).map_err(|e| err(&from, "file", e.to_string()))?;
    write_json(&product, &last)?;
    let reproduces = match &r.reproduces {
        None => None,
        Some(rel) => {
            let target = beside(l, rel);
            let committed =
                read_tuned(&target).map_err(|e| err(&l.path, "reproduces", e.to_string()))?;
            Some((target, tuned_differences(&last, &committed)))
        }
    };
    Ok(RecipeOutcome {
        stages,
        product,
        reproduces,
    })
}

/// Progress with the stage's name in front.
struct Labelled<'a> {
    inner: &'a mut dyn Progress,
    stage: &'a str,
}

impl Progress for Labelled<'_> {
    fn start(&mut self, what: &str, total: u64) {
        self.inner
            .start(&format!("stage {}: {what}", self.stage), total);
    }
    fn set(&mut self, position: u64, message: &str) {
        self.inner.set(position, message);
    }
    fn finish(&mut self) {
        self.inner.finish();
    }
}
