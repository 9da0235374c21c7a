//! The `reproduce` section of the example sweep (`fixtures/sweeps/legs.json`, thigh × shank
//! length, 5 × 5): the sweep through the same command as a user's, then its numbers beside
//! the report's (which sizes one robot).

use anyhow::{Context, Result};
use biped_scenario::sweep::{Row, Sweep};
use serde_json::Value;

use crate::cli::{self, bad};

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
    let rows = crate::sweep::read_log(&dir.join("results.jsonl"))?;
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
