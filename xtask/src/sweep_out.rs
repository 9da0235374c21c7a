//! The files of a finished sweep (or merge), all from the rows sorted by index so that a
//! sharded run gives byte-identical files: `results.jsonl`, `results.csv`, `table.md` (sorted
//! by the objective), `sensitivity.{md,csv,json}` (standardised regression coefficients),
//! `pareto.{svg,png,json}` and `summary.json`. Timing lives apart, in `run.json`. And the
//! `reproduce` section of the example sweep.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use biped_scenario::sweep::table::{columns, objective, value_f64};
use biped_scenario::sweep::{
    Row, Sweep, csv_text, jsonl_text, pareto_front, sensitivity, sorted_by_objective,
};
use serde_json::{Value, json};

use crate::cli::{self, bad};
use crate::plot::{Figure, Panel, Series};

/// Largest number of rows shown in table.md (results.csv has them all).
const MD_ROWS: usize = 100;

fn fmt(v: Option<&Value>) -> String {
    match v {
        None | Some(Value::Null) => "—".into(),
        Some(Value::String(s)) => s.replace('|', "\\|"),
        Some(Value::Number(n)) => n
            .as_f64()
            .map_or_else(|| n.to_string(), |x| format!("{x:.4}")),
        Some(x) => x.to_string(),
    }
}

