//! `cargo xtask sweep`: a design sweep over robot variants (issue 13) — flags, files and
//! progress around `biped_scenario::sweep`. Each finished variant is appended to
//! `DIR/results.jsonl` as one line in one write, synced to disk, so a killed or pre-empted
//! run loses at most the variants it was on, and `--resume` redoes only those (a torn last
//! line is cut off). When the shard is complete, the sorted tables and figures are written
//! (`sweep_out.rs`); `sweep merge` writes the same files from several shard directories.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{Context, Result};
use biped_scenario::sweep::{
    Row, Shard, Sweep, evaluate, manifest, merge_rows, parse_lines, row_line, through_text,
    variants,
};
use rayon::prelude::*;
use serde_json::{Value, json};

use crate::cli::{self, bad};

/// Flags of `cargo xtask sweep`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    /// `merge`: join shard directories into one table.
    #[command(subcommand)]
    pub cmd: Option<SweepCmd>,
    /// The sweep spec (JSON; docs/sweeps.md, example fixtures/sweeps/legs.json).
    #[arg(long, required = true)]
    pub spec: Option<PathBuf>,
    /// Output directory (results.jsonl, results.csv, table.md, sensitivity.*, pareto.*).
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Run shard I of N only (0-based: variant i belongs to shard i mod N).
    #[arg(long)]
    pub shard: Option<String>,
    /// Continue a run in --out: skip the variants already in results.jsonl.
    #[arg(long)]
    pub resume: bool,
    /// Evaluate at most this many variants in this run, then stop (a time-boxed batch slot;
    /// continue with --resume).
    #[arg(long)]
    pub max_variants: Option<usize>,
    /// Print the variants (index and parameters) as JSON lines and exit.
    #[arg(long)]
    pub list: bool,
}

/// Subcommands of `sweep`.
#[derive(clap::Subcommand, Debug)]
pub enum SweepCmd {
    /// Join shard directories into one table, byte-identical to an unsharded run.
    Merge(MergeArgs),
}

/// Flags of `cargo xtask sweep merge`.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// Output directory of the merged table.
    #[arg(long)]
    pub out: PathBuf,
    /// The shard directories (each with sweep.json and results.jsonl).
    #[arg(required = true, num_args = 1..)]
    pub shards: Vec<PathBuf>,
}

/// Runs `cargo xtask sweep`.
pub fn run(args: &Args) -> Result<()> {
    if let Some(SweepCmd::Merge(m)) = &args.cmd {
        return merge(m);
    }
    let (Some(spec), Some(out)) = (&args.spec, &args.out) else {
        return Err(bad(
            "sweep needs --spec FILE and --out DIR (or `sweep merge --out DIR SHARD_DIR…`)",
        ));
    };
    let sw = Sweep::load(spec).map_err(bad)?;
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(bad)?,
        None => Shard::ALL,
    };
    let all = variants(&sw);
    if args.list {
        let mut o = std::io::stdout().lock();
        for v in all.iter().filter(|v| shard.holds(v.index)) {
            let params: serde_json::Map<String, Value> = sw
                .params
                .iter()
                .zip(&v.values)
                .map(|(p, x)| (p.column.clone(), x.clone()))
                .collect();
            if writeln!(o, "{}", json!({"index": v.index, "params": params})).is_err() {
                break; // closed pipe
            }
        }
        return Ok(());
    }
    cli::ensure_dir(out)?;
    let man = manifest(&sw, shard, all.len());
    let man_path = out.join("sweep.json");
    let log = out.join("results.jsonl");
    let mut done: Vec<Row> = Vec::new();
    if man_path.exists() || log.exists() {
        if !args.resume {
            return Err(bad(format!(
                "{} already holds a sweep; pass --resume to continue it, or choose another --out",
                out.display()
            )));
        }
        let old = read_manifest(&man_path)?;
        if old.get("hash") != man.get("hash") || old.get("shard") != man.get("shard") {
            return Err(bad(format!(
                "--resume: {} belongs to another spec or shard (hash {}, shard {}); this is hash {}, shard {}",
                out.display(),
                old["hash"],
                old["shard"],
                man["hash"],
                man["shard"]
            )));
        }
        done = read_log(&log, true)?;
    }
    cli::write_json(&man_path, &man)?;
    let done_idx: std::collections::HashSet<usize> = done.iter().map(|r| r.index).collect();
    let mut todo: Vec<_> = all
        .iter()
        .filter(|v| shard.holds(v.index) && !done_idx.contains(&v.index))
        .collect();
    let in_shard = all.iter().filter(|v| shard.holds(v.index)).count();
    if let Some(m) = args.max_variants {
        todo.truncate(m);
    }
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log)
        .with_context(|| format!("cannot open {}", log.display()))?;
    let file = Mutex::new((file, Instant::now()));
    let bar = cli::progress(todo.len() as u64, "sweep");
    let t0 = Instant::now();
    let fresh: Vec<Row> = todo
        .par_iter()
        .map(|v| -> Result<Row> {
            let row = evaluate(&sw, v);
            let line = row_line(&row);
            {
                // One write of the whole line: a killed process leaves the line complete in
                // the file or absent (a torn line can only come from a machine crash, and
                // reading drops it). The disk sync, which only a machine crash needs, runs
                // at most once a second (it costs ≈ 4 ms, as much as a variant).
                let mut g = file
                    .lock()
                    .map_err(|_| anyhow::anyhow!("results file lock poisoned"))?;
                let (f, last_sync) = &mut *g;
                f.write_all(line.as_bytes())
                    .with_context(|| format!("cannot append to {}", log.display()))?;
                if last_sync.elapsed().as_secs_f64() >= 1.0 {
                    f.sync_data()
                        .with_context(|| format!("cannot sync {}", log.display()))?;
                    *last_sync = Instant::now();
                }
            }
            bar.inc(1);
            through_text(&row).map_err(anyhow::Error::from)
        })
        .collect::<Result<_>>()?;
    bar.finish_and_clear();
    if let Ok(g) = file.lock() {
        g.0.sync_data()
            .with_context(|| format!("cannot sync {}", log.display()))?;
    }
    let wall = t0.elapsed().as_secs_f64();
    let n_new = fresh.len();
    done.extend(fresh);
    let timing = json!({"variants_run": n_new, "wall_s": wall, "variants_per_s": if wall > 0.0 { n_new as f64 / wall } else { 0.0 }, "threads": rayon::current_num_threads()});
    cli::write_json(&out.join("run.json"), &timing)?;
    if done.len() < in_shard {
        println!(
            "sweep {}: {} of {in_shard} variants of shard {}/{} done ({n_new} in {wall:.2} s); continue with --resume",
            sw.spec.name,
            done.len(),
            shard.index,
            shard.count
        );
        return Ok(());
    }
    done.sort_by_key(|r| r.index);
    let s = crate::sweep_out::finish(&sw, &done, out)?;
    println!("{s}");
    println!(
        "  {n_new} variants run in {wall:.2} s on {} threads ({:.0} variants/s)",
        rayon::current_num_threads(),
        if wall > 0.0 { n_new as f64 / wall } else { 0.0 }
    );
    Ok(())
}

