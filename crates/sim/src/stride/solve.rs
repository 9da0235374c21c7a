//! Levenberg–Marquardt on the stride problem (module [`crate::stride::problem`]):
//! minimise ½‖r(z, f)‖² by steps (JᵀJ + λ diag(JᵀJ) + εI) δ = −Jᵀr (Marquardt 1963's scaled
//! damping in the node values z and forces f; Nocedal & Wright, *Numerical Optimization*,
//! 2nd ed., §10.3), λ divided by 3 after an accepted step and multiplied by 4 after a
//! rejected one; the penalty weights of the base residual and the contact conditions rise
//! over stages (a penalty continuation), each a full solve from the last.
//!
//! Each iteration: every sample's derivatives in its own kinematics and forces (module
//! [`crate::stride::jacobian`], samples in parallel), chained through the four local
//! B-splines into 44-column blocks; the normal equations in B-spline coefficients, the
//! forces eliminated per sample and the motion part factored by an envelope Cholesky that
//! keeps the cyclic band (module [`crate::stride::normal`]). Every sum runs in sample order,
//! so the result does not depend on the number of threads.

use std::time::Instant;

use rayon::prelude::*;

use crate::error::SimError;
use crate::stride::band::Envelope;
use crate::stride::jacobian::sample_block;
use crate::stride::normal::Normal;
use crate::stride::problem::{NF, NR, StrideProblem, StrideWork};

/// Solver settings.
#[derive(Debug, Clone, PartialEq)]
pub struct LmOptions {
    /// Iterations per stage at most.
    pub max_iterations: usize,
    /// A stage ends when an accepted step lowers the cost by less than this share.
    pub relative_tolerance: f64,
    /// (base weight, contact weight) of each stage, in order.
    pub stages: Vec<(f64, f64)>,
    /// Tikhonov term ε (fixes the free translation in x).
    pub ridge: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iterations: 40,
            relative_tolerance: 1e-6,
            stages: vec![(1.0, 1.0), (10.0, 2.0), (100.0, 4.0)],
            ridge: 1e-9,
        }
    }
}

/// What a stage did, and where its time went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageReport {
    /// Weight of the base residual.
    pub w_base: f64,
    /// Weight of the contact conditions.
    pub w_contact: f64,
    /// Iterations (Jacobians) used.
    pub iterations: usize,
    /// ½‖r‖² at the stage's start.
    pub cost_start: f64,
    /// At the end.
    pub cost_end: f64,
    /// ‖Jᵀr‖ (Euclidean, over z and f) at the first Jacobian of the stage.
    pub gradient_start: f64,
    /// ‖Jᵀr‖ at the last Jacobian of the stage (before its last step).
    pub gradient_end: f64,
    /// Largest |δz| of the last accepted step (node values: m or rad).
    pub last_step_z: f64,
    /// Damped steps solved (accepted or not).
    pub trials: usize,
    /// Wall time: derivatives and blocks, s.
    pub seconds_jacobian: f64,
    /// Wall time: eliminations, factorisations and solves, s.
    pub seconds_step: f64,
    /// Wall time: cost evaluations of trial points, s.
    pub seconds_cost: f64,
}

/// ½‖r‖² at (z, f) (residuals of the samples in parallel, summed in sample order); +∞ if
/// anything is not finite.
pub fn cost_at(p: &StrideProblem, z: &[f64], f: &[f64], r: &mut [f64]) -> f64 {
    r.par_chunks_mut(NR).enumerate().for_each_init(
        || StrideWork::new(p.model),
        |w, (i, ri)| {
            let x = p.kinematics_of(z, i);
            p.sample_residuals(i, w, &x, &f[i * NF..(i + 1) * NF], ri);
        },
    );
    if r.iter().all(|v| v.is_finite()) {
        0.5 * r.iter().map(|v| v * v).sum::<f64>()
    } else {
        f64::INFINITY
    }
}

