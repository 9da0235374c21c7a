//! Many seeds of one setting (`pso-bench --seeds A..B`) and the docs table
//! (`pso-bench --table`): every preset × handler combination that matters, on Sphere,
//! Rosenbrock, Rastrigin and Ackley (10-D, 40 particles, 1000 iterations, seeds 0–19 by
//! default), median and quartiles of the final best cost, beside pyswarms 1.3.0's own
//! figures (`fixtures/pso/pyswarms_settings.json`, from `tools/pso_pyswarms_settings.py`).
//!
//! Quartiles use linear interpolation between order statistics (numpy's default,
//! `q(p) = s[⌊h⌋] + (h − ⌊h⌋)(s[⌊h⌋+1] − s[⌊h⌋])`, `h = p·(n − 1)`), as the pyswarms script.
//! Seeds run in parallel (rayon), each run evaluated sequentially with ask–tell: the result
//! is the same as `minimize` on any number of threads.

use std::ops::Range;

use anyhow::{Context, Result};
use biped_pso::{Swarm, TestFunction};
use rayon::prelude::*;
use serde_json::{Value, json};

use super::settings::{Setup, build, describe, settings_json};
use super::{Args, parse_flags};
use crate::cli;

/// Order statistics of final best costs over seeds.
#[derive(Debug, Clone)]
pub struct Summary {
    /// Final best costs, sorted.
    pub sorted: Vec<f64>,
    /// Median.
    pub median: f64,
    /// Lower quartile.
    pub q1: f64,
    /// Upper quartile.
    pub q3: f64,
    /// Mean.
    pub mean: f64,
}

/// Quantile `p` of sorted data, linear interpolation (numpy's default).
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = p * (sorted.len() - 1) as f64;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + frac * (sorted[hi] - sorted[lo])
}

/// Summary of `costs`.
pub fn summarize(costs: &[f64]) -> Summary {
    let mut sorted = costs.to_vec();
    sorted.sort_by(f64::total_cmp);
    Summary {
        median: quantile(&sorted, 0.5),
        q1: quantile(&sorted, 0.25),
        q3: quantile(&sorted, 0.75),
        mean: sorted.iter().sum::<f64>() / sorted.len().max(1) as f64,
        sorted,
    }
}

/// JSON of a summary.
pub fn summary_json(s: &Summary) -> Value {
    json!({
        "median": cli::num(s.median), "q1": cli::num(s.q1), "q3": cli::num(s.q3),
        "mean": cli::num(s.mean),
        "min": s.sorted.first().map_or(Value::Null, |&v| cli::num(v)),
        "max": s.sorted.last().map_or(Value::Null, |&v| cli::num(v)),
        "sorted_final_costs": s.sorted.iter().map(|&v| cli::num(v)).collect::<Vec<_>>(),
    })
}

/// Final best cost of one seed, evaluated sequentially.
pub fn final_cost(s: &Setup, seed: u64) -> Result<f64> {
    let f = s.function;
    let mut swarm = Swarm::new(s.bounds.clone(), s.config.clone().with_seed(seed))?;
    let mut costs = vec![0.0; s.config.particles];
    loop {
        for (c, x) in costs.iter_mut().zip(swarm.ask().iter()) {
            *c = f.eval(x);
        }
        if swarm.tell(&costs)?.is_some() {
            return Ok(swarm.best_cost());
        }
    }
}

/// Final best costs of `seeds` (in seed order), seeds in parallel.
pub fn final_costs(s: &Setup, seeds: Range<u64>) -> Result<Vec<f64>> {
    seeds
        .collect::<Vec<_>>()
        .par_iter()
        .map(|&seed| final_cost(s, seed))
        .collect()
}

