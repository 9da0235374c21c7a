//! The damped normal equations of the stride problem in B-spline coefficients, banded with
//! the periodic corner (modules [`crate::stride::bspline`], [`crate::stride::band`]).
//!
//! The Levenberg–Marquardt step of module [`crate::stride::solve`] is defined in the node
//! values z: (J_zᵀJ_z + λ diag(J_zᵀJ_z) + εI) δz + Σ_i B_z,i δf_i = −J_zᵀr, per sample
//! (C_i + λ diag C_i + εI) δf_i + B_z,iᵀ δz = −J_f,iᵀ r_i. With z = A c (per coordinate),
//! J_c = J_z A, and δz = A δc the same step reads
//!
//! (H + A(λ D_z + εI)A − Σ_i B_i C̃_i⁻¹ B_iᵀ) δc = −g + Σ_i B_i C̃_i⁻¹ g_f,i,
//! δf_i = −C̃_i⁻¹ (g_f,i + B_iᵀ δc),
//!
//! H = J_cᵀJ_c, g = J_cᵀr, B_i = J_c,iᵀJ_f,i, D_z = diag(A⁻¹ H A⁻¹): the forces eliminated
//! per sample (Schur complement, as in bundle adjustment), the same step as the dense
//! z-form to round-off. Sample i's rows touch four knots (36 coefficients), so H, the Schur
//! terms and A D A (two knots apart) couple knots at most three apart: an envelope Cholesky
//! of 9K unknowns. Ordering: coefficient (knot a, coordinate c) is unknown 9a + c.

use biped_dyn::NQ;
use rayon::prelude::*;

use crate::stride::band::Envelope;
use crate::stride::bspline::{LocalBasis, a_entry};
use crate::stride::jacobian::{NA, NL, SampleBlock};
use crate::stride::problem::NF;

/// L Lᵀ = C in place (lower triangle of `l`, its diagonal stored as 1 / L_rr); `false` if
/// C is not positive definite.
fn cholesky8(l: &mut [[f64; NF]; NF]) -> bool {
    for r in 0..NF {
        for c in 0..=r {
            let mut s = l[r][c];
            for k in 0..c {
                s -= l[r][k] * l[c][k];
            }
            if c == r {
                if !(s > 0.0 && s.is_finite()) {
                    return false;
                }
                l[r][r] = 1.0 / s.sqrt();
            } else {
                l[r][c] = s * l[c][c];
            }
        }
    }
    true
}

/// Solves L Lᵀ x = b in place (L from [`cholesky8`]).
fn solve8(l: &[[f64; NF]; NF], b: &mut [f64; NF]) {
    for r in 0..NF {
        let mut s = b[r];
        for k in 0..r {
            s -= l[r][k] * b[k];
        }
        b[r] = s * l[r][r];
    }
    for r in (0..NF).rev() {
        let mut s = b[r];
        for k in r + 1..NF {
            s -= l[k][r] * b[k];
        }
        b[r] = s * l[r][r];
    }
}

/// One sample's force elimination at a damping: X = C̃⁻¹B_iᵀ, C̃⁻¹g_f, B_i X, B_i C̃⁻¹g_f.
struct Elimination {
    /// Column p: C̃⁻¹ (column p of B_iᵀ).
    x: [[f64; NF]; NL],
    xg: [f64; NF],
    /// Lower triangle of B_i X, row-major.
    schur: [f64; NL * (NL + 1) / 2],
    rhs: [f64; NL],
}

/// The assembled motion part (H, g, D_z) and the per-sample blocks.
#[derive(Debug, Clone)]
pub struct Normal {
    knots: usize,
    h: Envelope,
    g: Vec<f64>,
    /// diag(J_zᵀJ_z), coordinate-major like z.
    dz: Vec<f64>,
    gradient_norm: f64,
    blocks: Vec<SampleBlock>,
}

/// The envelope of the normal matrix: knots coupled by a sample or by A D A.
fn envelope(knots: usize, blocks: &[SampleBlock]) -> Vec<usize> {
    let mut first_knot: Vec<usize> = (0..knots).collect();
    let mut couple = |a: usize, b: usize| {
        let (hi, lo) = (a.max(b), a.min(b));
        first_knot[hi] = first_knot[hi].min(lo);
    };
    for b in blocks {
        for &a in &b.knots {
            for &c in &b.knots {
                couple(a, c);
            }
        }
    }
    for j in 0..knots {
        for d in 1..=2 {
            couple(j, (j + d) % knots);
        }
    }
    (0..NQ * knots).map(|r| NQ * first_knot[r / NQ]).collect()
}

