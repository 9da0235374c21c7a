//! The periodic stride closest to the human that this robot's dynamics agree with (issue 10:
//! "where the scaled human motion is not dynamically consistent for this robot, make it
//! consistent first"), posed as a least-squares problem over one stride.
//!
//! **Motion.** The scaled human reference (joints; x and pitch of the pelvis; the hip height
//! at which the feet touch, module [`crate::target`]) plus a periodic correction
//! Δ_k(φ) = Σ_j B_j(φ) z_kj on every coordinate k of eq. 3.1 (module
//! [`crate::stride::basis`]), so q, q̇, q̈ are known in closed form at M sample phases.
//!
//! **Contact forces as unknowns** (rigid ground, as in direct collocation of walking,
//! e.g. Posa, Cantu & Tedrake 2014, *IJRR* 33:69): at each sample each of the four spheres
//! carries a normal force f_n and a tangential force f_t at its lowest point. The net
//! generalised force the motion needs is
//!
//! Q = D(q) q̈ + C(q, q̇) q̇ + G(q) − Σ_s J_sᵀ (f_n,s n + f_t,s t)        (report eq. 3.26),
//!
//! whose first three rows (x_UB, y_UB, q_UB) must vanish (nothing acts on the trunk) and
//! whose last six are the joint torques.
//!
//! **Residuals per sample** (scaled so one unit of each is "equally bad"):
//! - base: Q_0..2 / (`base_force_n`, `base_force_n`, `base_moment_nm`) · `w_base`;
//! - torque limit: max(0, |τ_j| − margin·limit_j) per N·m · `w_limit`; effort τ_j/`effort_nm`;
//! - tracking: (q_j − q_human,j)/`joint_rad`, trunk pitch deviation/`pitch_rad`;
//! - per sphere, the contact conditions as penalties (complementarity relaxed, weight
//!   `w_contact`, raised with `w_base`): gap·f_n (a force only on the ground), slip·f_n (no
//!   sliding under load), max(0, −f_n) (the ground only pushes), max(0, |f_t| − μ f_n)
//!   (Coulomb cone), max(0, −gap) (no penetration), and a small ridge on f_n, f_t (the
//!   least force among statically indeterminate splits between heel and toe).

use biped_contact::ContactModel;
use biped_dyn::{Model, NQ};

use crate::error::SimError;
use crate::pd::NJOINT;
use crate::stride::basis::Basis;
use crate::stride::bspline::LocalBasis;
pub use crate::stride::sample::{SampleEval, SampleRows, StrideWeights, StrideWork, eval_sample};
use crate::target::Target;

/// Contact-force unknowns per sample (f_n, f_t for four spheres).
pub const NF: usize = 8;

/// Residuals per sample: 3 base + 6 limit + 6 effort + 6 joints + 1 pitch + 4 × 7 contact.
pub const NR: usize = 3 + 3 * NJOINT + 1 + 4 * 7;

/// Kinematic inputs of a sample: q, q̇, q̈.
pub const NK: usize = 3 * NQ;

/// The stride problem of a robot on a ground, tracking its scaled human reference.
#[derive(Debug, Clone)]
pub struct StrideProblem<'a> {
    /// Dynamics.
    pub model: &'a Model,
    /// Contact geometry (spheres, ground).
    pub contact: &'a ContactModel,
    /// The human reference with the touch-height trunk path.
    pub target: &'a Target,
    /// Correction basis (node values).
    pub basis: Basis,
    /// The same splines in local B-splines (the solver's banded form).
    pub local: LocalBasis,
    /// Torque limit per joint, N·m.
    pub limit_nm: [f64; NJOINT],
    /// Scales and weights.
    pub weights: StrideWeights,
    /// Stride time T, s.
    pub period_s: f64,
    base: Vec<([f64; NQ], [f64; NQ], [f64; NQ])>,
    human: Vec<([f64; NJOINT], f64)>,
}

