//! `cargo xtask workspace`: the Monte Carlo workspace of report §2.3 (eq. 2.6, Fig. 2.3):
//! bounds, voxel volume, three plane projections and a 3-D view; and its `reproduce`
//! section beside the report's bounds (which Table 2.1 cannot give: erratum 13).

use std::path::{Path, PathBuf};

use anyhow::Result;
use biped_kin::{Chain, Workspace};
use biped_model::Robot;
use biped_scenario::WorkspaceRequest;
use biped_scenario::workspace::{WorkspaceSummary, workspace_of_chain};

use crate::cli::{self, bad};
use crate::plot::{self, Figure, Panel, Series};
use crate::report::Report;

/// Flags of `cargo xtask workspace`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// DH chain file (JSON). Default: the robot's leg chain.
    #[arg(long, conflicts_with = "robot")]
    pub chain: Option<PathBuf>,
    /// Robot description (JSON); its `leg_chain` is sampled. Default: the embedded robot.
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// Number of samples N.
    #[arg(long, default_value_t = 30000)]
    pub samples: usize,
    /// Seed of the random streams.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Voxel edge for the volume estimate, in the chain's unit (default: reach / 40).
    #[arg(long)]
    pub voxel: Option<f64>,
    /// Directory for the figures (of the first 100 000 samples) and workspace.json.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

fn chain_from(args: &Args) -> Result<Chain> {
    if let Some(p) = &args.chain {
        return crate::fk::load_chain(p);
    }
    let robot = match &args.robot {
        Some(p) => Robot::from_file(p).map_err(bad)?,
        None => Robot::default_robot()?,
    };
    Ok(Chain::new(&robot.leg_chain))
}

/// JSON of a workspace result (the library's typed summary, `biped_scenario::workspace`).
pub fn to_json(ws: &Workspace, chain: &Chain) -> serde_json::Value {
    serde_json::to_value(WorkspaceSummary::new(ws, chain)).unwrap_or_default()
}

/// Runs `cargo xtask workspace`.
pub fn run(args: &Args) -> Result<()> {
    let chain = chain_from(args)?;
    if args.samples == 0 {
        return Err(bad("--samples: must be at least 1"));
    }
    let req = WorkspaceRequest {
        samples: args.samples,
        seed: args.seed,
        voxel_m: args.voxel,
    };
    let ws = workspace_of_chain(&chain, &req, args.out.is_some()).map_err(bad)?;
    let j = to_json(&ws, &chain);
    if let Some(dir) = &args.out {
        cli::ensure_dir(dir)?;
        figures(&ws, &chain, dir, "workspace")?;
        cli::write_atomic(
            &dir.join("workspace.json"),
            (serde_json::to_string_pretty(&j)? + "\n").as_bytes(),
        )?;
    }
    if args.json {
        cli::print_json(&j)?;
    } else {
        let u = chain.unit.as_str();
        println!(
            "workspace of {} ({} samples, seed {}):",
            chain.name, ws.samples, ws.seed
        );
        for (k, n) in ["x", "y", "z"].iter().enumerate() {
            println!("  {n}: {:.4} … {:.4} {u}", ws.min[k], ws.max[k]);
        }
        println!(
            "  occupied volume: {:.6} {u}³ ({} voxels of {:.4} {u})",
            ws.volume, ws.occupied_voxels, ws.voxel
        );
    }
    Ok(())
}