impl Normal {
    /// Sums the blocks in sample order.
    pub fn assemble(lb: &LocalBasis, blocks: Vec<SampleBlock>) -> Self {
        let knots = lb.knots;
        let n = NQ * knots;
        let mut h = Envelope::new(envelope(knots, &blocks));
        let mut g = vec![0.0; n];
        for b in &blocks {
            for p in 0..NL {
                let gp = b.global(p);
                g[gp] += b.v[p];
                for q in 0..NL {
                    let gq = b.global(q);
                    if gp >= gq {
                        h.add(gp, gq, b.g[(p, q)]);
                    }
                }
            }
        }
        // D_z: per coordinate c, diag(A⁻¹ H_cc A⁻¹), H_cc the K × K block of coordinate c.
        let mut dz = vec![0.0; n];
        for c in 0..NQ {
            for j in 0..knots {
                let mut s = 0.0;
                for a in 0..knots {
                    let (ra, ua) = (NQ * a + c, lb.ainv(j, a));
                    for b in h.first(ra) / NQ..=a {
                        let v = h.get(ra, NQ * b + c) * ua * lb.ainv(b, j);
                        s += if a == b { v } else { 2.0 * v };
                    }
                }
                dz[c * knots + j] = s;
            }
        }
        // ‖Jᵀr‖ in (z, f): J_zᵀr = A⁻¹ g per coordinate, J_f,iᵀr_i from the blocks.
        let mut g2 = 0.0;
        for c in 0..NQ {
            for j in 0..knots {
                let v: f64 = (0..knots).map(|a| lb.ainv(j, a) * g[NQ * a + c]).sum();
                g2 += v * v;
            }
        }
        for b in &blocks {
            g2 += b.v.fixed_rows::<NF>(NL).norm_squared();
        }
        Normal {
            knots,
            h,
            g,
            dz,
            gradient_norm: g2.sqrt(),
            blocks,
        }
    }

    /// The damped step (δz coordinate-major, δf sample-major) for `lambda` and `ridge`;
    /// `None` if a matrix is not positive definite. `s` is scratch from [`Normal::scratch`].
    pub fn step(&self, lambda: f64, ridge: f64, s: &mut Envelope) -> Option<(Vec<f64>, Vec<f64>)> {
        let k = self.knots;
        let n = NQ * k;
        // Per sample (in parallel, each its own entry): X = C̃⁻¹ B_iᵀ, C̃⁻¹ g_f, and the Schur
        // terms B_i X and B_i C̃⁻¹ g_f.
        let elim: Vec<Option<Elimination>> = self
            .blocks
            .par_iter()
            .map(|b| {
                let g = b.g.as_slice();
                // Column p of G (column-major), rows NL.. : column p of B_iᵀ.
                let bcol = |p: usize| -> &[f64] { &g[p * NA + NL..(p + 1) * NA] };
                let mut l = [[0.0; NF]; NF];
                for r in 0..NF {
                    l[r].copy_from_slice(&bcol(NL + r)[..NF]);
                    l[r][r] += lambda * l[r][r] + ridge;
                }
                if !cholesky8(&mut l) {
                    return None;
                }
                let mut x = [[0.0; NF]; NL];
                for p in 0..NL {
                    x[p].copy_from_slice(bcol(p));
                    solve8(&l, &mut x[p]);
                }
                let mut xg = [0.0; NF];
                xg.copy_from_slice(&b.v.as_slice()[NL..]);
                solve8(&l, &mut xg);
                // The lower triangle of B_i X (symmetric), row by row.
                let dot =
                    |u: &[f64], v: &[f64; NF]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
                let mut schur = [0.0; NL * (NL + 1) / 2];
                let mut rhs = [0.0; NL];
                let mut o = 0;
                for p in 0..NL {
                    let bp = bcol(p);
                    rhs[p] = dot(bp, &xg);
                    for q in 0..=p {
                        schur[o] = dot(bp, &x[q]);
                        o += 1;
                    }
                }
                Some(Elimination { x, xg, schur, rhs })
            })
            .collect();
        s.copy_from(&self.h);
        let mut rhs: Vec<f64> = self.g.iter().map(|v| -v).collect();
        // Sums in sample order: the same on any number of threads.
        for (b, e) in self.blocks.iter().zip(&elim) {
            let e = e.as_ref()?;
            let mut o = 0;
            for p in 0..NL {
                let gp = b.global(p);
                rhs[gp] += e.rhs[p];
                for q in 0..=p {
                    let gq = b.global(q);
                    let v = e.schur[o];
                    o += 1;
                    // Entry (p, q) and its mirror (q, p): the one in the lower triangle, both
                    // when two local columns share a global one (few knots).
                    if gp > gq {
                        s.add(gp, gq, -v);
                    } else if gq > gp {
                        s.add(gq, gp, -v);
                    } else {
                        s.add(gp, gq, if p == q { -v } else { -2.0 * v });
                    }
                }
            }
        }
        // A (λ D_z + ε) A per coordinate: knots up to two apart.
        for c in 0..NQ {
            for m in 0..k {
                let w = lambda * self.dz[c * k + m] + ridge;
                for a in [(m + k - 1) % k, m, (m + 1) % k] {
                    for b in [(m + k - 1) % k, m, (m + 1) % k] {
                        let (ga, gb) = (NQ * a + c, NQ * b + c);
                        if ga >= gb {
                            s.add(ga, gb, a_entry(a, m, k) * w * a_entry(m, b, k));
                        }
                    }
                }
            }
        }
        if !s.factor() {
            return None;
        }
        s.solve(&mut rhs);
        let mut dz = vec![0.0; n];
        for c in 0..NQ {
            for j in 0..k {
                let km = (j + k - 1) % k;
                let kp = (j + 1) % k;
                dz[c * k + j] = (rhs[NQ * km + c] + 4.0 * rhs[NQ * j + c] + rhs[NQ * kp + c]) / 6.0;
            }
        }
        let mut df = vec![0.0; NF * self.blocks.len()];
        for (i, (b, e)) in self.blocks.iter().zip(&elim).enumerate() {
            let (x, xg) = e.as_ref().map(|e| (&e.x, &e.xg))?;
            for d in 0..NF {
                let mut v = xg[d];
                for p in 0..NL {
                    v += x[p][d] * rhs[b.global(p)];
                }
                df[i * NF + d] = -v;
            }
        }
        Some((dz, df))
    }

