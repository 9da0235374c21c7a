//! Levenberg–Marquardt on the stride problem (module [`crate::stride::problem`]):
//! minimise ½‖r(z, f)‖² by steps (JᵀJ + λ diag(JᵀJ) + εI) δ = −Jᵀr (Marquardt 1963's scaled
//! damping; Nocedal & Wright, *Numerical Optimization*, 2nd ed., §10.3), λ divided by 3
//! after an accepted step and multiplied by 4 after a rejected one.
//!
//! The forces f_i of sample i enter only that sample's residuals, so the normal matrix is
//! an arrow: a dense motion block H_zz, 8 × 8 blocks C_i on the diagonal, couplings B_i.
//! The forces are eliminated (Schur complement, Nocedal & Wright §16.2; as in bundle
//! adjustment): S = H_zz − Σ B_i C_i⁻¹ B_iᵀ, S δz = −g_z + Σ B_i C_i⁻¹ g_f,i,
//! δf_i = C_i⁻¹ (−g_f,i − B_iᵀ δz). The penalty weights of the base residual and the contact
//! conditions rise over stages (a penalty continuation), each a full solve from the last.
//!
//! Samples are evaluated in parallel (rayon), each writing its own rows, and every sum runs
//! in sample order, so the result does not depend on the number of threads.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use rayon::prelude::*;

use crate::error::SimError;
use crate::stride::problem::{NF, NR, SampleRows, StrideProblem, StrideWork};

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

/// What a stage did.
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
}

type Mat8 = SMatrix<f64, NF, NF>;
type Vec8 = SVector<f64, NF>;
/// One sample's share of the normal equations: B_i = Jz_iᵀ Jf_i, C_i = Jf_iᵀ Jf_i,
/// g_f,i = Jf_iᵀ r_i.
type Block = (DMatrix<f64>, Mat8, Vec8);

/// [`Block`] of sample `i` from the motion Jacobian `jzm` (all rows), the force Jacobian
/// rows `jf` (row-major, NR × NF per sample) and the residuals `rv`.
fn sample_block(jzm: &DMatrix<f64>, jf: &[f64], rv: &DVector<f64>, i: usize) -> Block {
    let jzi = jzm.rows(i * NR, NR);
    let jfi = DMatrix::from_row_slice(NR, NF, &jf[i * NR * NF..(i + 1) * NR * NF]);
    let ri = rv.rows(i * NR, NR);
    let c = jfi.tr_mul(&jfi);
    let g = jfi.tr_mul(&ri);
    (
        jzi.tr_mul(&jfi),
        Mat8::from_iterator(c.iter().copied()),
        Vec8::from_iterator(g.iter().copied()),
    )
}

/// ½‖r‖² at (z, f), samples in order on one worker; +∞ if anything is not finite.
pub fn cost_at(p: &StrideProblem, z: &[f64], f: &[f64], r: &mut [f64]) -> f64 {
    let mut w = StrideWork::new(p.model);
    for i in 0..p.samples() {
        let x = p.kinematics_of(z, i);
        p.sample_residuals(
            i,
            &mut w,
            &x,
            &f[i * NF..(i + 1) * NF],
            &mut r[i * NR..(i + 1) * NR],
        );
    }
    if r.iter().all(|v| v.is_finite()) {
        0.5 * r.iter().map(|v| v * v).sum::<f64>()
    } else {
        f64::INFINITY
    }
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
    let rows = m * NR;
    let mut jz = vec![0.0; rows * n];
    let mut jf = vec![0.0; rows * NF];
    let mut r = vec![0.0; rows];
    let mut r_try = vec![0.0; rows];
    let mut reports = Vec::new();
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
        let cost_start = cost;
        let mut lambda = 1e-3;
        let mut iterations = 0;
        let mut done = false;
        while iterations < opts.max_iterations && !done {
            iterations += 1;
            {
                let pr: &StrideProblem = p;
                let zc: &[f64] = z;
                let fc: &[f64] = f;
                jz.par_chunks_mut(NR * n)
                    .zip(jf.par_chunks_mut(NR * NF))
                    .zip(r.par_chunks_mut(NR))
                    .enumerate()
                    .for_each_init(
                        || StrideWork::new(pr.model),
                        |w, (i, ((a, b), c))| {
                            let rows = SampleRows { r: c, jz: a, jf: b };
                            pr.sample_jacobian(zc, &fc[i * NF..(i + 1) * NF], i, w, rows)
                        },
                    );
            }
            let jzm = DMatrix::from_row_slice(rows, n, &jz);
            let rv = DVector::from_column_slice(&r);
            let hzz = jzm.tr_mul(&jzm);
            let gz = jzm.tr_mul(&rv);
            // Per sample: B_i = Jz_iᵀ Jf_i, C_i = Jf_iᵀ Jf_i, g_f,i = Jf_iᵀ r_i.
            let blocks: Vec<Block> = (0..m)
                .into_par_iter()
                .map(|i| sample_block(&jzm, &jf, &rv, i))
                .collect();
            let mut accepted = false;
            for _ in 0..14 {
                match trial_step(&hzz, &gz, &blocks, lambda, opts.ridge, n) {
                    Some((dz, df)) => {
                        let z_try: Vec<f64> = z.iter().zip(dz.iter()).map(|(a, b)| a + b).collect();
                        let f_try: Vec<f64> = f.iter().zip(df.iter()).map(|(a, b)| a + b).collect();
                        let c_try = cost_at(p, &z_try, &f_try, &mut r_try);
                        if c_try < cost {
                            let gain = (cost - c_try) / cost.max(1e-300);
                            z.copy_from_slice(&z_try);
                            f.copy_from_slice(&f_try);
                            cost = c_try;
                            lambda = (lambda / 3.0).max(1e-12);
                            accepted = true;
                            progress(stage, iterations, cost);
                            done = gain < opts.relative_tolerance;
                            break;
                        }
                        lambda *= 4.0;
                    }
                    None => lambda *= 4.0,
                }
            }
            if !accepted {
                break;
            }
        }
        reports.push(StageReport {
            w_base: wb,
            w_contact: wc,
            iterations,
            cost_start,
            cost_end: cost,
        });
    }
    Ok(reports)
}