/// The normal equations at (z, f): every sample's block, assembled.
pub fn normal_at(p: &StrideProblem, z: &[f64], f: &[f64]) -> Normal {
    let blocks = (0..p.samples())
        .into_par_iter()
        .map_init(
            || StrideWork::new(p.model),
            |w, i| {
                let d = p.sample_derivatives(z, &f[i * NF..(i + 1) * NF], i, w);
                sample_block(p, &d, i)
            },
        )
        .collect();
    Normal::assemble(&p.local, blocks)
}

/// Solves from (z, f) in place, stage by stage; `progress` hears each accepted iteration
/// (stage, iteration, cost).
pub fn solve_stride(
    p: &mut StrideProblem,
    z: &mut [f64],
    f: &mut [f64],
    opts: &LmOptions,
    progress: &mut dyn FnMut(usize, usize, f64),
) -> Result<Vec<StageReport>, SimError> {
    let n = p.motion_unknowns();
    let m = p.samples();
    if z.len() != n || f.len() != NF * m {
        return Err(SimError::WrongLength {
            what: "stride unknowns",
            got: z.len() + f.len(),
            expected: n + NF * m,
        });
    }
    let mut r = vec![0.0; m * NR];
    let mut reports = Vec::new();
    let mut scratch: Option<Envelope> = None;
    for (stage, &(wb, wc)) in opts.stages.iter().enumerate() {
        p.weights.w_base = wb;
        p.weights.w_contact = wc;
        let mut cost = cost_at(p, z, f, &mut r);
        if !cost.is_finite() {
            return Err(SimError::BadSetting {
                field: "stride".into(),
                message: "the starting stride gives non-finite residuals".into(),
            });
        }
        let mut rep = StageReport {
            w_base: wb,
            w_contact: wc,
            iterations: 0,
            cost_start: cost,
            cost_end: cost,
            gradient_start: 0.0,
            gradient_end: 0.0,
            last_step_z: 0.0,
            trials: 0,
            seconds_jacobian: 0.0,
            seconds_step: 0.0,
            seconds_cost: 0.0,
        };
        let mut lambda = 1e-3;
        let mut done = false;
        while rep.iterations < opts.max_iterations && !done {
            rep.iterations += 1;
            let clock = Instant::now();
            let normal = normal_at(p, z, f);
            rep.seconds_jacobian += clock.elapsed().as_secs_f64();
            rep.gradient_end = normal.gradient_norm();
            if rep.iterations == 1 {
                rep.gradient_start = rep.gradient_end;
            }
            let s = scratch.get_or_insert_with(|| normal.scratch());
            let mut accepted = false;
            for _ in 0..14 {
                rep.trials += 1;
                let clock = Instant::now();
                let step = normal.step(lambda, opts.ridge, s);
                rep.seconds_step += clock.elapsed().as_secs_f64();
                let Some((dz, df)) = step else {
                    lambda *= 4.0;
                    continue;
                };
                let clock = Instant::now();
                let z_try: Vec<f64> = z.iter().zip(&dz).map(|(a, b)| a + b).collect();
                let f_try: Vec<f64> = f.iter().zip(&df).map(|(a, b)| a + b).collect();
                let c_try = cost_at(p, &z_try, &f_try, &mut r);
                rep.seconds_cost += clock.elapsed().as_secs_f64();
                if c_try < cost {
                    let gain = (cost - c_try) / cost.max(1e-300);
                    z.copy_from_slice(&z_try);
                    f.copy_from_slice(&f_try);
                    cost = c_try;
                    lambda = (lambda / 3.0).max(1e-12);
                    accepted = true;
                    rep.last_step_z = dz.iter().fold(0.0, |a, v| a.max(v.abs()));
                    progress(stage, rep.iterations, cost);
                    done = gain < opts.relative_tolerance;
                    break;
                }
                lambda *= 4.0;
            }
            if !accepted {
                break;
            }
        }
        rep.cost_end = cost;
        reports.push(rep);
    }
    Ok(reports)
}