/// Writes every output file; returns a one-paragraph summary for the terminal.
pub fn finish(sw: &Sweep, rows: &[Row], dir: &Path) -> Result<String> {
    cli::write_text(&dir.join("results.jsonl"), &jsonl_text(rows))?;
    cli::write_text(&dir.join("results.csv"), &csv_text(sw, rows))?;
    let (pcols, mcols) = columns(sw);
    let (obj, maximise) = objective(sw);
    let sorted = sorted_by_objective(sw, rows);
    let ok = rows.iter().filter(|r| r.status == "ok").count();
    // table.md
    let mut md = format!(
        "# Sweep `{}`: {} variants, {ok} ok, {} failed\n\nSorted by `{obj}` ({}). Spec hash {}. All rows and columns: `results.csv`.\n\n",
        sw.spec.name,
        rows.len(),
        rows.len() - ok,
        if maximise {
            "largest first"
        } else {
            "smallest first"
        },
        sw.hash
    );
    let shown: Vec<String> = std::iter::once(obj.clone())
        .chain(
            mcols
                .iter()
                .filter(|c| key_metric(c) && **c != obj)
                .cloned(),
        )
        .collect();
    let _ = write!(md, "| rank | id |");
    for c in pcols.iter().chain(&shown) {
        let _ = write!(md, " {c} |");
    }
    let _ = writeln!(md, " status |");
    let _ = writeln!(md, "|{}", "---|".repeat(pcols.len() + shown.len() + 3));
    for (k, r) in sorted.iter().take(MD_ROWS).enumerate() {
        let _ = write!(md, "| {} | {} |", k + 1, r.id);
        for c in &pcols {
            let _ = write!(md, " {} |", fmt(r.params.get(c)));
        }
        for c in &shown {
            let _ = write!(md, " {} |", fmt(r.metrics.get(c).or(r.params.get(c))));
        }
        let status = match &r.error {
            Some(e) => format!("failed: {}", e.replace('|', "\\|")),
            None => "ok".into(),
        };
        let _ = writeln!(md, " {status} |");
    }
    if rows.len() > MD_ROWS {
        let _ = writeln!(md, "\n({} more rows in results.csv)", rows.len() - MD_ROWS);
    }
    cli::write_text(&dir.join("table.md"), &md)?;
    // sensitivity
    let numeric: Vec<String> = mcols
        .iter()
        .filter(|c| {
            rows.iter()
                .any(|r| r.metrics.get(*c).is_some_and(Value::is_number))
        })
        .cloned()
        .collect();
    let sens = sensitivity(rows, &pcols, &numeric);
    let mut smd = String::from(
        "# Sensitivity: standardised regression coefficients\n\nSRC_k = b_k σ_k / σ_y of the least-squares fit y = b_0 + Σ b_k x_k over the successful variants (Saltelli et al. 2008, §1.2.5). With R² near 1, SRC² is the share of y's variance due to the parameter; with a low R² the response is not linear and the SRCs only rank. — : parameter constant or not numeric.\n\n| metric |",
    );
    let mut scsv = String::from("metric");
    for c in &pcols {
        let _ = write!(smd, " {c} |");
        let _ = write!(scsv, ",{c}");
    }
    let _ = writeln!(smd, " R² | n |\n|{}", "---|".repeat(pcols.len() + 3));
    scsv.push_str(",r2,n\n");
    for s in &sens {
        let _ = write!(smd, "| {} |", s.metric);
        let _ = write!(scsv, "{}", s.metric);
        for x in &s.src {
            let _ = write!(smd, " {} |", x.map_or("—".into(), |v| format!("{v:+.3}")));
            let _ = write!(scsv, ",{}", x.map_or(String::new(), |v| v.to_string()));
        }
        let _ = writeln!(smd, " {:.3} | {} |", s.r2, s.n);
        let _ = writeln!(scsv, ",{},{}", s.r2, s.n);
    }
    cli::write_text(&dir.join("sensitivity.md"), &smd)?;
    cli::write_text(&dir.join("sensitivity.csv"), &scsv)?;
    cli::write_json(
        &dir.join("sensitivity.json"),
        &json!({"parameters": pcols, "metrics": sens}),
    )?;
    // Pareto
    let (px, py, pc, xg, yg) = match &sw.spec.pareto {
        Some(p) => (
            p.x.clone(),
            p.y.clone(),
            p.colour.clone(),
            p.x_goal == "max",
            p.y_goal == "max",
        ),
        None => (pcols[0].clone(), obj.clone(), None, false, maximise),
    };
    let front = pareto_front(rows, &px, &py, xg, yg);
    let front_ids: Vec<&str> = front.iter().map(|&i| rows[i].id.as_str()).collect();
    cli::write_json(
        &dir.join("pareto.json"),
        &json!({"x": px, "y": py, "x_goal": if xg {"max"} else {"min"}, "y_goal": if yg {"max"} else {"min"}, "colour": pc,
                "front": front.iter().map(|&i| json!({"id": rows[i].id, "x": value_f64(&rows[i], &px), "y": value_f64(&rows[i], &py)})).collect::<Vec<_>>()}),
    )?;
    pareto_figure(rows, &front, &px, &py, pc.as_deref(), &sw.spec.name, dir)?;
    let best = sorted.first().filter(|r| r.status == "ok");
    let summary = json!({
        "name": sw.spec.name, "hash": sw.hash, "variants": rows.len(), "ok": ok, "failed": rows.len() - ok,
        "objective": {"metric": obj, "goal": if maximise {"max"} else {"min"}, "best": best.map(|r| json!({"id": r.id, "value": value_f64(r, &obj), "params": r.params}))},
        "pareto_front": front_ids,
    });
    cli::write_json(&dir.join("summary.json"), &summary)?;
    Ok(format!(
        "sweep {}: {} variants ({ok} ok, {} failed); best {obj} = {} ({}); Pareto front of {px} / {py}: {} variants; files in {}",
        sw.spec.name,
        rows.len(),
        rows.len() - ok,
        best.map_or("—".into(), |r| fmt(r
            .metrics
            .get(&obj)
            .or(r.params.get(&obj)))),
        best.map_or("—", |r| r.id.as_str()),
        front.len(),
        dir.display()
    ))
}

/// The metrics table.md shows beside the objective.
fn key_metric(c: &str) -> bool {
    matches!(
        c,
        "robot.leg_length_m"
            | "workspace.volume_m3"
            | "sizing.peak_max_nm"
            | "sizing.motor"
            | "sizing.motor_covered"
            | "walk.completed"
            | "walk.mean_speed_mps"
            | "walk.cost_of_transport"
    ) || c.starts_with("sizing.peak_hip_r") && c.ends_with("_nm")
        || c == "sizing.peak_knee_r_nm"
        || c == "sizing.peak_ankle_r_nm"
}

