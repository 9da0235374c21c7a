//! `cargo xtask walk --tune --recipe FILE --out DIR` (issue 22's regenerable tuning): replays
//! a recipe (`biped_scenario::walk::recipe`) stage by stage into DIR, with a progress bar per
//! stage on a terminal; prints each stage's cost and wall time and, when the recipe names
//! the file it reproduces, whether the product equals it bit for bit (exit 1 if not).

use std::path::Path;

use anyhow::{Result, bail};
use biped_scenario::walk::recipe::{read_recipe, run_recipe};
use serde_json::json;

use crate::cli::{self, bad};
use crate::walk::Args;
use crate::walk_args::request_error;
use crate::walk_balanced::Bars;

/// The commit of the checkout the command runs in (`unknown` outside one), `+dirty` when the
/// work tree has changes.
fn commit() -> String {
    let git = |a: &[&str]| {
        std::process::Command::new("git")
            .args(a)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match git(&["rev-parse", "HEAD"]) {
        Some(h) if !h.is_empty() => {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty { format!("{h}+dirty") } else { h }
        }
        _ => "unknown".into(),
    }
}

/// Runs the recipe of `--recipe` (module header).
pub fn run(args: &Args, recipe: &Path) -> Result<()> {
    let flags: Vec<String> = args
        .walk_flags_given()
        .into_iter()
        .filter(|f| f != "--tune")
        .collect();
    if let Some(f) = flags.first() {
        return Err(bad(format!(
            "--recipe {}: the recipe holds the whole tuning; {f} cannot be given beside it \
             (only --tune, --out and --json)",
            recipe.display()
        )));
    }
    if !args.tune {
        return Err(bad(format!(
            "--recipe {}: replaying a recipe tunes: give --tune with it",
            recipe.display()
        )));
    }
    let Some(dir) = &args.out else {
        return Err(bad(format!(
            "--recipe {}: needs --out DIR, the folder its stages' files are written to",
            recipe.display()
        )));
    };
    let loaded = read_recipe(recipe).map_err(|e| request_error(e, Some(recipe)))?;
    let out = run_recipe(&loaded, dir, &commit(), &mut Bars::default())
        .map_err(|e| request_error(e, Some(recipe)))?;
    let stages: Vec<_> = out
        .stages
        .iter()
        .map(|s| json!({"stage": s.name, "file": s.file, "swarm": s.source}))
        .collect();
    let same = out.reproduces.as_ref().map(|(_, d)| d.is_empty());
    let v = json!({
        "recipe": loaded.path, "fnv1a": loaded.fnv1a, "stages": stages, "product": out.product,
        "reproduces": out.reproduces.as_ref().map(|(p, _)| p),
        "bit_for_bit": same,
        "differences": out.reproduces.as_ref().map(|(_, d)| d),
    });
    cli::write_json(&dir.join("recipe_run.json"), &v)?;
    if args.json {
        cli::print_json(&v)?;
    } else {
        for s in &out.stages {
            println!("stage {}: {}", s.name, s.source);
        }
        println!("product: {}", out.product.display());
        if let Some((p, d)) = &out.reproduces {
            if d.is_empty() {
                println!("equals {} bit for bit", p.display());
            } else {
                println!("differs from {}: {}", p.display(), d.join("; "));
            }
        }
    }
    if same == Some(false) {
        bail!("the recipe's product differs from the file it reproduces");
    }
    Ok(())
}
