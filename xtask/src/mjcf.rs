//! `cargo xtask export-mjcf`: the planar robot as a MuJoCo MJCF model (docs/mujoco.md) —
//! the trunk on a planar slide-x / slide-z / hinge base whose values are q[0..3] of report
//! eq. 3.1, the six leg hinges (values q[3..9], signs as ours) with the leg chain's limits,
//! the four heel/toe contact spheres, a floor, six `motor` actuators with `ctrlrange` ± the
//! controller's torque limit (the robot file's `torque_limits_nm`, else the report's
//! 100 N·m motor, §1.3), and contact
//! parameters mapped from our Hunt–Crossley ground (eq. 3.28–3.29).
//!
//! Contact mapping (docs/mujoco.md). With an elliptic cone, MuJoCo's normal force of one
//! contact at depth r and approach speed v is f = (k·r + b·v)/R, with `solref = (τ, ζ)`:
//! k = d/(dmax²·τ²·ζ²), b = 2/(dmax·τ), d = dmax beyond the `solimp` width, and
//! R = (1 − d)/d · A, where A is MuJoCo's `body_invweight0` of the foot: trace of the foot
//! COM's translational J·D⁻¹·Jᵀ over 3 at q = 0 (the planar model has no out-of-plane
//! term), computed here with our own D and J. We match, for a sphere carrying the standing
//! load F* = M·g/4, the Hunt–Crossley static depth δ* = (F*/k_HC)^(2/3) (so k/R = F*/δ*)
//! and its damping linearised there, ∂F/∂δ̇ = 1.5·c·F* (so b/R = 1.5·c·F*):
//! τ = 4/(3·(1 − dmax)·A·c·F*), ζ = √(δ*/((1 − dmax)·F*·A))/τ. Friction: MuJoCo's Coulomb
//! coefficient = our dynamic μd (its cone has no Stribeck peak nor viscous term).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Result;
use biped_contact::{ContactParams, static_penetration};
use biped_dyn::{Body, Data, Model, NQ};
use biped_model::Robot;

use crate::cli::{self, bad};

/// Flags of `cargo xtask export-mjcf`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Robot description (JSON); default: the embedded default robot.
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// Output MJCF file.
    #[arg(long)]
    pub out: PathBuf,
}

/// MuJoCo's `solimp` dmin, dmax and width (m): d reaches dmax after 0.1 mm of penetration,
/// well below the standing penetration, so the contact is a plain spring–damper there.
pub const SOLIMP: [f64; 3] = [0.9, 0.95, 1e-4];

/// The MuJoCo contact parameters mapped from Hunt–Crossley (see the module header).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MujocoContact {
    /// solref time constant τ, s.
    pub timeconst_s: f64,
    /// solref damping ratio ζ.
    pub dampratio: f64,
    /// Standing penetration per sphere that both models share, m.
    pub standing_depth_m: f64,
    /// Load per sphere it was matched at, N.
    pub load_n: f64,
    /// Coulomb friction coefficient.
    pub friction: f64,
}

/// MuJoCo's `body_invweight0` of a foot: trace(J D⁻¹ Jᵀ)/3 of its COM at q = 0, 1/kg.
pub fn foot_invweight0(robot: &Robot) -> Result<f64> {
    let model = Model::new(robot)?;
    let mut data = Data::new(&model);
    let q = [0.0; NQ];
    biped_dyn::compute_terms(&model, &mut data, &q, &q);
    let p = biped_dyn::point_position(&model, &data, Body::RightFoot, model.com_local_m[3]);
    let mut jac = [[0.0; NQ]; 2];
    biped_dyn::point_jacobian(&data, Body::RightFoot, p, &mut jac);
    let mut trace = 0.0;
    for row in &jac {
        // D⁻¹ Jᵀ by the forward dynamics with Q = Jᵀ + C q̇ + G (q̇ = 0).
        let mut qg = *row;
        for (i, q) in qg.iter_mut().enumerate() {
            *q += data.cqd[i] + data.g[i];
        }
        let x = biped_dyn::solve_accelerations(&model, &mut data, &qg)?;
        trace += row.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>();
    }
    Ok(trace / 3.0)
}

/// Maps our ground to MuJoCo's soft contact for `robot` (module header).
pub fn mujoco_contact(robot: &Robot, p: &ContactParams) -> Result<MujocoContact> {
    let load_n = robot.total_mass_kg * robot.gravity_mps2 / 4.0;
    let depth = static_penetration(p, load_n);
    let a = foot_invweight0(robot)?;
    let dmax = SOLIMP[1];
    let c = p.dissipation_s_per_m.max(1e-6);
    let timeconst_s = 4.0 / (3.0 * (1.0 - dmax) * a * c * load_n);
    let dampratio = (depth / ((1.0 - dmax) * load_n * a)).sqrt() / timeconst_s;
    Ok(MujocoContact {
        timeconst_s,
        dampratio,
        standing_depth_m: depth,
        load_n,
        friction: p.mu_dynamic,
    })
}

