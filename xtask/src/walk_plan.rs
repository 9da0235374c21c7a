//! The files of a planned stride (`walk --plan-stride --out DIR`, `reproduce`): the periodic
//! stride closest to the scaled human that the robot's dynamics allow (`biped_sim::stride`,
//! planned by `biped_scenario::walk::plan_for`), written as `stride_plan.json` (the plan), `stride_plan_summary.json`
//! (how far from the human, how consistent), `stride_plan.sto` (the nine coordinates,
//! angles in degrees, the planned sphere forces, joint torques and trunk residuals) and
//! `stride_plan.{svg,png}` (angles against the human band, torques, forces) in `--out`.

use std::path::Path;

use anyhow::Result;
use biped_gait::{Table, WriteOptions, write_storage};
use biped_sim::balance::Walker;
use biped_sim::stride::{PlanFile, PlanSummary, StridePlan};

use crate::cli::{self, bad};

/// Reads a plan file.
pub fn read_plan(path: &Path) -> Result<StridePlan> {
    let f: PlanFile = cli::read_json(path, "--plan ")?;
    StridePlan::from_file(&f).map_err(|e| bad(format!("--plan {}: {e}", path.display())))
}

/// Writes `stride_plan.json`, `stride_plan_summary.json`, `stride_plan.sto` and the figure.
pub fn write_plan_files(
    plan: &StridePlan,
    summary: Option<&PlanSummary>,
    walker: &Walker,
    dir: &Path,
) -> Result<()> {
    cli::ensure_dir(dir)?;
    let q_net = plan.net_forces(&walker.plant.model, &walker.plant.contact);
    cli::write_text(
        &dir.join("stride_plan.json"),
        &serde_json::to_string_pretty(&plan.to_file())?,
    )?;
    if let Some(summary) = summary {
        cli::write_text(
            &dir.join("stride_plan_summary.json"),
            &serde_json::to_string_pretty(summary)?,
        )?;
    }
    write_storage(
        &plan_table(plan, &q_net)?,
        &dir.join("stride_plan.sto"),
        &WriteOptions::default(),
    )?;
    let limit = walker
        .settings
        .torque_limit_nm
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    plan_figure(plan, &q_net, limit, dir)
}

/// The plan at its nodes as a Storage table (SI; angles marked so that the writer puts
/// them in degrees, as the walk's series).
pub fn plan_table(plan: &StridePlan, q_net: &[[f64; 9]]) -> Result<Table> {
    use biped_gait::ColumnKind;
    let names = [
        "x_UB", "y_UB", "q_UB", "q_rh", "q_rk", "q_ra", "q_lh", "q_lk", "q_la",
    ];
    let spheres = ["r_heel", "r_toe", "l_heel", "l_toe"];
    let m = plan.node_count();
    let time: Vec<f64> = (0..m)
        .map(|i| plan.period_s * i as f64 / m as f64)
        .collect();
    let states: Vec<_> = time.iter().map(|t| plan.state(*t).0).collect();
    let mut table = Table::new("stride_plan", time)?;
    for (c, name) in names.iter().enumerate() {
        let kind = if c < 2 {
            ColumnKind::Translation
        } else {
            ColumnKind::Angle
        };
        table.push_kind(name, kind, states.iter().map(|q| q[c]).collect())?;
    }
    for (s, name) in spheres.iter().enumerate() {
        for (k, what) in ["fn_N", "ft_N"].iter().enumerate() {
            let v = (0..m).map(|i| plan.forces_at(i)[2 * s + k]).collect();
            table.push_kind(&format!("{name}_{what}"), ColumnKind::Other, v)?;
        }
    }
    for (j, name) in biped_sim::JOINT_NAMES.iter().enumerate() {
        let v = q_net.iter().map(|q| q[3 + j]).collect();
        table.push_kind(&format!("tau_{name}_Nm"), ColumnKind::Other, v)?;
    }
    for (a, name) in ["residual_x_N", "residual_y_N", "residual_pitch_Nm"]
        .iter()
        .enumerate()
    {
        let v = q_net.iter().map(|q| q[a]).collect();
        table.push_kind(name, ColumnKind::Other, v)?;
    }
    table
        .header
        .push(("stride_time_s".into(), format!("{}", plan.period_s)));
    Ok(table)
}