    /// ‖Jᵀr‖ over the node values z and the forces f (the cost's gradient).
    pub fn gradient_norm(&self) -> f64 {
        self.gradient_norm
    }

    /// Scratch for [`Normal::step`] (the envelope of H).
    pub fn scratch(&self) -> Envelope {
        self.h.clone()
    }

    /// Blocks, in sample order.
    pub fn blocks(&self) -> &[SampleBlock] {
        &self.blocks
    }

    /// Order of the motion part, 9 K.
    pub fn order(&self) -> usize {
        NQ * self.knots
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::balance::{GroundChoice, balanced_plant};
    use crate::stride::problem::{NR, SampleRows, StrideProblem, StrideWork};
    use nalgebra::{DMatrix, DVector};

    /// The banded step in B-spline coefficients equals the step of the full normal equations
    /// in the node values and forces, built from the dense interpolating basis and solved
    /// densely (a second method), on a small problem near the human start.
    #[test]
    fn banded_step_equals_the_dense_normal_equations() {
        let robot = biped_model::Robot::default_robot().expect("robot");
        let plant = balanced_plant(&robot, GroundChoice::RubberSole, 0.0).expect("plant");
        for (knots, samples) in [(3usize, 6usize), (5, 10), (8, 24)] {
            let p = StrideProblem::new(
                &plant.model,
                &plant.contact,
                &plant.target,
                knots,
                samples,
                [100.0; 6],
            )
            .expect("problem");
            let n = p.motion_unknowns();
            let m = p.samples();
            let z: Vec<f64> = (0..n).map(|k| 1e-3 * (k as f64 * 0.37).sin()).collect();
            let mut w = StrideWork::new(p.model);
            let f: Vec<f64> = (0..m)
                .flat_map(|i| p.initial_forces(&z, i, &mut w))
                .collect();
            let rows = m * NR;
            let nt = n + NF * m;
            let mut j = DMatrix::<f64>::zeros(rows, nt);
            let mut r = vec![0.0; rows];
            let mut jz = vec![0.0; NR * n];
            let mut jf = vec![0.0; NR * NF];
            for i in 0..m {
                let out = SampleRows {
                    r: &mut r[i * NR..(i + 1) * NR],
                    jz: &mut jz,
                    jf: &mut jf,
                };
                p.sample_jacobian(&z, &f[i * NF..(i + 1) * NF], i, &mut w, out);
                for row in 0..NR {
                    for c in 0..n {
                        j[(i * NR + row, c)] = jz[row * n + c];
                    }
                    for c in 0..NF {
                        j[(i * NR + row, n + i * NF + c)] = jf[row * NF + c];
                    }
                }
            }
            let (lambda, ridge) = (1e-2, 1e-6);
            let a = j.tr_mul(&j);
            let mut lhs = a.clone();
            for d in 0..nt {
                lhs[(d, d)] += lambda * a[(d, d)] + ridge;
            }
            let rv = DVector::from_column_slice(&r);
            let grad = j.tr_mul(&rv);
            let dense = lhs.cholesky().expect("pd").solve(&(-&grad));
            let normal = crate::stride::solve::normal_at(&p, &z, &f);
            let mut s = normal.scratch();
            let (dz, df) = normal.step(lambda, ridge, &mut s).expect("step");
            // Both solve the same SPD system (condition ≈ 1e9): they agree to round-off
            // amplified by it, 1e-6 of the step's size.
            let scale = dense.amax();
            for c in 0..n {
                assert!(
                    (dz[c] - dense[c]).abs() <= 1e-6 * scale,
                    "K {knots} z {c}: {} vs {}",
                    dz[c],
                    dense[c]
                );
            }
            for c in 0..NF * m {
                assert!((df[c] - dense[n + c]).abs() <= 1e-6 * scale, "f {c}");
            }
            // The gradient norm is ‖Jᵀr‖ of the dense Jacobian.
            let g = grad.norm();
            assert!((normal.gradient_norm() - g).abs() <= 1e-9 * g, "{g}");
        }
    }
}
