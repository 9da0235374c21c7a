//! The consistent stride as a reference: the nine coordinates of eq. 3.1 at N uniform phases
//! of one stride (x as its deviation from v·t), each through a C² periodic spline, with the
//! human stride time, speed and left-heel-strike phase, and the planned sphere forces at
//! the nodes. Built by [`crate::stride::plan_stride`] (module [`crate::stride::solve`]);
//! checked by [`StridePlan::check`], which recomputes the net trunk force
//! Q_0..2 = [D q̈ + C q̇ + G − J_GRFᵀ F]_0..2 (report eq. 3.26) from the plan's *own* splines
//! (their derivatives differ from the solver's basis: a second evaluation, not the solver's).

use biped_contact::ContactModel;
use biped_dyn::{Model, NQ};
use biped_gait::PeriodicSpline;
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::pd::NJOINT;
use crate::stride::problem::{NF, SampleEval, StrideWork, eval_sample};

/// The planned stride.
#[derive(Debug, Clone, PartialEq)]
pub struct StridePlan {
    /// Stride time T, s.
    pub period_s: f64,
    /// Mean speed v, m/s (x = v t + x_dev(t/T)).
    pub speed_mps: f64,
    /// Left heel strike as a share of the stride (of the human reference).
    pub left_phase: f64,
    nodes: Vec<Vec<f64>>,
    forces: Vec<[f64; NF]>,
    splines: Vec<PeriodicSpline>,
}

/// The plan as a file: nodes per coordinate.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanFile {
    /// Stride time, s.
    pub period_s: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Left heel-strike phase.
    pub left_phase: f64,
    /// Nodes of x_dev, y_UB, q_UB and the six joints at phases i/N (m, rad).
    pub nodes: Vec<Vec<f64>>,
    /// Planned sphere forces at the nodes, N: (f_n, f_t) of right heel, right toe, left
    /// heel, left toe.
    pub forces_n: Vec<[f64; NF]>,
}

/// The plan's consistency, recomputed from its splines and forces at its nodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanCheck {
    /// RMS of the trunk force x, y (N) and moment (N·m) the plan still needs.
    pub base_residual_rms: [f64; 3],
    /// Largest of each.
    pub base_residual_peak: [f64; 3],
    /// Largest joint torque per joint, N·m.
    pub torque_peak_nm: [f64; NJOINT],
    /// Largest gap (mm) of a sphere carrying more than 50 N.
    pub loaded_gap_mm: f64,
    /// Deepest penetration of any sphere, mm.
    pub penetration_mm: f64,
    /// Fastest slip (m/s) of a sphere carrying more than 50 N.
    pub loaded_slip_mps: f64,
    /// Most negative normal force, N.
    pub min_normal_n: f64,
    /// Largest |f_t| / f_n of a sphere carrying more than 50 N.
    pub max_friction_ratio: f64,
}

impl StridePlan {
    /// From a file's contents; checks every number.
    pub fn from_file(f: &PlanFile) -> Result<Self, SimError> {
        let bad = |m: String| SimError::BadSetting {
            field: "stride_plan".into(),
            message: m,
        };
        if !(f.period_s.is_finite() && (1e-2..=100.0).contains(&f.period_s)) {
            return Err(bad(format!(
                "period_s must be in [0.01, 100] s, got {}",
                f.period_s
            )));
        }
        if !(f.speed_mps.is_finite() && f.speed_mps.abs() <= 100.0) {
            return Err(bad(format!(
                "speed_mps must be within ±100 m/s, got {}",
                f.speed_mps
            )));
        }
        if !(f.left_phase.is_finite() && (0.0..1.0).contains(&f.left_phase)) {
            return Err(bad(format!(
                "left_phase must be in [0, 1), got {}",
                f.left_phase
            )));
        }
        if f.nodes.len() != NQ {
            return Err(bad(format!(
                "nodes: need {NQ} coordinates, got {}",
                f.nodes.len()
            )));
        }
        let m = f.nodes[0].len();
        if f.nodes.iter().any(|n| n.len() != m) || f.forces_n.len() != m {
            return Err(bad(format!(
                "nodes and forces_n must all have the same length ({m})"
            )));
        }
        if f.forces_n.iter().flatten().any(|v| !v.is_finite()) {
            return Err(bad("forces_n: every value must be finite".into()));
        }
        let splines = f
            .nodes
            .iter()
            .map(|n| PeriodicSpline::new(n))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(StridePlan {
            period_s: f.period_s,
            speed_mps: f.speed_mps,
            left_phase: f.left_phase,
            nodes: f.nodes.clone(),
            forces: f.forces_n.clone(),
            splines,
        })
    }

    /// The file form.
    pub fn to_file(&self) -> PlanFile {
        PlanFile {
            period_s: self.period_s,
            speed_mps: self.speed_mps,
            left_phase: self.left_phase,
            nodes: self.nodes.clone(),
            forces_n: self.forces.clone(),
        }
    }

    /// Number of nodes per coordinate.
    pub fn node_count(&self) -> usize {
        self.forces.len()
    }