/// Joint limits (min, max) of the planar hip, knee and ankle from the leg chain's
/// `hip_flexion`, `knee` and `ankle_flexion` (same signs as our planar angles), or ±π.
fn planar_limits(robot: &Robot) -> [(f64, f64); 3] {
    let find = |name: &str| {
        robot
            .leg_chain
            .joints
            .iter()
            .find(|j| j.name == name)
            .map(|j| (j.min_rad, j.max_rad))
            .unwrap_or((-std::f64::consts::PI, std::f64::consts::PI))
    };
    [find("hip_flexion"), find("knee"), find("ankle_flexion")]
}

/// `<inertial>` of a segment: COM planar (x, y) → MuJoCo (x, 0, y); the 3-D tensor where the
/// robot file gives one (`inertia_3d_kgm2`, ours x forward, y up, z right → MuJoCo (x, −z, y),
/// the left leg mirroring the products, with I_yy the planar inertia — as the URDF export),
/// otherwise the sagittal inertia on all three axes.
fn inertial(out: &mut String, ind: &str, seg: &biped_model::Segment, left: bool) {
    let [cx, cy] = seg.com_m;
    let i = seg.inertia_kgm2;
    let inertia = match seg.inertia_3d_kgm2 {
        Some([xx, yy, _zz, xy, xz, yz]) => {
            let m = if left { -1.0 } else { 1.0 };
            format!("fullinertia=\"{xx} {i} {yy} {} {xy} {}\"", -m * xz, -m * yz)
        }
        None => format!("diaginertia=\"{i} {i} {i}\""),
    };
    let _ = writeln!(
        out,
        "{ind}<inertial pos=\"{cx} 0 {cy}\" mass=\"{}\" {inertia}/>",
        seg.mass_kg
    );
}