/// Writes Fig. 2.3 (three projections + 3-D view) as `<stem>_planes` and `<stem>_3d`.
pub fn figures(ws: &Workspace, chain: &Chain, dir: &Path, stem: &str) -> Result<()> {
    let u = chain.unit.as_str();
    let proj = |a: usize, b: usize, title: &str| {
        let names = ["x", "y", "z"];
        Panel {
            title: title.into(),
            x_label: format!("{} ({u})", names[a]),
            y_label: format!("{} ({u})", names[b]),
            equal_axes: true,
            series: vec![Series::points(
                "",
                ws.points.iter().map(|p| (p[a], p[b])).collect(),
                0,
                1,
            )],
            ..Panel::default()
        }
    };
    Figure::grid(
        vec![
            proj(0, 1, "XY plane"),
            proj(0, 2, "XZ plane"),
            proj(1, 2, "YZ plane"),
        ],
        3,
    )
    .save(dir, &format!("{stem}_planes"))?;
    plot::save_cloud3d(
        &ws.points,
        &if ws.points.len() < ws.samples {
            format!(
                "Workspace of {} ({} samples, the first {} shown)",
                chain.name,
                ws.samples,
                ws.points.len()
            )
        } else {
            format!("Workspace of {} ({} samples)", chain.name, ws.samples)
        },
        [
            &format!("x ({u})"),
            &format!("y ({u})"),
            &format!("z ({u})"),
        ],
        dir,
        &format!("{stem}_3d"),
    )?;
    Ok(())
}

/// Adds the workspace of the default robot beside the report's bounds.
pub fn reproduce(rep: &mut Report) -> Result<()> {
    let n = rep.number("ws.samples")?.f64()? as usize;
    let robot = Robot::default_robot()?;
    let chain = Chain::new(&robot.leg_chain);
    let req = WorkspaceRequest {
        samples: n,
        seed: 1,
        voxel_m: Some(0.02),
    };
    let ws = workspace_of_chain(&chain, &req, true)?;
    figures(&ws, &chain, &rep.out, "workspace")?;
    let ids = [
        ("ws.x_min_mm", 0, true),
        ("ws.x_max_mm", 0, false),
        ("ws.y_min_mm", 1, true),
        ("ws.y_max_mm", 1, false),
        ("ws.z_min_mm", 2, true),
        ("ws.z_max_mm", 2, false),
    ];
    let mut rows = Vec::new();
    for (id, k, is_min) in ids {
        let ours_mm = 1000.0 * if is_min { ws.min[k] } else { ws.max[k] };
        rows.push((id, rep.cell(id), ours_mm));
    }
    let zsym = (ws.min[2] + ws.max[2]).abs() * 1000.0;
    let s = rep.section("Kinematics: Monte Carlo workspace (report §2.3, eq. 2.6, Fig. 2.3)");
    s.text(format!(
        "{n} uniform samples within Table 2.1's limits (seed 1, ChaCha8 streams, identical for \
         any thread count), end frame (ankle) of the default robot's left leg in frame {{0}}; \
         lengths d1 = −{:.4} m, d3 = {:.4} m, a5 = −{:.4} m. The report's bounds **cannot be \
         reproduced from its table**: with Table 2.1's limits the upper and lower z bounds are \
         equal in size whatever the lengths (ours differ by {zsym:.1} mm, sampling noise), while \
         the report's are 217.5 and 553 mm; no uniform scale and no fit of d1, d3, a5 comes \
         within 160 mm of them (erratum 13). Its run most likely used other limits; we do not \
         tune lengths to hit them.",
        robot.hip_half_width_m,
        robot.thigh_length_m(),
        robot.shank_length_m()
    ));
    for (id, cell, ours) in rows {
        s.row(
            id.trim_start_matches("ws."),
            cell,
            format!("{ours:.1} mm"),
            "default robot, corrected Table 2.1",
        );
    }
    s.row(
        "occupied volume",
        "not given",
        format!(
            "{:.4} m³ ({} voxels of 20 mm)",
            ws.volume, ws.occupied_voxels
        ),
        "voxel-occupancy estimate; grows with N and with finer voxels",
    );
    s.figure(
        "Workspace: XY, XZ and YZ projections (our Fig. 2.3)",
        "workspace_planes",
    );
    s.figure("Workspace: 3-D view", "workspace_3d");
    rep.summary("workspace", to_json(&ws, &chain));
    Ok(())
}
