//! One sample's derivatives (module [`crate::stride::problem`]): the residuals r_i of sample
//! i depend on the motion only through that sample's kinematics x_i = (q, q̇, q̈) and on its
//! own eight sphere forces f_i, so
//!
//! ∂r_i/∂z = (∂r_i/∂x_i) (∂x_i/∂z),   x_i = Σ_d B^(d)(φ_i) z / T^d   (d = 0, 1, 2),
//!
//! with ∂r_i/∂x_i (NR × 27) and ∂r_i/∂f_i (NR × 8) central differences and ∂x_i/∂z the basis
//! rows. Q of eq. 3.26 is linear in q̈ and f (∂Q/∂q̈ = D(q), ∂Q/∂f = −J_GRFᵀ), so their
//! differences shift Q analytically and evaluate only the residual map
//! ([`StrideProblem::residuals_of`]); the q and q̇ columns re-evaluate the dynamics: 37
//! evaluations of eq. 3.26 per sample (71 before). Central differences, not the hinges'
//! one-sided slopes: a step that straddles the torque-limit or a contact kink sees half its
//! slope, as the committed plan's solve did (one-sided slopes led Levenberg–Marquardt to
//! another local minimum, 1.1° and 119 N from it). [`sample_block`] chains them through
//! the four local B-splines ([`crate::stride::bspline`]) into the sample's 44-column share
//! of the normal equations (module [`crate::stride::normal`]);
//! [`StrideProblem::sample_jacobian`] chains them through the dense interpolating basis,
//! the form the tests compare with finite differences of the whole residual.

use biped_dyn::NQ;
use nalgebra::{SMatrix, SVector};

use crate::stride::problem::{NF, NK, NR, SampleRows, StrideProblem, StrideWork};
use crate::stride::sample::sphere_forces_generalised;

/// Sample i's residuals and their derivatives in its kinematics and forces.
#[derive(Debug, Clone)]
pub struct SampleDerivs {
    /// r_i.
    pub r: [f64; NR],
    /// ∂r_i/∂x_i, x = (q, q̇, q̈).
    pub dx: [[f64; NK]; NR],
    /// ∂r_i/∂f_i.
    pub df: [[f64; NF]; NR],
}

impl StrideProblem<'_> {
    /// Sample `i`'s residuals and their derivatives at motion `z` with its forces `f`
    /// (length NF): central differences with steps 1e-7 (q), 1e-6 (q̇), 1e-4 (q̈), 1e-3 N (f),
    /// the last two through Q's linear dependence.
    pub fn sample_derivatives(
        &self,
        z: &[f64],
        f: &[f64],
        i: usize,
        w: &mut StrideWork,
    ) -> SampleDerivs {
        let x = self.kinematics_of(z, i);
        let mut d = SampleDerivs {
            r: [0.0; NR],
            dx: [[0.0; NK]; NR],
            df: [[0.0; NF]; NR],
        };
        let e = self.sample_residuals(i, w, &x, f, &mut d.r);
        let mut q = [0.0; NQ];
        q.copy_from_slice(&x[..NQ]);
        let mut rp = [0.0; NR];
        let mut rm = [0.0; NR];
        // q̈ and f first, while `w` holds the kinematics and D(q) of x: Q is linear in both,
        // Q(q̈ ± h e_c) = Q ± h D e_c and Q(f ± h e_c) = Q ∓ h J_GRFᵀ e_c, so their central
        // differences need only the residual map (the same differences as through the
        // dynamics, to round-off, the hinges' kinks included).
        for c in 0..NQ {
            let h = 1e-4;
            let (mut ep, mut em) = (e, e);
            for k in 0..NQ {
                let dk = w.data.d[k + NQ * c];
                ep.q_net[k] += h * dk;
                em.q_net[k] -= h * dk;
            }
            self.residuals_of(i, &ep, &q, f, &mut rp);
            self.residuals_of(i, &em, &q, f, &mut rm);
            for row in 0..NR {
                d.dx[row][2 * NQ + c] = (rp[row] - rm[row]) / (2.0 * h);
            }
        }
        let mut unit = [0.0; NF];
        let mut fp = [0.0; NF];
        for c in 0..NF {
            let h = 1e-3;
            unit.fill(0.0);
            unit[c] = 1.0;
            let g = sphere_forces_generalised(self.contact, self.model, &w.data, &unit);
            let (mut ep, mut em) = (e, e);
            for k in 0..NQ {
                ep.q_net[k] -= h * g[k];
                em.q_net[k] += h * g[k];
            }
            fp.copy_from_slice(f);
            fp[c] += h;
            self.residuals_of(i, &ep, &q, &fp, &mut rp);
            fp[c] -= 2.0 * h;
            self.residuals_of(i, &em, &q, &fp, &mut rm);
            for row in 0..NR {
                d.df[row][c] = (rp[row] - rm[row]) / (2.0 * h);
            }
        }
        // q and q̇: central differences through the dynamics (C(q, q̇) q̇ is quadratic and
        // the slip linear in q̇, so the q̇ columns are exact to round-off but for the kinks).
        for c in 0..2 * NQ {
            let h = if c < NQ { 1e-7 } else { 1e-6 };
            let mut xp = x;
            let mut xm = x;
            xp[c] += h;
            xm[c] -= h;
            self.sample_residuals(i, w, &xp, f, &mut rp);
            self.sample_residuals(i, w, &xm, f, &mut rm);
            for row in 0..NR {
                d.dx[row][c] = (rp[row] - rm[row]) / (2.0 * h);
            }
        }
        d
    }

    /// Sample `i`'s residuals into `r` (length NR), the Jacobian rows with respect to the
    /// motion unknowns into `jz` (NR × 9K, row-major, through the dense interpolating basis)
    /// and to its own forces into `jf` (NR × NF, row-major).
    pub fn sample_jacobian(
        &self,
        z: &[f64],
        f: &[f64],
        i: usize,
        w: &mut StrideWork,
        out: SampleRows<'_>,
    ) {
        let SampleRows { r, jz, jf } = out;
        let d = self.sample_derivatives(z, f, i, w);
        r.copy_from_slice(&d.r);
        for row in 0..NR {
            jf[row * NF..(row + 1) * NF].copy_from_slice(&d.df[row]);
        }
        let k = self.basis.knots;
        let (bv, bd, bdd) = self.basis.row(i);
        let inv = 1.0 / self.period_s;
        let n = self.motion_unknowns();
        for row in 0..NR {
            let a = &d.dx[row];
            let out = &mut jz[row * n..(row + 1) * n];
            for c in 0..NQ {
                let (a0, a1, a2) = (a[c], a[NQ + c] * inv, a[2 * NQ + c] * inv * inv);
                let o = &mut out[c * k..(c + 1) * k];
                if a0 == 0.0 && a1 == 0.0 && a2 == 0.0 {
                    o.fill(0.0);
                    continue;
                }
                for j in 0..k {
                    o[j] = a0 * bv[j] + a1 * bd[j] + a2 * bdd[j];
                }
            }
        }
    }
}