fn read_manifest(path: &Path) -> Result<Value> {
    let text = biped_model::read_text(path)
        .map_err(|e| bad(format!("{}: cannot read: {e}", path.display())))?;
    serde_json::from_str(&text)
        .map_err(|e| bad(format!("{}: not a sweep manifest: {e}", path.display())))
}

/// The complete rows of a results log; with `repair`, a torn last line is cut off the file.
pub(crate) fn read_log(path: &Path, repair: bool) -> Result<Vec<Row>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = biped_model::read_text(path)
        .map_err(|e| bad(format!("{}: cannot read: {e}", path.display())))?;
    let (rows, good) = parse_lines(&text, &path.display().to_string()).map_err(bad)?;
    if repair && good < text.len() {
        let f = std::fs::OpenOptions::new().write(true).open(path)?;
        f.set_len(good as u64)?;
        f.sync_all()?;
    }
    Ok(rows)
}

fn merge(m: &MergeArgs) -> Result<()> {
    let mut sweep: Option<(Sweep, Value)> = None;
    let mut parts = Vec::new();
    let mut seen_shards = std::collections::BTreeSet::new();
    for dir in &m.shards {
        let mp = dir.join("sweep.json");
        let man = read_manifest(&mp)?;
        if let Some((_, first)) = &sweep {
            if first.get("hash") != man.get("hash") {
                return Err(bad(format!(
                    "{}: hash {} differs from the first shard's {}: another spec, robot or catalogue",
                    mp.display(),
                    man["hash"],
                    first["hash"]
                )));
            }
            if first["shard"]["count"] != man["shard"]["count"] {
                return Err(bad(format!(
                    "{}: shard count {} differs from the first shard's {}",
                    mp.display(),
                    man["shard"]["count"],
                    first["shard"]["count"]
                )));
            }
        } else {
            let sw = Sweep::from_manifest(&man, &mp.display().to_string()).map_err(bad)?;
            sweep = Some((sw, man.clone()));
        }
        if !seen_shards.insert(man["shard"]["index"].as_u64()) {
            return Err(bad(format!(
                "{}: shard {} is given twice",
                dir.display(),
                man["shard"]["index"]
            )));
        }
        parts.push((
            dir.join("results.jsonl").display().to_string(),
            read_log(&dir.join("results.jsonl"), false)?,
        ));
    }
    let Some((sw, first)) = sweep else {
        return Err(bad("merge needs at least one shard directory"));
    };
    let total = first["variants"].as_u64().unwrap_or(0) as usize;
    let rows = merge_rows(total, parts).map_err(bad)?;
    cli::ensure_dir(&m.out)?;
    cli::write_json(&m.out.join("sweep.json"), &manifest(&sw, Shard::ALL, total))?;
    let s = crate::sweep_out::finish(&sw, &rows, &m.out)?;
    println!("{s}");
    println!("  merged {} shard directories", m.shards.len());
    Ok(())
}