/// `pso-bench --seeds A..B`: the summary of one setting.
pub fn run_seeds(args: &Args, seeds: Range<u64>) -> Result<()> {
    let setup = build(args)?;
    let costs = final_costs(&setup, seeds.clone())?;
    let s = summarize(&costs);
    if args.json {
        let mut v = summary_json(&s);
        v["settings"] = settings_json(&setup);
        v["seeds"] = json!([seeds.start, seeds.end]);
        v["best_costs_by_seed"] = json!(costs.iter().map(|&c| cli::num(c)).collect::<Vec<_>>());
        return cli::print_json(&v);
    }
    println!(
        "{} {}-D, variant {}, seeds {}..{}: {}",
        setup.function.name(),
        setup.dim,
        setup.variant,
        seeds.start,
        seeds.end,
        describe(&setup)
    );
    println!(
        "  final best cost: median {} [q1 {}, q3 {}], mean {}, min {}, max {}",
        fmt(s.median),
        fmt(s.q1),
        fmt(s.q3),
        fmt(s.mean),
        fmt(s.sorted[0]),
        fmt(s.sorted[s.sorted.len() - 1])
    );
    Ok(())
}

/// Compact number for tables.
pub fn fmt(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() < 1e-2 || v.abs() >= 1e4 {
        format!("{v:.1e}")
    } else {
        format!("{v:.3}")
    }
}

/// The four functions of issue 12, in table order.
pub const FUNCTIONS: [TestFunction; 4] = [
    TestFunction::Sphere,
    TestFunction::Rosenbrock,
    TestFunction::Rastrigin,
    TestFunction::Ackley,
];

/// Rows of the docs table: group, label, `pso-bench` flags (added to the common
/// `--dim 10 --particles 40 --iters 1000`).
pub const ROWS: &[(&str, &str, &str)] = &[
    (
        "differences",
        "constriction (ours: nearest, v0 = 0)",
        "--variant constriction",
    ),
    (
        "differences",
        "+ periodic boundary only",
        "--variant constriction --boundary periodic",
    ),
    (
        "differences",
        "+ v0 ~ U(0, 1) only",
        "--variant constriction --velocity-init absolute:0:1",
    ),
    ("differences", "pyswarms (both)", "--variant pyswarms"),
    (
        "boundary",
        "nearest",
        "--variant pyswarms --boundary nearest",
    ),
    (
        "boundary",
        "reflective, v unmodified (pyswarms)",
        "--variant pyswarms --boundary reflective --velocity-handler unmodified",
    ),
    (
        "boundary",
        "reflective, v <- -v",
        "--variant pyswarms --boundary reflective",
    ),
    ("boundary", "shrink", "--variant pyswarms --boundary shrink"),
    ("boundary", "random", "--variant pyswarms --boundary random"),
    (
        "boundary",
        "intermediate",
        "--variant pyswarms --boundary intermediate",
    ),
    (
        "velocity handler",
        "nearest + zero",
        "--variant pyswarms --boundary nearest --velocity-handler zero",
    ),
    (
        "velocity handler",
        "nearest + invert (z 0.5)",
        "--variant pyswarms --boundary nearest --velocity-handler invert",
    ),
    (
        "velocity handler",
        "nearest + adjust",
        "--variant pyswarms --boundary nearest --velocity-handler adjust",
    ),
    (
        "velocity handler",
        "periodic + zero",
        "--variant pyswarms --velocity-handler zero",
    ),
    ("topology", "ring:2", "--variant pyswarms --topology ring:2"),
    ("topology", "ring:4", "--variant pyswarms --topology ring:4"),
    (
        "topology",
        "von-neumann",
        "--variant pyswarms --topology von-neumann",
    ),
    (
        "topology",
        "random:3 (SPSO-2011)",
        "--variant pyswarms --topology random:3",
    ),
    (
        "inertia",
        "linear 0.9 -> 0.4",
        "--variant pyswarms --inertia linear:0.9:0.4",
    ),
    (
        "restart",
        "restart after 50",
        "--variant pyswarms --restart 50",
    ),
    (
        "restart",
        "restart after 100",
        "--variant pyswarms --restart 100",
    ),
    ("preset", "periodic-restart", "--variant periodic-restart"),
    (
        "preset",
        "periodic-restart, v0 ~ U(0, 1)",
        "--variant periodic-restart --velocity-init absolute:0:1",
    ),
    ("preset", "spso2011", "--variant spso2011"),
    (
        "preset",
        "spso2011 + random:3",
        "--variant spso2011 --topology random:3",
    ),
    ("preset", "shi-eberhart", "--variant shi-eberhart"),
    ("preset", "kennedy-eberhart", "--variant kennedy-eberhart"),
];