/// The MJCF text of the planar robot.
pub fn mjcf(robot: &Robot) -> Result<String> {
    let s = &robot.segments;
    let (lt, ls, w) = (
        robot.thigh_length_m(),
        robot.shank_length_m(),
        robot.hip_half_width_m,
    );
    let c = &robot.contact;
    let params = ContactParams::scone_h0918m();
    let mc = mujoco_contact(robot, &params)?;
    let taus = biped_sim::balance::BalanceSettings::for_robot(robot).torque_limit_nm;
    let lim = planar_limits(robot);
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<!-- Planar 9-DOF model of {} exported by `cargo xtask export-mjcf` (docs/mujoco.md).\n     \
         qpos = q = (x_UB, y_UB, q_UB, q_rh, q_rk, q_ra, q_lh, q_lk, q_la), report eq. 3.1; planar y = MuJoCo z.\n     \
         Contact mapped from Hunt-Crossley k = {:.6e} N/m^1.5, c = {} s/m (SCONE H0918M): standing depth {:.4} mm per sphere at {:.2} N. -->",
        robot.name,
        params.stiffness_n_per_m1_5,
        params.dissipation_s_per_m,
        mc.standing_depth_m * 1e3,
        mc.load_n
    );
    let _ = writeln!(o, "<mujoco model=\"{}\">", robot.name);
    let _ = writeln!(
        o,
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>"
    );
    let _ = writeln!(
        o,
        "  <option timestep=\"1e-4\" gravity=\"0 0 {}\" integrator=\"Euler\" cone=\"elliptic\"/>",
        -robot.gravity_mps2
    );
    let _ = writeln!(o, "  <default>");
    let _ = writeln!(
        o,
        "    <joint armature=\"0\" damping=\"0\" frictionloss=\"0\" limited=\"false\"/>"
    );
    let _ = writeln!(
        o,
        "    <geom contype=\"0\" conaffinity=\"0\" condim=\"3\" solref=\"{} {}\" solimp=\"{} {} {} 0.5 2\" friction=\"{} 0 0\"/>",
        mc.timeconst_s, mc.dampratio, SOLIMP[0], SOLIMP[1], SOLIMP[2], mc.friction
    );
    let _ = writeln!(o, "  </default>");
    let _ = writeln!(o, "  <worldbody>");
    let _ = writeln!(
        o,
        "    <geom name=\"floor\" type=\"plane\" size=\"50 5 0.1\" conaffinity=\"1\" rgba=\"0.8 0.8 0.8 1\"/>"
    );
    let _ = writeln!(o, "    <body name=\"trunk\" pos=\"0 0 0\">");
    let _ = writeln!(
        o,
        "      <joint name=\"q1_x\" type=\"slide\" axis=\"1 0 0\"/>"
    );
    let _ = writeln!(
        o,
        "      <joint name=\"q2_z\" type=\"slide\" axis=\"0 0 1\"/>"
    );
    let _ = writeln!(
        o,
        "      <joint name=\"q3_pitch\" type=\"hinge\" axis=\"0 -1 0\"/>"
    );
    inertial(&mut o, "      ", &s.trunk, false);
    let _ = writeln!(
        o,
        "      <geom name=\"trunk_visual\" type=\"capsule\" fromto=\"0 0 0 {} 0 {}\" size=\"0.05\" rgba=\"0.4 0.5 0.7 1\"/>",
        2.0 * s.trunk.com_m[0],
        2.0 * s.trunk.com_m[1]
    );
    for (side, y, first) in [("r", -w, 4), ("l", w, 7)] {
        let names = [
            format!("q{first}_hip_{side}"),
            format!("q{}_knee_{side}", first + 1),
            format!("q{}_ankle_{side}", first + 2),
        ];
        let _ = writeln!(o, "      <body name=\"thigh_{side}\" pos=\"0 {y} 0\">");
        let _ = writeln!(
            o,
            "        <joint name=\"{}\" type=\"hinge\" axis=\"0 -1 0\" range=\"{} {}\"/>",
            names[0], lim[0].0, lim[0].1
        );
        inertial(&mut o, "        ", &s.thigh, side == "l");
        let _ = writeln!(
            o,
            "        <geom type=\"capsule\" fromto=\"0 0 0 0 0 {}\" size=\"0.035\"/>",
            -lt
        );
        let _ = writeln!(
            o,
            "        <body name=\"shank_{side}\" pos=\"0 0 {}\">",
            -lt
        );
        let _ = writeln!(
            o,
            "          <joint name=\"{}\" type=\"hinge\" axis=\"0 -1 0\" range=\"{} {}\"/>",
            names[1], lim[1].0, lim[1].1
        );
        inertial(&mut o, "          ", &s.shank, side == "l");
        let _ = writeln!(
            o,
            "          <geom type=\"capsule\" fromto=\"0 0 0 0 0 {}\" size=\"0.03\"/>",
            -ls
        );
        let _ = writeln!(
            o,
            "          <body name=\"foot_{side}\" pos=\"0 0 {}\">",
            -ls
        );
        let _ = writeln!(
            o,
            "            <joint name=\"{}\" type=\"hinge\" axis=\"0 -1 0\" range=\"{} {}\"/>",
            names[2], lim[2].0, lim[2].1
        );
        inertial(&mut o, "            ", &s.foot, side == "l");
        for (tag, p) in [("heel", c.heel_m), ("toe", c.toe_m)] {
            let _ = writeln!(
                o,
                "            <geom name=\"{side}_{tag}\" type=\"sphere\" pos=\"{} 0 {}\" size=\"{}\" contype=\"1\" rgba=\"0.9 0.4 0.3 1\"/>",
                p[0], p[1], c.radius_m
            );
        }
        let _ = writeln!(o, "          </body>");
        let _ = writeln!(o, "        </body>");
        let _ = writeln!(o, "      </body>");
    }
    let _ = writeln!(o, "    </body>");
    let _ = writeln!(o, "  </worldbody>");
    let _ = writeln!(o, "  <actuator>");
    for (side, first) in [("r", 4), ("l", 7)] {
        for (k, j) in ["hip", "knee", "ankle"].iter().enumerate() {
            let tau = taus[k];
            let _ = writeln!(
                o,
                "    <motor name=\"tau_{j}_{side}\" joint=\"q{}_{j}_{side}\" gear=\"1\" ctrlrange=\"{} {tau}\"/>",
                first + k,
                -tau
            );
        }
    }
    let _ = writeln!(o, "  </actuator>");
    let _ = writeln!(o, "</mujoco>");
    Ok(o)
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
    cli::write_text(&args.out, &mjcf(&robot)?)?;
    eprintln!("wrote {}", args.out.display());
    Ok(())
}

/// Writes `robot.xml` (MJCF) and `robot.urdf` of the default robot into `dir` (for
/// `cargo xtask reproduce`).
pub fn write_default_models(dir: &Path) -> Result<()> {
    let robot = Robot::default_robot()?;
    cli::ensure_dir(dir)?;
    cli::write_text(&dir.join("robot.xml"), &mjcf(&robot)?)?;
    cli::write_text(&dir.join("robot.urdf"), &biped_dyn::urdf(&robot))?;
    Ok(())
}
