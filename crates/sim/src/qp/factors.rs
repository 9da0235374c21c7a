//! The factors of the dual active-set method (Goldfarb & Idnani 1983, §3): J = L⁻ᵀQ and
//! the upper triangle R of Jᵀ N over the active normals N, with the Givens updates that add a
//! constraint (rotate J's trailing columns so that Jᵀn has one nonzero below R) and drop one
//! (restore R's triangle); and the primal and dual step directions z = J₂ d₂, r = R⁻¹ d₁.
//! As in Di Gaspero's QuadProg++ (`add_constraint`, `delete_constraint`).

// Index loops over rows and columns read like the algorithm's matrix notation.
#![allow(clippy::needless_range_loop)]

use super::QP_MAX_N;

/// Factors and iterates of one solve (kept off the heap).
pub(super) struct Factors {
    pub(super) j: [[f64; QP_MAX_N]; QP_MAX_N],
    pub(super) r: [[f64; QP_MAX_N]; QP_MAX_N],
    pub(super) r_norm: f64,
}

fn hypot(a: f64, b: f64) -> f64 {
    a.hypot(b)
}

impl Factors {
    /// d = Jᵀ n_p.
    pub(super) fn jt_times(&self, n: usize, np: &[f64; QP_MAX_N], d: &mut [f64; QP_MAX_N]) {
        for k in 0..n {
            let mut s = 0.0;
            for m in 0..n {
                s += self.j[m][k] * np[m];
            }
            d[k] = s;
        }
    }

    /// Primal step z = J₂ d₂ (columns iq… of J) and dual step r = R⁻¹ d₁.
    pub(super) fn steps(
        &self,
        n: usize,
        iq: usize,
        d: &[f64; QP_MAX_N],
        z: &mut [f64; QP_MAX_N],
        r: &mut [f64; QP_MAX_N],
    ) {
        for i in 0..n {
            let mut s = 0.0;
            for k in iq..n {
                s += self.j[i][k] * d[k];
            }
            z[i] = s;
        }
        for i in (0..iq).rev() {
            let mut s = d[i];
            for k in i + 1..iq {
                s -= self.r[i][k] * r[k];
            }
            r[i] = s / self.r[i][i];
        }
    }

    /// Brings d = Jᵀn into the form (d₁, ‖d₂‖, 0…) by Givens rotations of J's columns
    /// iq…n−1 and appends it as R's column iq; false if the constraint is dependent.
    pub(super) fn add(&mut self, n: usize, iq: &mut usize, d: &mut [f64; QP_MAX_N]) -> bool {
        for jj in ((*iq + 1)..n).rev() {
            let (mut cc, mut ss) = (d[jj - 1], d[jj]);
            let h = hypot(cc, ss);
            if h == 0.0 {
                continue;
            }
            d[jj] = 0.0;
            ss /= h;
            cc /= h;
            if cc < 0.0 {
                cc = -cc;
                ss = -ss;
                d[jj - 1] = -h;
            } else {
                d[jj - 1] = h;
            }
            let xny = ss / (1.0 + cc);
            for k in 0..n {
                let t1 = self.j[k][jj - 1];
                let t2 = self.j[k][jj];
                self.j[k][jj - 1] = t1 * cc + t2 * ss;
                self.j[k][jj] = xny * (t1 + self.j[k][jj - 1]) - t2;
            }
        }
        *iq += 1;
        for i in 0..*iq {
            self.r[i][*iq - 1] = d[i];
        }
        if d[*iq - 1].abs() <= f64::EPSILON * self.r_norm {
            return false;
        }
        self.r_norm = self.r_norm.max(d[*iq - 1].abs());
        true
    }

    /// Removes the active constraint at position `qq` (the entering one at `iq` moves down
    /// with the rest) and restores R's triangle by Givens rotations.
    pub(super) fn delete(
        &mut self,
        n: usize,
        iq: &mut usize,
        qq: usize,
        active: &mut [usize; QP_MAX_N + 1],
        u: &mut [f64; QP_MAX_N + 1],
    ) {
        for i in qq..*iq - 1 {
            active[i] = active[i + 1];
            u[i] = u[i + 1];
            for k in 0..n {
                self.r[k][i] = self.r[k][i + 1];
            }
        }
        active[*iq - 1] = active[*iq];
        u[*iq - 1] = u[*iq];
        active[*iq] = 0;
        u[*iq] = 0.0;
        for k in 0..*iq {
            self.r[k][*iq - 1] = 0.0;
        }
        *iq -= 1;
        for jj in qq..*iq {
            let (mut cc, mut ss) = (self.r[jj][jj], self.r[jj + 1][jj]);
            let h = hypot(cc, ss);
            if h == 0.0 {
                continue;
            }
            cc /= h;
            ss /= h;
            self.r[jj + 1][jj] = 0.0;
            if cc < 0.0 {
                self.r[jj][jj] = -h;
                cc = -cc;
                ss = -ss;
            } else {
                self.r[jj][jj] = h;
            }
            let xny = ss / (1.0 + cc);
            for k in jj + 1..*iq {
                let t1 = self.r[jj][k];
                let t2 = self.r[jj + 1][k];
                self.r[jj][k] = t1 * cc + t2 * ss;
                self.r[jj + 1][k] = xny * (t1 + self.r[jj][k]) - t2;
            }
            for k in 0..n {
                let t1 = self.j[k][jj];
                let t2 = self.j[k][jj + 1];
                self.j[k][jj] = t1 * cc + t2 * ss;
                self.j[k][jj + 1] = xny * (self.j[k][jj] + t1) - t2;
            }
        }
    }
}