    /// Planned sphere forces at node `i`.
    pub fn forces_at(&self, i: usize) -> &[f64; NF] {
        &self.forces[i]
    }

    /// Planned sphere forces at clock `t`, linear between the nodes (periodic).
    pub fn forces(&self, t: f64) -> [f64; NF] {
        let m = self.forces.len();
        let x = (t / self.period_s).rem_euclid(1.0) * m as f64;
        let i = (x.floor() as usize).min(m - 1);
        let u = x - i as f64;
        let (a, b) = (&self.forces[i], &self.forces[(i + 1) % m]);
        std::array::from_fn(|k| a[k] * (1.0 - u) + b[k] * u)
    }

    /// Value and time derivatives of coordinate `c` at clock `t` (x as its deviation).
    #[inline]
    fn coordinate(&self, c: usize, t: f64) -> [f64; 3] {
        let inv = 1.0 / self.period_s;
        let [v, d, dd] = self.splines[c].eval(t * inv);
        [v, d * inv, dd * inv * inv]
    }

    /// q, q̇, q̈ of all nine coordinates at clock `t` (s; 0 = right heel strike).
    #[inline]
    pub fn state(&self, t: f64) -> ([f64; NQ], [f64; NQ], [f64; NQ]) {
        let mut q = [0.0; NQ];
        let mut qd = [0.0; NQ];
        let mut qdd = [0.0; NQ];
        for c in 0..NQ {
            [q[c], qd[c], qdd[c]] = self.coordinate(c, t);
        }
        q[0] += self.speed_mps * t;
        qd[0] += self.speed_mps;
        (q, qd, qdd)
    }

    /// The six joints' q, q̇, q̈ at clock `t`.
    #[inline]
    pub fn joints(&self, t: f64) -> ([f64; NJOINT], [f64; NJOINT], [f64; NJOINT]) {
        let mut q = [0.0; NJOINT];
        let mut qd = [0.0; NJOINT];
        let mut qdd = [0.0; NJOINT];
        for j in 0..NJOINT {
            [q[j], qd[j], qdd[j]] = self.coordinate(3 + j, t);
        }
        (q, qd, qdd)
    }

    /// Trunk pitch and its two derivatives at clock `t`.
    #[inline]
    pub fn pitch(&self, t: f64) -> [f64; 3] {
        self.coordinate(2, t)
    }

    /// Each node's evaluation (net generalised force, sphere gaps and slips), recomputed from
    /// the plan's splines and forces.
    fn evaluations(&self, model: &Model, contact: &ContactModel) -> Vec<SampleEval> {
        let mut w = StrideWork::new(model);
        let m = self.node_count();
        (0..m)
            .map(|i| {
                let (q, qd, qdd) = self.state(self.period_s * i as f64 / m as f64);
                eval_sample(model, contact, &mut w, &q, &qd, &qdd, &self.forces[i])
            })
            .collect()
    }

    /// The net generalised force Q (trunk rows, then the six joint torques) at every node.
    pub fn net_forces(&self, model: &Model, contact: &ContactModel) -> Vec<[f64; NQ]> {
        self.evaluations(model, contact)
            .iter()
            .map(|e| e.q_net)
            .collect()
    }

    /// The plan's consistency at its nodes, from its own splines and forces.
    pub fn check(&self, model: &Model, contact: &ContactModel) -> PlanCheck {
        let evals = self.evaluations(model, contact);
        let m = evals.len();
        let mut sum = [0.0; 3];
        let mut c = PlanCheck {
            base_residual_rms: [0.0; 3],
            base_residual_peak: [0.0; 3],
            torque_peak_nm: [0.0; NJOINT],
            loaded_gap_mm: 0.0,
            penetration_mm: 0.0,
            loaded_slip_mps: 0.0,
            min_normal_n: 0.0,
            max_friction_ratio: 0.0,
        };
        for (e, f) in evals.iter().zip(&self.forces) {
            for a in 0..3 {
                sum[a] += e.q_net[a] * e.q_net[a];
                c.base_residual_peak[a] = c.base_residual_peak[a].max(e.q_net[a].abs());
            }
            for j in 0..NJOINT {
                c.torque_peak_nm[j] = c.torque_peak_nm[j].max(e.q_net[3 + j].abs());
            }
            for s in 0..4 {
                let (fnn, ft) = (f[2 * s], f[2 * s + 1]);
                c.penetration_mm = c.penetration_mm.max(-1e3 * e.gap_m[s]);
                c.min_normal_n = c.min_normal_n.min(fnn);
                if fnn > 50.0 {
                    c.loaded_gap_mm = c.loaded_gap_mm.max(1e3 * e.gap_m[s]);
                    c.loaded_slip_mps = c.loaded_slip_mps.max(e.slip_mps[s].abs());
                    c.max_friction_ratio = c.max_friction_ratio.max(ft.abs() / fnn);
                }
            }
        }
        c.base_residual_rms = sum.map(|s| (s / m as f64).sqrt());
        c
    }
}
