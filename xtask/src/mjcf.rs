//! `cargo xtask export-mjcf`: flags and file writing around `biped_dyn::mjcf` (docs/mujoco.md),
//! with the contact mapped from a walk ground of `biped_sim` (`--ground`, the free walk's
//! rubber sole by default). `reproduce` writes the default robot's MJCF and URDF here.

use std::path::{Path, PathBuf};

use anyhow::Result;
use biped_model::Robot;

use crate::cli::{self, bad};

/// Flags of `cargo xtask export-mjcf`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Robot description (JSON); default: the embedded default robot.
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// Ground the contact is mapped from: `rubber` (Shore-A 80 sole, the free walk's
    /// default) or `scone` (SCONE H0918M, E = 2e6 N/m², the report-era `walk`).
    #[arg(long, default_value = "rubber")]
    pub ground: String,
    /// Output MJCF file.
    #[arg(long)]
    pub out: PathBuf,
}

/// The MJCF text of `robot` on the named ground (`rubber` or `scone`).
fn mjcf_text(robot: &Robot, ground: &str) -> Result<String> {
    let g = biped_scenario::walk::ground_of(ground).map_err(|m| bad(format!("--ground {m}")))?;
    Ok(biped_dyn::mjcf(
        robot,
        &g.mjcf_ground(robot.contact.radius_m)?,
    )?)
}

fn load_robot(path: &Option<PathBuf>) -> Result<Robot> {
    match path {
        Some(p) => Robot::from_file(p).map_err(bad),
        None => Ok(Robot::default_robot()?),
    }
}

/// Runs `cargo xtask export-mjcf`.
pub fn run(args: &Args) -> Result<()> {
    let robot = load_robot(&args.robot)?;
    cli::write_text(&args.out, &mjcf_text(&robot, &args.ground)?)?;
    eprintln!("wrote {}", args.out.display());
    Ok(())
}

/// Writes `robot.xml` (MJCF, the default ground) and `robot.urdf` of the default robot into
/// `dir` (for `cargo xtask reproduce`).
pub fn write_default_models(dir: &Path) -> Result<()> {
    let robot = Robot::default_robot()?;
    cli::ensure_dir(dir)?;
    cli::write_text(&dir.join("robot.xml"), &mjcf_text(&robot, "rubber")?)?;
    cli::write_text(&dir.join("robot.urdf"), &biped_dyn::urdf(&robot))?;
    Ok(())
}