/// One damped step by the Schur complement; `None` if a block is not positive definite.
fn trial_step(
    hzz: &DMatrix<f64>,
    gz: &DVector<f64>,
    blocks: &[Block],
    lambda: f64,
    ridge: f64,
    n: usize,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let m = blocks.len();
    let mut s = hzz.clone();
    for d in 0..n {
        s[(d, d)] += lambda * hzz[(d, d)] + ridge;
    }
    let mut rhs = -gz.clone();
    // W = [B_i L_i⁻ᵀ] so that Σ B_i C_i⁻¹ B_iᵀ = W Wᵀ.
    let mut wmat = DMatrix::<f64>::zeros(n, NF * m);
    let mut chols = Vec::with_capacity(m);
    for (i, (b, c, g)) in blocks.iter().enumerate() {
        let mut cd = *c;
        for d in 0..NF {
            cd[(d, d)] += lambda * c[(d, d)] + ridge;
        }
        let ch = cd.cholesky()?;
        let cinv_g = ch.solve(g);
        rhs += b * DVector::from_column_slice(cinv_g.as_slice());
        // Row r of B_i L⁻ᵀ: solve L v = (row r of B_i)ᵀ.
        let l = ch.l();
        for r in 0..n {
            let mut v = Vec8::from_iterator(b.row(r).iter().copied());
            if !l.solve_lower_triangular_mut(&mut v) {
                return None;
            }
            for k in 0..NF {
                wmat[(r, i * NF + k)] = v[k];
            }
        }
        chols.push(ch);
    }
    s -= &wmat * wmat.transpose();
    let dz = s.cholesky()?.solve(&rhs);
    let mut df = vec![0.0; NF * m];
    for (i, (b, _, g)) in blocks.iter().enumerate() {
        let btdz = b.tr_mul(&dz);
        let v = -(g + Vec8::from_iterator(btdz.iter().copied()));
        let x = chols[i].solve(&v);
        df[i * NF..(i + 1) * NF].copy_from_slice(x.as_slice());
    }
    Some((dz.iter().copied().collect(), df))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::balance::{GroundChoice, balanced_plant};

    /// The Schur-complement step equals the step of the full normal equations solved
    /// densely (a second method), on a small problem at the human start.
    #[test]
    fn schur_step_equals_the_dense_normal_equations() {
        let robot = biped_model::Robot::default_robot().expect("robot");
        let plant = balanced_plant(&robot, GroundChoice::RubberSole, 0.0).expect("plant");
        let p = StrideProblem::new(
            &plant.model,
            &plant.contact,
            &plant.target,
            5,
            10,
            [100.0; 6],
        )
        .expect("problem");
        let n = p.motion_unknowns();
        let m = p.samples();
        let z = vec![0.0; n];
        let mut w = StrideWork::new(p.model);
        let f: Vec<f64> = (0..m)
            .flat_map(|i| p.initial_forces(&z, i, &mut w))
            .collect();
        let rows = m * NR;
        let mut jz = vec![0.0; rows * n];
        let mut jf = vec![0.0; rows * NF];
        let mut r = vec![0.0; rows];
        for i in 0..m {
            let rows = SampleRows {
                r: &mut r[i * NR..(i + 1) * NR],
                jz: &mut jz[i * NR * n..(i + 1) * NR * n],
                jf: &mut jf[i * NR * NF..(i + 1) * NR * NF],
            };
            p.sample_jacobian(&z, &f[i * NF..(i + 1) * NF], i, &mut w, rows);
        }
        // Dense: J = [Jz | blockdiag(Jf_i)], (JᵀJ + λ diag + εI) δ = −Jᵀr.
        let nt = n + NF * m;
        let mut j = DMatrix::<f64>::zeros(rows, nt);
        for row in 0..rows {
            for c in 0..n {
                j[(row, c)] = jz[row * n + c];
            }
            let i = row / NR;
            for c in 0..NF {
                j[(row, n + i * NF + c)] = jf[row * NF + c];
            }
        }
        let (lambda, ridge) = (1e-2, 1e-6);
        let a = j.tr_mul(&j);
        let mut lhs = a.clone();
        for d in 0..nt {
            lhs[(d, d)] += lambda * a[(d, d)] + ridge;
        }
        let rv = DVector::from_column_slice(&r);
        let dense = lhs.cholesky().expect("pd").solve(&(-j.tr_mul(&rv)));
        let jzm = DMatrix::from_row_slice(rows, n, &jz);
        let blocks: Vec<Block> = (0..m).map(|i| sample_block(&jzm, &jf, &rv, i)).collect();
        let (dz, df) = trial_step(
            &jzm.tr_mul(&jzm),
            &jzm.tr_mul(&rv),
            &blocks,
            lambda,
            ridge,
            n,
        )
        .expect("step");
        // Both solve the same SPD system; they differ by round-off amplified by its
        // condition number (≈ 1e9 here): 1e-6 of the step's size.
        let scale = dense.amax();
        for c in 0..n {
            assert!(
                (dz[c] - dense[c]).abs() <= 1e-6 * scale,
                "z {c}: {} vs {}",
                dz[c],
                dense[c]
            );
        }
        for c in 0..NF * m {
            assert!((df[c] - dense[n + c]).abs() <= 1e-6 * scale, "f {c}");
        }
    }
}
