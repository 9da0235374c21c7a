//! Studies of a built free walk (issue 10): the robustness cases (±2° slopes, trunk mass
//! ±20 %, ground stiffness ×0.5 / ×2, 0.5° joint-angle noise), each walked by the same
//! controller (`Walker::on`), and the swarm presets compared on the walking tuning cost
//! (docs/pso.md). Typed rows; the CLI draws the Markdown.

use biped_pso::Variant;
use biped_sim::balance::{GroundChoice, Quiet, RunOptions, TuneConfig, run_balanced, tune};
use serde::Serialize;

use crate::error::ScenarioError;
use crate::walk::build::BuiltWalker;
use crate::walk::tune::with_trunk_mass;
use crate::walk::{Progress, ground_of};

/// One robustness case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustCase {
    /// Name in tables.
    pub name: &'static str,
    /// Trunk mass factor.
    pub trunk_mass: f64,
    /// Ground stiffness factor (1: the request's ground itself).
    pub stiffness: f64,
    /// Slope, degrees (+ uphill).
    pub slope_deg: f64,
    /// Joint-angle noise, degrees RMS.
    pub noise_deg: f64,
}

const fn case(name: &'static str, m: f64, k: f64, s: f64, n: f64) -> RobustCase {
    RobustCase {
        name,
        trunk_mass: m,
        stiffness: k,
        slope_deg: s,
        noise_deg: n,
    }
}

/// Issue 10's eight cases.
pub const ROBUSTNESS_CASES: [RobustCase; 8] = [
    case("nominal", 1.0, 1.0, 0.0, 0.0),
    case("slope +2° (uphill)", 1.0, 1.0, 2.0, 0.0),
    case("slope −2° (downhill)", 1.0, 1.0, -2.0, 0.0),
    case("trunk mass +20 %", 1.2, 1.0, 0.0, 0.0),
    case("trunk mass −20 %", 0.8, 1.0, 0.0, 0.0),
    case("ground stiffness ×0.5", 1.0, 0.5, 0.0, 0.0),
    case("ground stiffness ×2", 1.0, 2.0, 0.0, 0.0),
    case("joint-angle noise 0.5° RMS", 1.0, 1.0, 0.0, 0.5),
];

/// The result of one case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustRow {
    /// The case's name.
    pub case: &'static str,
    /// Fell.
    pub fell: bool,
    /// `walks`, `falls at … s (…)` or `stops at … s: …`.
    pub result: String,
    /// Mean speed after the settling time, m/s.
    pub mean_speed_mps: Option<f64>,
    /// Mean over the joints of the RMS tracking error, degrees.
    pub mean_rms_deg: f64,
    /// Largest share of steps a joint spent at its torque limit.
    pub max_at_limit_fraction: f64,
    /// Deepest sphere penetration, mm.
    pub max_penetration_mm: f64,
}

/// Walks every case for `seconds` with `ground` (the request's) and noise seed `seed`.
pub fn robustness(
    built: &BuiltWalker,
    ground: &str,
    seconds: f64,
    seed: u64,
) -> Result<Vec<RobustRow>, ScenarioError> {
    let k0 = built.walker.plant.contact.params.stiffness_n_per_m1_5;
    let base_ground = ground_of(ground).map_err(|m| ScenarioError::spec("request", "ground", m))?;
    let mut rows = Vec::new();
    for c in &ROBUSTNESS_CASES {
        let robot = with_trunk_mass(&built.robot, c.trunk_mass);
        let g = if c.stiffness == 1.0 {
            base_ground
        } else {
            GroundChoice::Stiffness(k0 * c.stiffness)
        };
        let w = built.walker.on(&robot, g, c.slope_deg.to_radians())?;
        let start = w.initial_state(0.2);
        let mut opts = RunOptions::plain(seconds);
        opts.noise_rad = c.noise_deg.to_radians();
        opts.seed = seed;
        let r = run_balanced(&w, &start, &opts, &mut Quiet);
        let m = &r.metrics;
        let rms = m.rms_error_rad().iter().sum::<f64>() / 6.0;
        let lim = m.at_limit_fraction().iter().cloned().fold(0.0, f64::max);
        let result = match (&r.fall, &r.diverged) {
            (Some((t, why)), _) => format!("falls at {t:.2} s ({})", why.describe()),
            (None, Some((t, why))) => format!("stops at {t:.2} s: {why}"),
            (None, None) => "walks".into(),
        };
        rows.push(RobustRow {
            case: c.name,
            fell: r.fall.is_some(),
            result,
            mean_speed_mps: m.speed_mps(r.settle_s),
            mean_rms_deg: rms.to_degrees(),
            max_at_limit_fraction: lim,
            max_penetration_mm: m.max_penetration_m * 1e3,
        });
    }
    Ok(rows)
}

/// One swarm preset's tuning costs over the seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PresetRow {
    /// Preset name.
    pub preset: &'static str,
    /// Median best cost.
    pub median: f64,
    /// First quartile.
    pub q25: f64,
    /// Third quartile.
    pub q75: f64,
    /// Every seed's best cost.
    pub costs: Vec<f64>,
}

/// The budget of [`pso_presets`], as tables state it.
pub const PRESET_BUDGET: &str = "10 particles x 6 iterations, 1.5 s windows, 2 snapshots + 2 pushes (+-200 N), warm start = committed parameters";

/// The swarm presets compared on the walking tuning cost: for each preset and seeds 0..n a
/// reduced tuning ([`PRESET_BUDGET`]) warm-started from the built walker's parameters;
/// quartiles by linear interpolation.
pub fn pso_presets(
    built: &BuiltWalker,
    n: u64,
    progress: &mut dyn Progress,
) -> Result<Vec<PresetRow>, ScenarioError> {
    if n == 0 || n > 100 {
        return Err(ScenarioError::spec(
            "study",
            "seeds",
            format!("{n}: expected 1 to 100 seeds"),
        ));
    }
    let variants = [
        Variant::Constriction,
        Variant::Pyswarms,
        Variant::PeriodicRestart,
        Variant::Spso2011,
        Variant::Report,
    ];
    progress.start("PSO study", variants.len() as u64 * n);
    let mut rows = Vec::new();
    let mut done = 0;
    for v in variants {
        let mut costs = Vec::new();
        for seed in 0..n {
            let mut cfg = TuneConfig::standard(seed);
            cfg.particles = 10;
            cfg.iterations = 6;
            cfg.window_s = 1.5;
            cfg.variant = v;
            cfg.start = built.walker.params;
            let out = tune(&built.walker, &cfg, |_, _| {})?;
            costs.push(out.cost);
            done += 1;
            progress.set(done, v.name());
        }
        let mut s = costs.clone();
        s.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let x = p * (s.len() - 1) as f64;
            let (i, f) = (x.floor() as usize, x - x.floor());
            s[i] * (1.0 - f) + s[(i + 1).min(s.len() - 1)] * f
        };
        rows.push(PresetRow {
            preset: v.name(),
            median: q(0.5),
            q25: q(0.25),
            q75: q(0.75),
            costs,
        });
    }
    progress.finish();
    Ok(rows)
}