/// `stride_plan.{svg,png}`: the plan's six joint angles over the gait cycle against the
/// human mean ± SD band, its joint torques `q_net` (rows 3…8) against ±`limit_nm`, and its
/// sphere forces.
pub fn plan_figure(plan: &StridePlan, q_net: &[[f64; 9]], limit_nm: f64, dir: &Path) -> Result<()> {
    use crate::plot::{Figure, Panel, Series};
    use biped_gait::{MEAN_STRIDE_STO, ReadOptions, parse_storage};
    let human = parse_storage(MEAN_STRIDE_STO, "mean_stride.sto", &ReadOptions::default())?;
    let m = plan.node_count();
    let mut panels = Vec::new();
    for j in 0..6 {
        let name = crate::walk_balanced_figures::HUMAN[j];
        let mean = human.column(name)?;
        let sd = human.column(&format!("{name}_sd"))?;
        let x = human.time.clone();
        let band = x
            .iter()
            .zip(mean.iter().zip(sd))
            .map(|(t, (mu, s))| (*t, (mu - s).to_degrees(), (mu + s).to_degrees()))
            .collect();
        // The left leg's cycle starts at its own heel strike (phase φ_L of the stride).
        let offset = if j < 3 { 0.0 } else { plan.left_phase };
        let planned = (0..=100)
            .map(|k| {
                let t = plan.period_s * (k as f64 / 100.0 + offset);
                (k as f64, plan.joints(t).0[j].to_degrees())
            })
            .collect();
        panels.push(Panel {
            title: format!("planned stride: {}", biped_sim::JOINT_NAMES[j]),
            x_label: "gait cycle (%)".into(),
            y_label: format!("{} (deg)", biped_sim::JOINT_NAMES[j]),
            series: vec![
                Series::dashed(
                    "human mean ± SD (scaled reference)",
                    x.iter()
                        .zip(mean)
                        .map(|(t, v)| (*t, v.to_degrees()))
                        .collect(),
                    1,
                )
                .with_band(band),
                Series::line("planned (consistent) stride", planned, 0),
            ],
            ..Panel::default()
        });
    }
    let pct = |i: usize| 100.0 * i as f64 / m as f64;
    let mut torque = Vec::new();
    for (j, name) in biped_sim::JOINT_NAMES.iter().enumerate() {
        torque.push(Series::line(
            *name,
            (0..m).map(|i| (pct(i), q_net[i][3 + j])).collect(),
            j,
        ));
    }
    let lim = limit_nm;
    torque.push(Series::dashed("+limit", vec![(0.0, lim), (100.0, lim)], 7));
    torque.push(Series::dashed(
        "−limit",
        vec![(0.0, -lim), (100.0, -lim)],
        7,
    ));
    panels.push(Panel {
        title: "planned stride: joint torques".into(),
        x_label: "stride (%, right heel strike = 0)".into(),
        y_label: "torque (N·m)".into(),
        series: torque,
        ..Panel::default()
    });
    let spheres = ["right heel", "right toe", "left heel", "left toe"];
    let forces = spheres
        .iter()
        .enumerate()
        .map(|(s, name)| {
            Series::line(
                format!("{name} normal"),
                (0..m).map(|i| (pct(i), plan.forces_at(i)[2 * s])).collect(),
                s,
            )
        })
        .collect();
    panels.push(Panel {
        title: "planned stride: sphere normal forces".into(),
        x_label: "stride (%, right heel strike = 0)".into(),
        y_label: "force (N)".into(),
        series: forces,
        ..Panel::default()
    });
    Figure::grid(panels, 3).save(dir, "stride_plan")?;
    Ok(())
}