impl<'a> StrideProblem<'a> {
    /// The problem with `knots` knots per coordinate and `samples` samples per stride.
    pub fn new(
        model: &'a Model,
        contact: &'a ContactModel,
        target: &'a Target,
        knots: usize,
        samples: usize,
        limit_nm: [f64; NJOINT],
    ) -> Result<Self, SimError> {
        crate::pd::validate_torque_limits(&limit_nm)?;
        let basis = Basis::new(knots, samples)?;
        let local = LocalBasis::new(knots, samples)?;
        let period_s = target.reference().stride_time_s();
        // The start is the periodic spline through the reference at the M samples (x as
        // its deviation from v t), so that with M a multiple of K the whole motion is the
        // M-node spline through its own sample values (nested cubic-spline spaces): the
        // plan's nodes then reproduce the solved motion exactly.
        if !samples.is_multiple_of(knots) {
            return Err(SimError::BadSetting {
                field: "stride.samples".into(),
                message: format!("must be a multiple of the knots ({knots}), got {samples}"),
            });
        }
        let speed = target.reference().speed_mps();
        let raw: Vec<[f64; NQ]> = (0..samples)
            .map(|i| {
                let t = period_s * i as f64 / samples as f64;
                let (mut q, _) = target.state(t);
                q[0] -= speed * t;
                q
            })
            .collect();
        let splines = (0..NQ)
            .map(|c| biped_gait::PeriodicSpline::new(&raw.iter().map(|q| q[c]).collect::<Vec<_>>()))
            .collect::<Result<Vec<_>, _>>()?;
        let inv = 1.0 / period_s;
        let base: Vec<_> = (0..samples)
            .map(|i| {
                let mut q = [0.0; NQ];
                let mut qd = [0.0; NQ];
                let mut qdd = [0.0; NQ];
                for c in 0..NQ {
                    let [v, d, dd] = splines[c].eval(i as f64 / samples as f64);
                    q[c] = v;
                    qd[c] = d * inv;
                    qdd[c] = dd * inv * inv;
                }
                q[0] += speed * period_s * i as f64 / samples as f64;
                qd[0] += speed;
                (q, qd, qdd)
            })
            .collect();
        let human = raw
            .iter()
            .map(|q| {
                let mut j = [0.0; NJOINT];
                j.copy_from_slice(&q[3..]);
                (j, q[2])
            })
            .collect();
        Ok(StrideProblem {
            model,
            contact,
            target,
            basis,
            local,
            limit_nm,
            weights: StrideWeights::default(),
            period_s,
            base,
            human,
        })
    }

    /// Number of motion unknowns, 9 K.
    pub fn motion_unknowns(&self) -> usize {
        NQ * self.basis.knots
    }

    /// Number of samples M.
    pub fn samples(&self) -> usize {
        self.basis.samples
    }

    /// Time of sample `i`, s.
    pub fn sample_time_s(&self, i: usize) -> f64 {
        self.period_s * i as f64 / self.basis.samples as f64
    }

    /// The human joint angles and trunk pitch at sample `i` (the tracking targets).
    pub fn human(&self, i: usize) -> ([f64; NJOINT], f64) {
        self.human[i]
    }

    /// (q, q̇, q̈) at sample `i` for the correction `z` (length 9 K, coordinate-major).
    pub fn state(&self, z: &[f64], i: usize) -> ([f64; NQ], [f64; NQ], [f64; NQ]) {
        let k = self.basis.knots;
        let (bv, bd, bdd) = self.basis.row(i);
        let (mut q, mut qd, mut qdd) = self.base[i];
        let inv = 1.0 / self.period_s;
        for c in 0..NQ {
            let zc = &z[c * k..(c + 1) * k];
            let (mut v, mut d, mut dd) = (0.0, 0.0, 0.0);
            for j in 0..k {
                v += bv[j] * zc[j];
                d += bd[j] * zc[j];
                dd += bdd[j] * zc[j];
            }
            q[c] += v;
            qd[c] += d * inv;
            qdd[c] += dd * inv * inv;
        }
        (q, qd, qdd)
    }

