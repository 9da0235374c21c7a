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
            "sweep {}: {} of {in_shard} variants of shard {}/{} done ({n_new} in {wall:.1} s); continue with --resume",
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
        "  {n_new} variants run in {wall:.1} s on {} threads ({:.1} variants/s)",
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
fn read_log(path: &Path, repair: bool) -> Result<Vec<Row>> {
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

/// The `reproduce` section: the committed example sweep (`fixtures/sweeps/legs.json`,
/// thigh × shank length, 5 × 5) through the same command, into `sweep/`.
pub fn reproduce(rep: &mut crate::report::Report) -> Result<()> {
    let dir = rep.out.join("sweep");
    if dir.exists() {
        std::fs::remove_dir_all(&dir).with_context(|| format!("cannot clear {}", dir.display()))?;
    }
    let spec = cli::fixture("sweeps/legs.json");
    let args = Args {
        cmd: None,
        spec: Some(spec.clone()),
        out: Some(dir.clone()),
        shard: None,
        resume: false,
        max_variants: None,
        list: false,
    };
    run(&args)?;
    let sw = Sweep::load(&spec).map_err(bad)?;
    let rows = read_log(&dir.join("results.jsonl"), false)?;
    let f = |r: &Row, c: &str| biped_scenario::sweep::table::value_f64(r, c).unwrap_or(f64::NAN);
    let base = rows.iter().min_by(|a, b| {
        let d = |r: &Row| {
            (f(r, "thigh_length_m") - sw.robot.thigh_length_m()).abs()
                + (f(r, "shank_length_m") - sw.robot.shank_length_m()).abs()
        };
        d(a).total_cmp(&d(b))
    });
    let range = |c: &str| {
        let v: Vec<f64> = rows
            .iter()
            .map(|r| f(r, c))
            .filter(|x| x.is_finite())
            .collect();
        (
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let motors: std::collections::BTreeSet<String> = rows
        .iter()
        .filter_map(|r| {
            r.metrics
                .get("sizing.motor")
                .and_then(Value::as_str)
                .map(str::to_string)
        })
        .collect();
    let sens: Value = serde_json::from_str(&biped_model::read_text(dir.join("sensitivity.json"))?)?;
    let src = |m: &str| -> String {
        sens["metrics"]
            .as_array()
            .and_then(|a| a.iter().find(|s| s["metric"] == m))
            .map_or("—".into(), |s| {
                format!(
                    "thigh {:+.2}, shank {:+.2} (R² {:.2})",
                    s["src"][0].as_f64().unwrap_or(f64::NAN),
                    s["src"][1].as_f64().unwrap_or(f64::NAN),
                    s["r2"].as_f64().unwrap_or(f64::NAN)
                )
            })
    };
    let s = rep.section("Design sweep: thigh × shank length (issue 13; not in the report)");
    s.text(format!(
        "`cargo xtask sweep --spec fixtures/sweeps/legs.json`: {} variants, thigh and shank each −20 … +20 % of the default robot's, masses fixed, COM and inertias following the length (docs/sweeps.md); per variant the workspace of the leg (30 000 samples, 20 mm voxels) and the sizing of the embedded gait. The report sizes one robot; this is what changes when the legs change. Tables: `sweep/table.md`, `sweep/results.csv`, `sweep/sensitivity.md`.",
        rows.len()
    ));
    let (lo, hi) = range("sizing.peak_max_nm");
    let (vlo, vhi) = range("workspace.volume_m3");
    if let Some(b) = base {
        s.row(
            "variant nearest the default robot",
            "—",
            format!(
                "{} (peak {:.1} N·m, volume {:.4} m³)",
                b.id,
                f(b, "sizing.peak_max_nm"),
                f(b, "workspace.volume_m3")
            ),
            "same numbers as the sizing and workspace sections up to the 20 mm voxels",
        );
    }
    s.row(
        "largest joint torque over the grid",
        "—",
        format!("{lo:.1} … {hi:.1} N·m"),
        "always the ankle; grows with either length",
    );
    s.row(
        "workspace volume over the grid",
        "—",
        format!("{vlo:.4} … {vhi:.4} m³"),
        "voxel occupancy",
    );
    s.row(
        "motors chosen",
        "—",
        motors.into_iter().collect::<Vec<_>>().join("; "),
        "one type for all joints, report's rule",
    );
    s.row(
        "sensitivity of the peak ankle torque",
        "—",
        src("sizing.peak_ankle_r_nm"),
        "standardised regression coefficients",
    );
    s.row(
        "sensitivity of the peak hip torque",
        "—",
        src("sizing.peak_hip_r_nm"),
        "",
    );
    s.row(
        "sensitivity of the peak knee torque",
        "—",
        src("sizing.peak_knee_r_nm"),
        "",
    );
    s.figure("Sweep: peak ankle torque against leg length, coloured by workspace volume; the Pareto front (longest leg for the least ankle torque)", "sweep/pareto");
    let summary: Value = serde_json::from_str(&biped_model::read_text(dir.join("summary.json"))?)?;
    rep.summary("sweep", summary);
    Ok(())
}
