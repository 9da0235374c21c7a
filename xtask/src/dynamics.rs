//! `cargo xtask dyn` (D, C q̇, G and q̈ of the planar model at one state, report eq. 3.26),
//! `cargo xtask export-urdf` (the planar model as URDF, `docs/model.md`), and the report
//! section "Planar dynamics and contact (report ch. 3)": the validation identities with their
//! residuals and a 2-s drop-and-stand of the default robot on its four Hunt–Crossley spheres
//! (eq. 3.28–3.29).

use std::path::PathBuf;

use anyhow::Result;
use biped_contact::{
    ContactData, ContactModel, ContactParams, FootContact, Ground, balanced_stance,
    friction_coefficient, normal_force, static_penetration,
};
use biped_dyn::{
    Data, GeneralisedForce, Integrator, Method, Model, NQ, State, compute_terms, kinematics,
    solve_accelerations, step,
};
use biped_model::Robot;
use serde_json::json;

use crate::cli::{self, bad};
use crate::plot::{Figure, Panel, Series};
use crate::report::Report;

/// Flags of `cargo xtask dyn`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Robot description (JSON); default: the embedded default robot.
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// q in the report's order: x_UB, y_UB, q_UB, q_rh, q_rk, q_ra, q_lh, q_lk, q_la (m, rad).
    #[arg(long, allow_hyphen_values = true)]
    pub q: String,
    /// q̇ (9 values, m/s, rad/s); default zero.
    #[arg(long, allow_hyphen_values = true)]
    pub qd: Option<String>,
    /// Joint torques τ_rh, τ_rk, τ_ra, τ_lh, τ_lk, τ_la (6 values, N·m) or a full Q (9).
    #[arg(long, allow_hyphen_values = true)]
    pub tau: Option<String>,
    /// Print JSON {"gravity", "D", "Cqd", "G", "qdd"}.
    #[arg(long)]
    pub json: bool,
}

/// Flags of `cargo xtask export-urdf`.
#[derive(clap::Args, Debug)]
pub struct UrdfArgs {
    /// Robot description (JSON); default: the embedded default robot.
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// Output URDF file.
    #[arg(long)]
    pub out: PathBuf,
}

fn load_robot(path: &Option<PathBuf>) -> Result<Robot> {
    match path {
        Some(p) => Robot::from_file(p).map_err(bad),
        None => Ok(Robot::default_robot()?),
    }
}

fn nine(text: &str, what: &str) -> Result<[f64; NQ]> {
    let v = cli::parse_list(text, what)?;
    biped_dyn::to_array(what, &v).map_err(bad)
}

/// Runs `cargo xtask dyn`.
pub fn run(args: &Args) -> Result<()> {
    let robot = load_robot(&args.robot)?;
    let model = Model::new(&robot).map_err(bad)?;
    let q = nine(&args.q, "--q")?;
    let qd = match &args.qd {
        Some(t) => nine(t, "--qd")?,
        None => [0.0; NQ],
    };
    let tau = match &args.tau {
        None => [0.0; NQ],
        Some(t) => {
            let v = cli::parse_list(t, "--tau")?;
            match v.len() {
                6 => biped_dyn::joint_torque_vector(&[v[0], v[1], v[2], v[3], v[4], v[5]]),
                9 => biped_dyn::to_array("--tau", &v).map_err(bad)?,
                n => {
                    return Err(bad(format!(
                        "--tau: expected 6 joint torques (τ_rh, τ_rk, τ_ra, τ_lh, τ_lk, τ_la) \
                         or a full Q of 9 values, got {n}"
                    )));
                }
            }
        }
    };
    let mut data = Data::new(&model);
    compute_terms(&model, &mut data, &q, &qd);
    let qdd = solve_accelerations(&model, &mut data, &tau).map_err(bad)?;
    let d = data.mass_matrix_rows();
    if args.json {
        cli::print_json(&json!({
            "gravity": robot.gravity_mps2,
            "D": d,
            "Cqd": data.cqd,
            "G": data.g,
            "qdd": qdd,
        }))?;
    } else {
        println!("D(q) (eq. 3.27):");
        for r in d {
            println!("  {}", r.map(|v| format!("{v:>10.5}")).join(" "));
        }
        println!("C q̇ = {:?}", data.cqd);
        println!("G   = {:?}", data.g);
        println!("q̈   = {qdd:?}");
    }
    Ok(())
}