/// Colour classes of the points: booleans and names by value, numbers by quartile.
fn classes(rows: &[Row], col: Option<&str>) -> Vec<(String, Vec<usize>)> {
    let ok: Vec<usize> = (0..rows.len())
        .filter(|&i| rows[i].status == "ok")
        .collect();
    let Some(col) = col else {
        return vec![("variants".into(), ok)];
    };
    let get = |i: usize| {
        rows[i]
            .metrics
            .get(col)
            .or(rows[i].params.get(col))
            .cloned()
            .unwrap_or(Value::Null)
    };
    let nums: Vec<f64> = ok.iter().filter_map(|&i| get(i).as_f64()).collect();
    if nums.len() == ok.len() && !nums.is_empty() {
        let mut s = nums.clone();
        s.sort_by(f64::total_cmp);
        let q = |f: f64| s[((s.len() - 1) as f64 * f).round() as usize];
        let edges = [q(0.0), q(0.25), q(0.5), q(0.75), q(1.0)];
        let mut out: Vec<(String, Vec<usize>)> = (0..4)
            .map(|k| {
                (
                    format!("{col} {:.4}…{:.4}", edges[k], edges[k + 1]),
                    Vec::new(),
                )
            })
            .collect();
        for &i in &ok {
            let x = get(i).as_f64().unwrap_or(edges[0]);
            let k = (1..4).filter(|&k| x > edges[k]).count();
            out[k].1.push(i);
        }
        out.retain(|c| !c.1.is_empty());
        return out;
    }
    let mut out: Vec<(String, Vec<usize>)> = Vec::new();
    for &i in &ok {
        let label = format!("{col} = {}", fmt(Some(&get(i))));
        match out.iter_mut().find(|c| c.0 == label) {
            Some(c) => c.1.push(i),
            None => out.push((label, vec![i])),
        }
    }
    out.truncate(8);
    out
}

fn pareto_figure(
    rows: &[Row],
    front: &[usize],
    x: &str,
    y: &str,
    colour: Option<&str>,
    name: &str,
    dir: &Path,
) -> Result<()> {
    let pt = |i: usize| Some((value_f64(&rows[i], x)?, value_f64(&rows[i], y)?));
    // The front first (underneath), then the variants as points on top.
    let mut series = vec![Series::dashed(
        "Pareto front",
        front.iter().filter_map(|&i| pt(i)).collect(),
        8,
    )];
    series.extend(
        classes(rows, colour)
            .into_iter()
            .enumerate()
            .map(|(k, (label, idx))| {
                Series::points(label, idx.into_iter().filter_map(pt).collect(), k, 4)
            }),
    );
    Figure::grid(
        vec![Panel {
            title: format!("Sweep {name}: {y} against {x}"),
            x_label: x.into(),
            y_label: y.into(),
            series,
            ..Panel::default()
        }],
        1,
    )
    .save(dir, "pareto")?;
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
    let args = crate::sweep::Args {
        cmd: None,
        spec: Some(spec.clone()),
        out: Some(dir.clone()),
        shard: None,
        resume: false,
        max_variants: None,
        list: false,
    };
    crate::sweep::run(&args)?;
    let sw = Sweep::load(&spec).map_err(bad)?;
    let rows = crate::sweep::read_log(&dir.join("results.jsonl"), false)?;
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
        {
            let ankle = rows
                .iter()
                .filter(|r| {
                    let m = f(r, "sizing.peak_max_nm");
                    m == f(r, "sizing.peak_ankle_r_nm") || m == f(r, "sizing.peak_ankle_l_nm")
                })
                .count();
            format!("at the ankle in {ankle} of {} variants", rows.len())
        },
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
