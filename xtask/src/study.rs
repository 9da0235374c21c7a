//! `cargo xtask study …`: the studies behind the docs' tables, kept off the user's `walk`
//! (issue 24). `study pso-walk --seeds N [--request FILE]`: the swarm presets compared on
//! the free walk's tuning cost (docs/pso.md; `biped_scenario::walk::studies::pso_presets`),
//! warm-started from the request's parameters (default: the committed set). Settings come
//! from a walk request file, never from environment variables.

use std::path::PathBuf;

use anyhow::Result;
use biped_scenario::walk::{WalkRequest, build_walker, studies};
use serde_json::json;

use crate::cli::{self, bad};
use crate::walk_args::request_error;
use crate::walk_balanced::Bars;

/// Flags of `cargo xtask study`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The study.
    #[command(subcommand)]
    pub which: Which,
}

/// The studies.
#[derive(clap::Subcommand, Debug)]
pub enum Which {
    /// The swarm presets on the walking tuning cost (docs/pso.md).
    PsoWalk {
        /// Seeds 0..N per preset (1–100).
        #[arg(long)]
        seeds: u64,
        /// The walk (robot, parameters) as a request file (default: the committed set).
        #[arg(long)]
        request: Option<PathBuf>,
        /// Print JSON instead of the Markdown table.
        #[arg(long)]
        json: bool,
    },
}

/// Runs `cargo xtask study`.
pub fn run(args: &Args) -> Result<()> {
    match &args.which {
        Which::PsoWalk {
            seeds,
            request,
            json: as_json,
        } => {
            let req: WalkRequest = match request {
                Some(p) => cli::read_json(p, "--request ")?,
                None => WalkRequest::default(),
            };
            let file = request.as_deref();
            req.validate("request")
                .map_err(|e| request_error(e, file))?;
            let built =
                build_walker(&req, &mut Bars::default()).map_err(|e| request_error(e, file))?;
            let rows =
                studies::pso_presets(&built, *seeds, &mut Bars::default()).map_err(
                    |e| match e {
                        biped_scenario::ScenarioError::Spec { message, .. } => {
                            bad(format!("--seeds {message}"))
                        }
                        other => bad(other),
                    },
                )?;
            let mut md = String::from(
                "| preset | median best cost | quartiles (25 %, 75 %) | seeds |\n|---|---|---|---|\n",
            );
            for r in &rows {
                md.push_str(&format!(
                    "| `{}` | {:.4} | {:.4}, {:.4} | {} |\n",
                    r.preset, r.median, r.q25, r.q75, seeds
                ));
            }
            if *as_json {
                cli::print_json(
                    &json!({"budget": studies::PRESET_BUDGET, "rows": rows, "markdown": md}),
                )
            } else {
                print!("{md}");
                Ok(())
            }
        }
    }
}