/// Runs `cargo xtask export-urdf`.
pub fn run_export_urdf(args: &UrdfArgs) -> Result<()> {
    let robot = load_robot(&args.robot)?;
    cli::write_text(&args.out, &biped_dyn::urdf(&robot))?;
    eprintln!("wrote {}", args.out.display());
    Ok(())
}

/// One recorded sample of the drop-and-stand run.
struct Sample {
    t: f64,
    q: [f64; NQ],
    trunk_com_y: f64,
    contact: ContactData,
}

/// Drop-and-stand: the robot released 1 cm above flat ground. With `ankle_strategy`, in the
/// balanced lean, hips and knees held by a stiff PD at zero and the ankles by a PD on the
/// shank's absolute angle (plus a mild joint PD); without, upright (q = 0) with every joint
/// a stiff PD to zero (locked joints). RK4, dt = 1e-4 s. Returns the samples every `every` steps and
/// the time at which the trunk pitch left ±0.5 rad (a fall), if it did.
fn drop_and_stand(
    model: &Model,
    cm: &ContactModel,
    seconds: f64,
    ankle_strategy: bool,
    every: usize,
) -> Result<(Vec<Sample>, Option<f64>, f64)> {
    let mut data = Data::new(model);
    let (phi, q0) = if ankle_strategy {
        balanced_stance(model, &mut data, 0.01)
    } else {
        (0.0, model.standing_configuration(0.01))
    };
    let mut contact = FootContact::new(cm);
    let mut forces =
        |m: &Model, d: &Data, t: f64, q: &[f64; NQ], qd: &[f64; NQ], out: &mut [f64; NQ]| {
            contact.add(m, d, t, q, qd, out);
            for i in [3, 4, 6, 7] {
                out[i] += -3000.0 * q[i] - 30.0 * qd[i];
            }
            for (i, shank) in [(5, 2), (8, 5)] {
                out[i] += if ankle_strategy {
                    3000.0 * (d.theta[shank] + phi) + 600.0 * d.omega[shank]
                        - 300.0 * (q[i] - phi)
                        - 5.0 * qd[i]
                } else {
                    -3000.0 * (q[i] - phi) - 30.0 * qd[i]
                };
            }
        };
    let integ = Integrator::new(Method::Rk4, 1e-4)?;
    let n = (seconds / integ.dt()).round() as usize;
    let mut s = State {
        t: 0.0,
        q: q0,
        qd: [0.0; NQ],
    };
    let mut out = Vec::new();
    let mut fell = None;
    for k in 0..=n {
        if k % every == 0 || k == n {
            kinematics(model, &mut data, &s.q, &s.qd);
            let mut c = ContactData::default();
            let mut qg = [0.0; NQ];
            biped_contact::contact_forces(cm, model, &data, &mut c, &mut qg);
            out.push(Sample {
                t: s.t,
                q: s.q,
                trunk_com_y: data.com_pos_m[0][1],
                contact: c,
            });
        }
        if fell.is_none() && (s.q[2] + phi).abs() > 0.5 {
            fell = Some(s.t);
            break;
        }
        if k < n {
            step(model, &mut data, &integ, &mut s, &mut forces)?;
        }
    }
    Ok((out, fell, phi))
}

/// Restitution of a point sphere (2 kg, no gravity) hitting the ground at `v_in` (RK4).
fn restitution(p: &ContactParams, v_in: f64) -> f64 {
    let acc = |d: f64, dd: f64| -normal_force(p, d, dd) / 2.0;
    let (mut d, mut v, h) = (0.0_f64, v_in, 1e-6);
    for _ in 0..10_000_000 {
        let k1 = (v, acc(d, v));
        let k2 = (
            v + 0.5 * h * k1.1,
            acc(d + 0.5 * h * k1.0, v + 0.5 * h * k1.1),
        );
        let k3 = (
            v + 0.5 * h * k2.1,
            acc(d + 0.5 * h * k2.0, v + 0.5 * h * k2.1),
        );
        let k4 = (v + h * k3.1, acc(d + h * k3.0, v + h * k3.1));
        d += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        if d < 0.0 {
            return -v / v_in;
        }
    }
    f64::NAN
}

