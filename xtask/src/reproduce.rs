//! `cargo xtask reproduce`: every scenario of the design report, in the report's order, into
//! one folder with `report.md` (report's number beside ours), `summary.json`, tables and
//! figures.

use std::path::PathBuf;

use anyhow::Result;

use crate::report::Report;

/// Flags of `cargo xtask reproduce`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long, default_value = "target/reproduce")]
    pub out: PathBuf,
    /// Smaller budgets (for a quick look and for tests); said in the report.
    #[arg(long)]
    pub quick: bool,
}

/// Runs all scenarios and writes the report.
pub fn run(args: &Args) -> Result<()> {
    let mut rep = Report::new(&args.out, args.quick)?;
    crate::fk::reproduce(&mut rep)?;
    crate::workspace::reproduce(&mut rep)?;
    crate::pso_bench::reproduce(&mut rep)?;
    crate::gait::reproduce(&mut rep)?;
    crate::dynamics::reproduce(&mut rep)?;
    crate::sizing::reproduce(&mut rep)?;
    crate::walk::reproduce(&mut rep)?;
    rep.write()?;
    eprintln!("report written to {}", args.out.join("report.md").display());
    Ok(())
}