    /// Residuals of sample `i` for its kinematics `x` = (q, q̇, q̈) and forces `f`.
    pub fn sample_residuals(
        &self,
        i: usize,
        w: &mut StrideWork,
        x: &[f64; NK],
        f: &[f64],
        r: &mut [f64],
    ) -> SampleEval {
        let mut q = [0.0; NQ];
        let mut qd = [0.0; NQ];
        let mut qdd = [0.0; NQ];
        q.copy_from_slice(&x[..NQ]);
        qd.copy_from_slice(&x[NQ..2 * NQ]);
        qdd.copy_from_slice(&x[2 * NQ..]);
        let e = eval_sample(self.model, self.contact, w, &q, &qd, &qdd, f);
        self.residuals_of(i, &e, &q, f, r);
        e
    }

    /// Residuals of sample `i` from its evaluation `e` (Q, gaps, slips), coordinates `q` and
    /// forces `f`: the map after the dynamics.
    pub fn residuals_of(&self, i: usize, e: &SampleEval, q: &[f64; NQ], f: &[f64], r: &mut [f64]) {
        let wt = &self.weights;
        let scale = [wt.base_force_n, wt.base_force_n, wt.base_moment_nm];
        for a in 0..3 {
            r[a] = wt.w_base * e.q_net[a] / scale[a];
        }
        let (hj, hp) = self.human[i];
        for j in 0..NJOINT {
            let tau = e.q_net[3 + j];
            let lim = wt.limit_margin * self.limit_nm[j];
            r[3 + j] = wt.w_limit * (tau.abs() - lim).max(0.0);
            r[3 + NJOINT + j] = tau / wt.effort_nm;
            r[3 + 2 * NJOINT + j] = (q[3 + j] - hj[j]) / wt.joint_rad;
        }
        r[3 + 3 * NJOINT] = (q[2] - hp) / wt.pitch_rad;
        let c0 = 4 + 3 * NJOINT;
        let wc = wt.w_contact;
        for s in 0..4 {
            let (fnn, ft) = (f[2 * s], f[2 * s + 1]);
            let o = &mut r[c0 + 7 * s..c0 + 7 * (s + 1)];
            let fs = fnn / wt.force_n;
            o[0] = wc * fs * e.gap_m[s] / wt.gap_m;
            o[1] = wc * fs * e.slip_mps[s] / wt.slip_mps;
            o[2] = wc * 10.0 * (-fnn).max(0.0) / wt.force_n;
            o[3] = wc * 10.0 * (ft.abs() - wt.mu * fnn).max(0.0) / wt.force_n;
            o[4] = wc * (-e.gap_m[s]).max(0.0) / wt.gap_m;
            o[5] = fnn / wt.ridge_force_n;
            o[6] = ft / wt.ridge_force_n;
        }
    }

    /// The kinematics (q, q̇, q̈) of sample `i` as one array.
    pub fn kinematics_of(&self, z: &[f64], i: usize) -> [f64; NK] {
        let (q, qd, qdd) = self.state(z, i);
        let mut x = [0.0; NK];
        x[..NQ].copy_from_slice(&q);
        x[NQ..2 * NQ].copy_from_slice(&qd);
        x[2 * NQ..].copy_from_slice(&qdd);
        x
    }

    /// A first guess of the sphere forces at sample `i` for motion `z`: the weight shared
    /// among the spheres within 5 mm of the ground, more to the lower ones.
    pub fn initial_forces(&self, z: &[f64], i: usize, w: &mut StrideWork) -> [f64; NF] {
        let x = self.kinematics_of(z, i);
        let mut q = [0.0; NQ];
        q.copy_from_slice(&x[..NQ]);
        let e = eval_sample(
            self.model,
            self.contact,
            w,
            &q,
            &[0.0; NQ],
            &[0.0; NQ],
            &[0.0; NF],
        );
        let wgt: Vec<f64> = e
            .gap_m
            .iter()
            .map(|g| (5e-3 - g.max(0.0)).max(0.0))
            .collect();
        let sum: f64 = wgt.iter().sum();
        let mut f = [0.0; NF];
        if sum > 0.0 {
            let weight = self.model.total_mass_kg * self.model.gravity_mps2;
            for s in 0..4 {
                f[2 * s] = weight * wgt[s] / sum;
            }
        }
        f
    }
}
