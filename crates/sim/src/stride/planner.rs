//! Planning a stride (module [`crate::stride::solve`] on [`crate::stride::problem`]): the
//! settings, the solve from the human start (z = 0: the human reference; first-guess forces:
//! the weight shared among the spheres near the ground) or warm from a plan (z_cj = q_c(t_j)
//! − q_human,c(t_j) at the knots t_j = jT/K, f_i its forces at the samples; the last stage of
//! the continuation only), and a summary of the result — deviation from the human per
//! joint, the plan's own consistency check ([`crate::stride::StridePlan::check`]), the
//! solver's stages, where its time went and the cost of each residual group.

use biped_contact::ContactModel;
use biped_dyn::{Model, NQ};
use serde::Serialize;

use crate::error::SimError;
use crate::pd::NJOINT;
use crate::stride::plan::{PlanCheck, PlanFile, StridePlan};
use crate::stride::problem::{NF, NR, StrideProblem, StrideWeights, StrideWork};
use crate::stride::solve::{LmOptions, StageReport, solve_stride};
use crate::target::Target;

/// How the plan compares with the human and with the dynamics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanSummary {
    /// RMS deviation from the human per joint, degrees (report order).
    pub rms_joint_deviation_deg: [f64; NJOINT],
    /// RMS deviation of the trunk pitch from the human pelvis tilt, degrees.
    pub rms_pitch_deviation_deg: f64,
    /// The plan's consistency ([`StridePlan::check`]).
    pub check: PlanCheck,
    /// Solver stages: (base weight, contact weight, iterations, cost at start, at end).
    pub stages: Vec<(f64, f64, usize, f64, f64)>,
    /// Wall time of the solve, s.
    pub wall_s: f64,
    /// Where the solver's time went.
    pub profile: PlanProfile,
    /// ½‖r‖² of each residual group at the end (base, limit, effort, joints, pitch, gap,
    /// slip, unilateral, cone, penetration, ridge), at the last stage's weights.
    pub cost_breakdown: Vec<(String, f64)>,
}

/// The solver's work: counts and wall times (summed over the stages).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanProfile {
    /// Jacobians (one per iteration).
    pub jacobians: usize,
    /// Damped steps solved.
    pub trials: usize,
    /// Evaluations of one sample's dynamics (eq. 3.26, the sphere gaps and slips),
    /// derivatives and trial costs together.
    pub sample_evaluations: usize,
    /// Derivatives and blocks, s.
    pub jacobian_wall_s: f64,
    /// Eliminations, factorisations, solves, s.
    pub step_wall_s: f64,
    /// Trial costs, s.
    pub cost_wall_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Started from a plan (warm) rather than the human.
    pub warm_start: bool,
}

/// How a stride is planned.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanSettings {
    /// Spline knots per coordinate of the correction.
    pub knots: usize,
    /// Samples per stride (a multiple of `knots`).
    pub samples: usize,
    /// Residual scales and weights.
    pub weights: StrideWeights,
    /// The solver.
    pub solver: LmOptions,
    /// Start from this plan instead of the human (only the last stage of `solver.stages`
    /// runs): for a problem that matches the plan's (same robot, ground and limits) the solve
    /// ends within a few iterations.
    pub warm_start: Option<StridePlan>,
}

impl Default for PlanSettings {
    /// 40 knots (a knot every 31 ms of the default robot's 1.226 s stride), 200 samples.
    fn default() -> Self {
        PlanSettings {
            knots: 40,
            samples: 200,
            weights: StrideWeights::default(),
            solver: LmOptions::default(),
            warm_start: None,
        }
    }
}