/// pyswarms' committed figures: `results[config][function]`.
pub fn pyswarms_fixture() -> Result<Value> {
    let path = cli::fixture("pso/pyswarms_settings.json");
    let text =
        biped_model::read_text(&path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not valid JSON", path.display()))
}

/// `(median, q1, q3)` of pyswarms configuration `config` on `function`.
pub fn pyswarms_stat(fx: &Value, config: &str, function: &str) -> Option<(f64, f64, f64)> {
    let r = &fx["results"][config][function];
    Some((r["median"].as_f64()?, r["q1"].as_f64()?, r["q3"].as_f64()?))
}

/// One row: the summaries on the four functions.
pub fn row(flags: &str, common: &str, seeds: Range<u64>) -> Result<(Vec<Summary>, Value)> {
    let mut sums = Vec::new();
    let mut settings = Value::Null;
    for f in FUNCTIONS {
        let args = parse_flags(&format!("--function {} {common} {flags}", f.name()))?;
        let setup = build(&args)?;
        if settings.is_null() {
            settings = settings_json(&setup);
        }
        sums.push(summarize(&final_costs(&setup, seeds.clone())?));
    }
    Ok((sums, settings))
}

/// `pso-bench --table`: prints the Markdown table (or JSON with `--json`).
pub fn run_table(args: &Args, seeds: Range<u64>) -> Result<()> {
    let common = format!(
        "--dim {} --particles {} --iters {}",
        args.dim.unwrap_or(10),
        args.particles.unwrap_or(40),
        args.iters.unwrap_or(1000)
    );
    let fx = pyswarms_fixture()?;
    let mut out_rows = Vec::new();
    let mut md = String::from(
        "| group | setting | flags | Sphere | Rosenbrock | Rastrigin | Ackley |\n|---|---|---|---|---|---|---|\n",
    );
    for (cfg, label) in [
        ("default", "pyswarms 1.3.0 defaults (periodic, v0 U(0,1))"),
        ("nearest", "pyswarms, bh nearest"),
        ("v0_zero", "pyswarms, v0 = 0"),
        ("nearest_v0_zero", "pyswarms, nearest and v0 = 0"),
    ] {
        let cells: Vec<String> = FUNCTIONS
            .iter()
            .map(|f| {
                pyswarms_stat(&fx, cfg, f.name()).map_or("—".into(), |(m, a, b)| {
                    format!("{} [{}, {}]", fmt(m), fmt(a), fmt(b))
                })
            })
            .collect();
        md.push_str(&format!(
            "| pyswarms | {label} | (python) | {} |\n",
            cells.join(" | ")
        ));
    }
    for (group, label, flags) in ROWS {
        let (sums, settings) = row(flags, &common, seeds.clone())?;
        let cells: Vec<String> = sums
            .iter()
            .map(|s| format!("{} [{}, {}]", fmt(s.median), fmt(s.q1), fmt(s.q3)))
            .collect();
        md.push_str(&format!(
            "| {group} | {label} | `{flags}` | {} |\n",
            cells.join(" | ")
        ));
        eprintln!("{label}: {}", cells.join(" | "));
        let per_fn: serde_json::Map<String, Value> = FUNCTIONS
            .iter()
            .zip(&sums)
            .map(|(f, s)| (f.name().to_string(), summary_json(s)))
            .collect();
        out_rows.push(json!({"group": group, "label": label, "flags": flags,
                             "settings": settings, "results": per_fn}));
    }
    if args.json {
        return cli::print_json(&json!({"common": common, "seeds": [seeds.start, seeds.end],
                                       "rows": out_rows}));
    }
    println!(
        "{common}, seeds {}..{}; median [q1, q3] of the final best cost\n",
        seeds.start, seeds.end
    );
    print!("{md}");
    Ok(())
}
