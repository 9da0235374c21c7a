//! `cargo xtask fuzz --runs N [--seed S] [--time-limit-ms T]`: the fuzz harness of
//! `crates/fuzz` (issue 13) — N mutated inputs through every parser and library path
//! in-process (no panic, no hang, finite outputs, one-line errors), plus a sample of them
//! through the real command line as subprocesses of this binary (exit 0 with clean JSON or
//! exit 2 with one line, killed at the time limit). Findings are written to `--out`
//! (`<index>.<target>.input` + `findings.md`); the command exits 1 when there is any.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Result;
use biped_fuzz::{CliVerdict, Config, Seed, Target, input, report, run_campaign, run_cli, seeds};

use crate::cli::{self, bad};

/// Flags of `cargo xtask fuzz`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Number of in-process inputs.
    #[arg(long, default_value_t = 10_000)]
    pub runs: u64,
    /// Campaign seed (input i is a pure function of the seed and i).
    #[arg(long, default_value_t = 13)]
    pub seed: u64,
    /// First input index (reproduce input i with `--first i --runs 1`).
    #[arg(long, default_value_t = 0)]
    pub first: u64,
    /// Time limit per input, ms (in-process and per subprocess).
    #[arg(long, default_value_t = 5_000)]
    pub time_limit_ms: u64,
    /// Worker threads of the in-process campaign.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Inputs also run through the command line (default: one per 500 in-process inputs,
    /// at least 1 and at most 200).
    #[arg(long)]
    pub cli_runs: Option<u64>,
    /// Only seeds of this kind: robot, chain, storage, csv, loads, osim, sweep.
    #[arg(long)]
    pub only: Option<String>,
    /// Binary run for the command-line sample (default: this one).
    #[arg(long, hide = true)]
    pub cli_bin: Option<PathBuf>,
    /// Directory for the findings.
    #[arg(long, default_value = "target/fuzz")]
    pub out: PathBuf,
}

/// The file name extension and command line of a subprocess run of `seed`'s target on
/// `file`, or `None` where no command reads that kind of file (CSV) or the real recordings
/// the command needs beside it are absent.
fn command(seed: &Seed, file: &Path, out: &Path, alt: bool) -> Option<Vec<OsString>> {
    let planar = cli::shared_data().map(|d| d.join("subject01").join("planar"));
    let (ik, grf, xml) = match &planar {
        Some(p) => (
            Some(p.join("subject01_walk_IK.mot")),
            Some(p.join("subject01_walk_grf.mot")),
            Some(p.join("subject01_walk_grf.xml")),
        ),
        None => (None, None, None),
    };
    let f = file.as_os_str().to_owned();
    let o = out.as_os_str().to_owned();
    let v = |a: &[&str]| a.iter().map(OsString::from).collect::<Vec<_>>();
    let mut args = match seed.target {
        Target::Robot if alt => v(&["sizing", "--json", "--robot"]),
        Target::Robot => v(&["workspace", "--samples", "300", "--json", "--robot"]),
        Target::Chain if alt => v(&["workspace", "--samples", "300", "--json", "--chain"]),
        Target::Chain => v(&[
            "fk",
            "--q",
            "0.1,0.2,-0.3,0.1,-0.5,0.2,0.1",
            "--json",
            "--chain",
        ]),
        Target::Storage if seed.name.contains("grf") => {
            let mut a = v(&["gait", "--json", "--ik"]);
            a.push(ik?.into_os_string());
            a.push("--loads".into());
            a.push(xml?.into_os_string());
            a.push("--grf".into());
            a
        }
        Target::Storage => v(&["gait", "--json", "--ik"]),
        Target::ExternalLoads => {
            let mut a = v(&["gait", "--json", "--ik"]);
            a.push(ik?.into_os_string());
            a.push("--grf".into());
            a.push(grf?.into_os_string());
            a.push("--loads".into());
            a
        }
        Target::Osim => {
            let mut a = v(&["sizing", "--json", "--ik"]);
            a.push(ik?.into_os_string());
            a.push("--grf".into());
            a.push(grf?.into_os_string());
            a.push("--loads".into());
            a.push(xml?.into_os_string());
            a.push("--osim".into());
            a
        }
        Target::SweepSpec => v(&["sweep", "--list", "--spec"]),
        Target::Csv => return None,
    };
    args.push(f);
    if !matches!(seed.target, Target::Chain) || alt {
        args.push("--out".into());
        args.push(o);
    }
    Some(args)
}