/// Coefficients one sample touches: four knots × nine coordinates.
pub const NL: usize = 4 * NQ;
/// Local unknowns of a sample: its coefficients and its forces.
pub const NA: usize = NL + NF;

type Local = SMatrix<f64, NA, NA>;

/// One sample's share: G = K_iᵀK_i and K_iᵀr_i with K_i = [J_c,i | J_f,i] (NR × 44),
/// and the knots of its four B-splines.
#[derive(Debug, Clone)]
pub struct SampleBlock {
    pub(crate) knots: [usize; 4],
    pub(crate) g: Local,
    pub(crate) v: SVector<f64, NA>,
}

impl SampleBlock {
    /// Global unknown of local column `p` (< NL).
    #[inline]
    pub(crate) fn global(&self, p: usize) -> usize {
        NQ * self.knots[p / NQ] + p % NQ
    }
}

/// Sample `i`'s block from its derivatives. With a = [∂r/∂x | ∂r/∂f] (NR × 35) and
/// M = aᵀa, aᵀr accumulated over each row's nonzeros (most rows touch one or a few of the
/// 35 inputs), K_i = a W with W the B-spline weights (three per coefficient: value, d/dt,
/// d²/dt² of its coordinate), so G = Wᵀ M W.
pub fn sample_block(p: &StrideProblem, d: &SampleDerivs, i: usize) -> SampleBlock {
    const NX: usize = 3 * NQ + NF;
    let mut m = [[0.0; NX]; NX];
    let mut ar = [0.0; NX];
    let mut nz = [0usize; NX];
    let mut val = [0.0; NX];
    for row in 0..NR {
        let mut n = 0;
        for (c, &v) in d.dx[row].iter().chain(&d.df[row]).enumerate() {
            if v != 0.0 {
                nz[n] = c;
                val[n] = v;
                n += 1;
            }
        }
        let r = d.r[row];
        for u in 0..n {
            let (cu, vu) = (nz[u], val[u]);
            ar[cu] += vu * r;
            for t in 0..=u {
                m[cu][nz[t]] += vu * val[t];
            }
        }
    }
    // Lower triangle (nz ascending) to full.
    for u in 0..NX {
        for t in 0..u {
            m[t][u] = m[u][t];
        }
    }
    let lb = &p.local;
    let wts = lb.weights(i);
    let inv = 1.0 / p.period_s;
    let scale = [1.0, inv, inv * inv];
    // W: local column (l, c) ← input (order d, coordinate c) with weight wts[d][l] / T^d.
    let w = |pl: usize, dd: usize| wts[dd][pl / NQ] * scale[dd];
    let mut g = Local::zeros();
    let mut v = SVector::<f64, NA>::zeros();
    for pl in 0..NL {
        let cp = pl % NQ;
        for dd in 0..3 {
            v[pl] += w(pl, dd) * ar[dd * NQ + cp];
        }
        for ql in 0..=pl {
            let cq = ql % NQ;
            let mut s = 0.0;
            for dp in 0..3 {
                let row = &m[dp * NQ + cp];
                let wp = w(pl, dp);
                for dq in 0..3 {
                    s += wp * row[dq * NQ + cq] * w(ql, dq);
                }
            }
            g[(pl, ql)] = s;
            g[(ql, pl)] = s;
        }
        for e in 0..NF {
            let mut s = 0.0;
            for dd in 0..3 {
                s += w(pl, dd) * m[dd * NQ + cp][3 * NQ + e];
            }
            g[(pl, NL + e)] = s;
            g[(NL + e, pl)] = s;
        }
    }
    for e in 0..NF {
        v[NL + e] = ar[3 * NQ + e];
        for e2 in 0..NF {
            g[(NL + e, NL + e2)] = m[3 * NQ + e][3 * NQ + e2];
        }
    }
    SampleBlock {
        knots: std::array::from_fn(|l| lb.knot(i, l)),
        g,
        v,
    }
}
