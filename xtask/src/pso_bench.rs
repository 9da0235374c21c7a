//! `cargo xtask pso-bench`: the particle swarm of report §4.1 (eq. 4.2–4.3) on a
//! benchmark function. One run, printed or as JSON `{"settings", "best_cost", "best_x",
//! "evaluations", "restarts", "boundary_hits", "history"}`; many seeds (`--seeds A..B`:
//! median and quartiles); or the docs table (`--table`, module `table`). Settings: preset
//! (`--variant`), topology, boundary and velocity rules, inertia schedule, restart
//! (module `settings`). Its `reproduce` section lives in module `section`, the pyswarms
//! comparison in `pyswarms_cmp`.

mod pyswarms_cmp;
mod section;
mod settings;
mod table;

use anyhow::Result;
use biped_pso::{Outcome, minimize};
use clap::Parser;
use serde_json::{Value, json};

use crate::cli::{self, bad};

pub use section::reproduce;

/// Flags of `cargo xtask pso-bench`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// Test function: sphere, rosenbrock, rastrigin, ackley, himmelblau, styblinski-tang.
    #[arg(long, default_value = "sphere")]
    pub function: String,
    /// Dimension (default 12, the report's D; 2 for himmelblau).
    #[arg(long)]
    pub dim: Option<usize>,
    /// Swarm size (default: the variant's, 100 for `report`, 40 otherwise).
    #[arg(long)]
    pub particles: Option<usize>,
    /// Iteration budget (default: the variant's, 50 for `report`, 1000 otherwise).
    #[arg(long)]
    pub iters: Option<usize>,
    /// Seed of the ChaCha8 stream.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Preset: report, kennedy-eberhart, shi-eberhart, constriction, spso2011, pyswarms, periodic-restart.
    #[arg(long, default_value = "constriction")]
    pub variant: String,
    /// Search interval LO,HI in every dimension (default: the function's usual box).
    #[arg(long, allow_hyphen_values = true)]
    pub bounds: Option<String>,
    /// Position update: `printed` (eq. 4.3, x <- x + v_old) or `standard` (x <- x + v_new).
    /// Default: the variant's (printed for `report`).
    #[arg(long)]
    pub update: Option<String>,
    /// Neighbourhood: star, ring[:K] (K = 2), von-neumann, random[:K] (SPSO-2011, K = 3).
    /// Default: the variant's (star).
    #[arg(long)]
    pub topology: Option<String>,
    /// Boundary rule: nearest (clip), reflective, periodic, shrink, random, intermediate,
    /// clip-reset-velocity. Default: the variant's.
    #[arg(long)]
    pub boundary: Option<String>,
    /// Velocity rule for coordinates that left the box: unmodified, zero, invert[:Z], adjust.
    /// Default: the boundary rule's own.
    #[arg(long)]
    pub velocity_handler: Option<String>,
    /// Initial velocities: zero, uniform:F, towards-bounds, absolute:LO:HI. Default: the
    /// variant's.
    #[arg(long)]
    pub velocity_init: Option<String>,
    /// Inertia: linear:START:END (Shi-Eberhart 1998, e.g. linear:0.9:0.4) or a constant W.
    #[arg(long)]
    pub inertia: Option<String>,
    /// Re-seed the worst half of the swarm after N iterations without improvement
    /// (N:FRACTION for another share).
    #[arg(long)]
    pub restart: Option<String>,
    /// Run many seeds, A..B (half-open), and print median and quartiles of the final cost.
    #[arg(long)]
    pub seeds: Option<String>,
    /// Print the docs table (every combination on the four functions; seeds 0..20 unless
    /// --seeds; 10-D, 40 particles, 1000 iterations unless --dim, --particles, --iters).
    #[arg(long)]
    pub table: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// The flags alone, for parsing a flag string (`table` rows, tests of the settings).
#[derive(Parser, Debug)]
#[command(name = "pso-bench")]
struct Standalone {
    #[command(flatten)]
    args: Args,
}

/// Parses a `pso-bench` flag string such as `"--variant pyswarms --topology ring:2"`.
pub fn parse_flags(flags: &str) -> Result<Args> {
    Standalone::try_parse_from(std::iter::once("pso-bench").chain(flags.split_whitespace()))
        .map(|s| s.args)
        .map_err(|e| {
            bad(format!(
                "pso-bench flags {flags:?}: {}",
                e.to_string().lines().next().unwrap_or("")
            ))
        })
}

/// Runs `cargo xtask pso-bench`.
pub fn run(args: &Args) -> Result<()> {
    let seeds = args
        .seeds
        .as_deref()
        .map(settings::parse_seeds)
        .transpose()?;
    if args.table {
        return table::run_table(args, seeds.unwrap_or(0..20));
    }
    if let Some(seeds) = seeds {
        return table::run_seeds(args, seeds);
    }
    let setup = settings::build(args)?;
    let (f, dim) = (setup.function, setup.dim);
    let update = setup.config.update;
    let out = minimize(|x| f.eval(x), setup.bounds.clone(), setup.config.clone()).map_err(bad)?;
    if args.json {
        let mut v = to_json(&out);
        v["settings"] = settings::settings_json(&setup);
        return cli::print_json(&v);
    }
    let opt = f.optimum(dim).map_err(bad)?;
    println!(
        "{} {dim}-D, variant {} ({})",
        f.name(),
        setup.variant.name(),
        setup.variant.source()
    );
    println!("  update form: {}", update.describe());
    println!("  settings: {}", settings::describe(&setup));
    println!(
        "  best cost {:.6e} (known optimum {:.6e}) after {} iterations, {} evaluations ({})",
        out.best_cost, opt.cost, out.iterations, out.evaluations, out.stop_reason
    );
    println!("  best x: {:?}", out.best_x);
    println!(
        "  non-finite costs: {}, coordinates confined at the bounds: {}, restarts: {}",
        out.nonfinite_costs, out.boundary_hits, out.restarts
    );
    Ok(())
}

/// `{"best_cost", "best_x", "evaluations", "history"}` (history: one object per iteration).
fn to_json(out: &Outcome) -> Value {
    let history: Vec<Value> = out
        .history
        .records
        .iter()
        .map(|r| {
            json!({
                "iteration": r.iteration,
                "best_cost": cli::num(r.best_cost),
                "mean_cost": cli::num(r.mean_cost),
            })
        })
        .collect();
    json!({
        "best_cost": cli::num(out.best_cost),
        "best_x": out.best_x.iter().map(|&x| cli::num(x)).collect::<Vec<_>>(),
        "evaluations": out.evaluations,
        "restarts": out.restarts,
        "boundary_hits": out.boundary_hits,
        "history": history,
    })
}