/// Plans the stride of `model` on `contact` closest to `target`'s human reference within
/// `limit_nm`; the plan's nodes are the solved motion and forces at the samples.
pub fn plan_stride(
    model: &Model,
    contact: &ContactModel,
    target: &Target,
    limit_nm: [f64; NJOINT],
    settings: &PlanSettings,
    progress: &mut dyn FnMut(usize, usize, f64),
) -> Result<(StridePlan, PlanSummary), SimError> {
    let clock = std::time::Instant::now();
    let (knots, samples) = (settings.knots, settings.samples);
    let mut p = StrideProblem::new(model, contact, target, knots, samples, limit_nm)?;
    p.weights = settings.weights;
    let mut w = StrideWork::new(model);
    let mut opts = settings.solver.clone();
    let (mut z, mut f) = match &settings.warm_start {
        None => {
            let z = vec![0.0; p.motion_unknowns()];
            let f = (0..samples)
                .flat_map(|i| p.initial_forces(&z, i, &mut w))
                .collect();
            (z, f)
        }
        Some(plan) => {
            opts.stages = opts.stages.split_off(opts.stages.len().saturating_sub(1));
            plan_unknowns(&p, plan)?
        }
    };
    let stages: Vec<StageReport> = solve_stride(&mut p, &mut z, &mut f, &opts, progress)?;
    let file = plan_file(&p, &z, &f);
    let plan = StridePlan::from_file(&file)?;
    let check = plan.check(model, contact);
    let mut dev = [0.0; NJOINT];
    let mut pitch = 0.0;
    for i in 0..samples {
        let (q, _, _) = p.state(&z, i);
        let (hj, hp) = p.human(i);
        for j in 0..NJOINT {
            dev[j] += (q[3 + j] - hj[j]).powi(2);
        }
        pitch += (q[2] - hp).powi(2);
    }
    let groups: [(&str, std::ops::Range<usize>); 5] = [
        ("base", 0..3),
        ("limit", 3..9),
        ("effort", 9..15),
        ("joints", 15..21),
        ("pitch", 21..22),
    ];
    let contact_names = [
        "gap",
        "slip",
        "unilateral",
        "cone",
        "penetration",
        "ridge_n",
        "ridge_t",
    ];
    let mut breakdown: Vec<(String, f64)> = groups
        .iter()
        .map(|(n, _)| (n.to_string(), 0.0))
        .chain(contact_names.iter().map(|n| (n.to_string(), 0.0)))
        .collect();
    {
        let mut r = vec![0.0; NR];
        for i in 0..samples {
            let x = p.kinematics_of(&z, i);
            p.sample_residuals(i, &mut w, &x, &f[i * NF..(i + 1) * NF], &mut r);
            for (g, (_, range)) in groups.iter().enumerate() {
                breakdown[g].1 += 0.5 * r[range.clone()].iter().map(|v| v * v).sum::<f64>();
            }
            for row in 22..NR {
                breakdown[5 + (row - 22) % 7].1 += 0.5 * r[row] * r[row];
            }
        }
    }
    let nf = samples as f64;
    let summary = PlanSummary {
        cost_breakdown: breakdown,
        rms_joint_deviation_deg: dev.map(|s| (s / nf).sqrt().to_degrees()),
        rms_pitch_deviation_deg: (pitch / nf).sqrt().to_degrees(),
        check,
        stages: stages
            .iter()
            .map(|s| {
                (
                    s.w_base,
                    s.w_contact,
                    s.iterations,
                    s.cost_start,
                    s.cost_end,
                )
            })
            .collect(),
        wall_s: clock.elapsed().as_secs_f64(),
        profile: profile(&stages, samples, settings.warm_start.is_some()),
    };
    Ok((plan, summary))
}

/// The stages' counts and times. A Jacobian evaluates each sample's dynamics 37 times
/// (once, and twice per coordinate and per velocity; the q̈ and force differences reuse the
/// first), a trial and each stage's start once.
fn profile(stages: &[StageReport], samples: usize, warm_start: bool) -> PlanProfile {
    let jacobians: usize = stages.iter().map(|s| s.iterations).sum();
    let trials: usize = stages.iter().map(|s| s.trials).sum();
    PlanProfile {
        jacobians,
        trials,
        sample_evaluations: samples * (jacobians * (1 + 4 * NQ) + trials + stages.len()),
        jacobian_wall_s: stages.iter().map(|s| s.seconds_jacobian).sum(),
        step_wall_s: stages.iter().map(|s| s.seconds_step).sum(),
        cost_wall_s: stages.iter().map(|s| s.seconds_cost).sum(),
        threads: rayon::current_num_threads(),
        warm_start,
    }
}

/// The unknowns (z, f) of `plan` in problem `p`: its correction from the human at the
/// knots (so the start lies in the problem's spline space) and its forces at the samples
/// (the inverse of [`plan_file`] for a plan of this problem).
pub fn plan_unknowns(
    p: &StrideProblem,
    plan: &StridePlan,
) -> Result<(Vec<f64>, Vec<f64>), SimError> {
    if (plan.period_s - p.period_s).abs() > 1e-9 * p.period_s {
        return Err(SimError::BadSetting {
            field: "stride.warm_start".into(),
            message: format!(
                "the plan's stride time {} s is not the reference's {} s",
                plan.period_s, p.period_s
            ),
        });
    }
    let (k, m) = (p.basis.knots, p.samples());
    let zero = vec![0.0; p.motion_unknowns()];
    let mut z = zero.clone();
    for j in 0..k {
        // Knot j is sample j M / K (M a multiple of K); the human there is the z = 0 state.
        let i = j * m / k;
        let (human, _, _) = p.state(&zero, i);
        let (q, _, _) = plan.state(p.sample_time_s(i));
        for c in 0..NQ {
            z[c * k + j] = q[c] - human[c];
        }
    }
    let f = (0..m)
        .flat_map(|i| plan.forces(p.sample_time_s(i)))
        .collect();
    Ok((z, f))
}

/// The motion and forces of (z, f) at the problem's samples as a plan file.
pub fn plan_file(p: &StrideProblem, z: &[f64], f: &[f64]) -> PlanFile {
    let m = p.samples();
    let speed = p.target.reference().speed_mps();
    let mut nodes = vec![vec![0.0; m]; NQ];
    let mut forces_n = Vec::with_capacity(m);
    for i in 0..m {
        let (q, _, _) = p.state(z, i);
        for c in 0..NQ {
            nodes[c][i] = q[c];
        }
        nodes[0][i] -= speed * p.sample_time_s(i);
        let mut fi = [0.0; NF];
        fi.copy_from_slice(&f[i * NF..(i + 1) * NF]);
        forces_n.push(fi);
    }
    PlanFile {
        period_s: p.period_s,
        speed_mps: speed,
        left_phase: p.target.reference().left_phase(),
        nodes,
        forces_n,
    }
}