/// Adds the section "Planar dynamics and contact (report ch. 3)".
pub fn reproduce(rep: &mut Report) -> Result<()> {
    let robot = Robot::default_robot()?;
    let model = Model::new(&robot)?;
    let samples = if rep.quick { 5 } else { 30 };
    let v = biped_dyn::validate(&robot, &model, 2024, samples);
    let params = ContactParams::scone_h0918m();
    let cm = ContactModel::new(&model, params, Ground::flat())?;
    let (run, fell, phi) = drop_and_stand(&model, &cm, 2.0, true, 10)?;
    let (_, locked_fell, _) = drop_and_stand(&model, &cm, 2.0, false, 1000)?;
    let last = run
        .last()
        .ok_or_else(|| anyhow::anyhow!("empty drop-and-stand run"))?;
    let weight = model.total_mass_kg * model.gravity_mps2;
    let total_n: f64 = last.contact.spheres.iter().map(|s| s.normal_n).sum();
    let mut pen_err: f64 = 0.0;
    for sph in &last.contact.spheres {
        let pred = static_penetration(&params, sph.normal_n);
        pen_err = pen_err.max((sph.depth_m - pred).abs() / pred);
    }
    let e01 = restitution(&params, 0.1);
    let mut mu_peak = (0.0, 0.0);
    for i in 0..=4000 {
        let s = i as f64 * 1e-4;
        let mu = friction_coefficient(&params, s) - params.mu_viscous_s_per_m * s;
        if mu > mu_peak.1 {
            mu_peak = (s, mu);
        }
    }
    let pts = |f: &dyn Fn(&Sample) -> f64| run.iter().map(|s| (s.t, f(s))).collect::<Vec<_>>();
    let grf = Panel {
        title: "Ground reaction force per foot (drop from 1 cm)".into(),
        x_label: "t (s)".into(),
        y_label: "force (N)".into(),
        series: vec![
            Series::line(
                "right foot, vertical",
                pts(&|s| s.contact.feet[0].grf_n[1]),
                0,
            ),
            Series::dashed(
                "left foot, vertical",
                pts(&|s| s.contact.feet[1].grf_n[1]),
                1,
            ),
            Series::line(
                "right foot, horizontal",
                pts(&|s| s.contact.feet[0].grf_n[0]),
                2,
            ),
            Series::dashed("half the weight", pts(&|_| weight / 2.0), 3),
        ],
        ..Panel::default()
    };
    let height = Panel {
        title: "Hip and trunk-COM height".into(),
        x_label: "t (s)".into(),
        y_label: "height (m)".into(),
        series: vec![
            Series::line("hip centre y_UB", pts(&|s| s.q[1]), 0),
            Series::line("trunk COM", pts(&|s| s.trunk_com_y), 1),
        ],
        ..Panel::default()
    };
    Figure::grid(vec![grf, height], 2).save(&rep.out, "dyn_drop_stand")?;
    let sec = rep.section("Planar dynamics and contact (report ch. 3)");
    sec.text(format!(
        "The 9-DOF sagittal model (eq. 3.1–3.27) assembled from the chain structure in \
         `biped-dyn`; Hunt–Crossley contact (eq. 3.28) with the Simbody/OpenSim friction law \
         (eq. 3.29) in `biped-contact`, parameters SCONE H0918M (E = 2e6 N/m², k = {:.4e} N/m^1.5, \
         c = 1 s/m, μs/μd/μv = 0.9/0.8/0.6, vt = 0.1 m/s; the report gives none). Residuals are \
         the largest over {samples} seeded random states (seed 2024). See `docs/dynamics.md`.",
        params.stiffness_n_per_m1_5
    ));
    let e = |x: f64| format!("{x:.2e}");
    sec.row(
        "D symmetric positive definite",
        "—",
        format!("min Cholesky pivot² {:.3e}", v.min_pivot),
        "faer LLᵀ succeeded at every state",
    );
    sec.row(
        "Ḋ − 2C skew-symmetric (eq. 3.27)",
        "—",
        e(v.skew),
        "max |N + Nᵀ|, Ḋ by central differences (h = 1e-6)",
    );
    sec.row(
        "J = ∂x_seg/∂qᵀ vs finite differences",
        "—",
        e(v.jacobian),
        "max abs. difference, m/rad",
    );
    sec.row(
        "J̇q̇ vs finite differences",
        "—",
        e(v.jdot_qd),
        "max abs. difference, m/s²",
    );
    sec.row(
        "T body sum vs ½q̇ᵀDq̇",
        "—",
        e(v.kinetic),
        "max relative difference",
    );
    sec.row(
        "D vs ∂²T/∂q̇² (independent T)",
        "—",
        e(v.mass_vs_lagrange),
        "Euler–Lagrange, kg·m² (exact differences of a quadratic)",
    );
    sec.row(
        "Cq̇ + G vs Euler–Lagrange by finite differences",
        "—",
        e(v.bias_vs_lagrange),
        "N·m, central differences h = 1e-5",
    );
    sec.row(
        "Free flight, RK4 dt 1e-4, 1 s: energy drift",
        "—",
        e(v.energy_drift),
        "relative to T + |V|; required < 1e-8",
    );
    sec.row(
        "Free flight: angular momentum about COM",
        "—",
        e(v.momentum_drift),
        "relative change",
    );
    sec.row(
        "Restitution at v_in = 0.1 m/s",
        "—",
        format!("{e01:.4}"),
        "Hunt–Crossley: e ≈ 1 − c·v = 0.9 (first order)",
    );
    sec.row(
        "Friction μ peak (without μv·v)",
        "—",
        format!("μ = {:.4} at v = {:.4} m/s", mu_peak.1, mu_peak.0),
        "μs = 0.9 at vt = 0.1 m/s; μ(0) = 0",
    );
    sec.row(
        "Stand, 2 s: Σ F_N vs weight",
        "—",
        format!("{total_n:.2} N vs {weight:.2} N"),
        format!("relative {:.1e}", (total_n - weight).abs() / weight),
    );
    sec.row(
        "Stand: penetration vs (F/k)^(2/3)",
        "—",
        format!(
            "heel {:.3} mm, toe {:.3} mm",
            last.contact.spheres[0].depth_m * 1e3,
            last.contact.spheres[1].depth_m * 1e3
        ),
        format!(
            "max relative difference {pen_err:.1e}; equal load would give {:.3} mm",
            static_penetration(&params, weight / 4.0) * 1e3
        ),
    );
    sec.row(
        "Stand: fall detected",
        "—",
        match fell {
            Some(t) => format!("fell at {t:.3} s"),
            None => "stands".into(),
        },
        "ankle strategy",
    );
    sec.row(
        "Locked joints (upright zero pose, stiff PD 3000/30 on every joint)",
        "—",
        match locked_fell {
            Some(t) => format!("tips over at {t:.2} s"),
            None => "stands".into(),
        },
        "soft spheres: support rotational stiffness Σ k_i a_i² ≈ 340 < M g h ≈ 440 N·m/rad",
    );
    sec.text(format!(
        "Drop-and-stand: the default robot released with its spheres 1 cm above flat ground, \
         leaning {:.2}° forward about the ankles so that its COM is over the middle of the heel \
         and toe spheres. Hips and knees are held by a PD (3000 N·m/rad, 30 N·m·s/rad) at zero; \
         each ankle by an ankle strategy: τ = 3000·(θ_shank − θ_ref) + 600·θ̇_shank on the shank's \
         absolute angle plus a joint PD (300, 5). Upright (q = 0) with every joint locked by a \
         stiff PD (3000, 30) the robot tips backwards (row above): on these soft spheres the support behaves as a rotational \
         spring Σ k_i a_i² ≈ 340 N·m/rad, below M·g·h ≈ 440 N·m/rad. RK4, dt = 1e-4 s.",
        phi.to_degrees()
    ));
    sec.figure(
        "Drop-and-stand of the default robot on four Hunt–Crossley spheres: GRF per foot (left) \
         and hip/trunk height (right); both feet carry the same load (symmetric pose)",
        "dyn_drop_stand",
    );
    rep.summary(
        "dynamics",
        json!({
            "validation": {
                "samples": v.samples, "skew": cli::num(v.skew), "min_pivot": cli::num(v.min_pivot),
                "jacobian": cli::num(v.jacobian), "jdot_qd": cli::num(v.jdot_qd),
                "kinetic": cli::num(v.kinetic), "mass_vs_lagrange": cli::num(v.mass_vs_lagrange),
                "bias_vs_lagrange": cli::num(v.bias_vs_lagrange),
                "energy_drift": cli::num(v.energy_drift), "momentum_drift": cli::num(v.momentum_drift),
            },
            "contact": {
                "stiffness_n_per_m1_5": params.stiffness_n_per_m1_5,
                "restitution_v0_1": cli::num(e01),
                "stand_total_normal_n": total_n, "weight_n": weight,
                "stand_depth_m": last.contact.spheres.map(|s| s.depth_m),
                "stand_normal_n": last.contact.spheres.map(|s| s.normal_n),
                "penetration_rel_err": cli::num(pen_err),
                "fell_s": fell, "locked_joints_fell_s": locked_fell, "lean_rad": phi,
            }
        }),
    );
    Ok(())
}