fn extension(t: Target) -> &'static str {
    match t {
        Target::Robot | Target::Chain | Target::SweepSpec => "json",
        Target::Storage => "mot",
        Target::Csv => "csv",
        Target::ExternalLoads => "xml",
        Target::Osim => "osim",
    }
}

/// Runs `cargo xtask fuzz`.
pub fn run(args: &Args) -> Result<()> {
    if args.runs == 0 || args.time_limit_ms == 0 || args.threads == 0 {
        return Err(bad(
            "--runs, --time-limit-ms and --threads must be at least 1",
        ));
    }
    let (mut seeds, ctx, notes) = seeds(&cli::root()).map_err(bad)?;
    if let Some(only) = &args.only {
        let t = match only.as_str() {
            "robot" => Target::Robot,
            "chain" => Target::Chain,
            "storage" => Target::Storage,
            "csv" => Target::Csv,
            "loads" => Target::ExternalLoads,
            "osim" => Target::Osim,
            "sweep" => Target::SweepSpec,
            _ => {
                return Err(bad(format!(
                    "--only {only:?}: expected robot, chain, storage, csv, loads, osim or sweep"
                )));
            }
        };
        seeds.retain(|s| s.target == t);
        if seeds.is_empty() {
            return Err(bad(format!(
                "--only {only}: no seed of that kind (../shared/data absent?)"
            )));
        }
    }
    for n in &notes {
        println!("note: {n}");
    }
    let limit = Duration::from_millis(args.time_limit_ms);
    let cfg = Config {
        runs: args.runs,
        seed: args.seed,
        first: args.first,
        time_limit: limit,
        threads: args.threads,
    };
    let summary = run_campaign(&seeds, &ctx, &cfg).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut text = report(&summary);
    cli::ensure_dir(&args.out)?;
    for f in &summary.findings {
        let name = format!("{}.{:?}.input", f.index, f.target).to_lowercase();
        cli::write_atomic(&args.out.join(name), &f.input)?;
    }

    // The command line on a sample of the same inputs.
    let cli_runs = args
        .cli_runs
        .unwrap_or_else(|| (args.runs / 500).clamp(1, 200));
    let exe = match &args.cli_bin {
        Some(b) => b.clone(),
        None => std::env::current_exe()?,
    };
    let work = args.out.join("cli");
    cli::ensure_dir(&work)?;
    let (mut ok, mut rejected, mut skipped) = (0u64, 0u64, 0u64);
    let mut cli_findings = Vec::new();
    let step = (args.runs / cli_runs.max(1)).max(1);
    for k in 0..cli_runs {
        let index = args.first + k * step;
        let (s, bytes) = input(&seeds, args.seed, index);
        let seed = &seeds[s];
        let file = work.join(format!("input.{}", extension(seed.target)));
        cli::write_atomic(&file, &bytes)?;
        let Some(cmd) = command(seed, &file, &work.join("out"), index % 2 == 1) else {
            skipped += 1;
            continue;
        };
        match run_cli(&exe, &cmd, limit) {
            Ok(CliVerdict::Accepted) => ok += 1,
            Ok(CliVerdict::Rejected(_)) => rejected += 1,
            Err(p) => {
                let name = format!("cli-{index}.{:?}.input", seed.target).to_lowercase();
                cli::write_atomic(&args.out.join(&name), &bytes)?;
                cli_findings.push(format!(
                    "- cli input {index} ({name}): {}: {}",
                    p.kind, p.detail
                ));
            }
        }
    }
    text.push_str(&format!(
        "\ncommand line: {} runs, {ok} exit 0, {rejected} exit 2 with one line, {skipped} \
         skipped (no command reads that file kind, or ../shared/data absent), {} findings\n",
        cli_runs,
        cli_findings.len()
    ));
    for f in &cli_findings {
        text.push_str(f);
        text.push('\n');
    }
    cli::write_atomic(&args.out.join("findings.md"), text.as_bytes())?;
    print!("{text}");
    let n = summary.findings.len() + cli_findings.len();
    if n > 0 {
        anyhow::bail!(
            "{n} findings; inputs in {} (reproduce: --seed {} --first INDEX --runs 1)",
            args.out.display(),
            args.seed
        );
    }
    Ok(())
}
