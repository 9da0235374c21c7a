//! The time series of a balanced walk, every `every` steps, as a `biped-gait` [`Table`]:
//! q, q̇, q̈ (eq. 3.1), the re-phased human reference (six joints and trunk pitch), the
//! commanded torques and the unconstrained demand, per foot the ground force (x, y) and
//! centre of pressure, the stance leg and the reference phase. The column names are the
//! ones `sizing --motion` reads (documented in `docs/walking.md`).

use biped_dyn::COORD_NAMES;
use biped_gait::{ColumnKind, Table};

use crate::balance::control::{BalanceStep, Walker, WalkerState};
use crate::balance::run::StepObserver;
use crate::error::SimError;
use crate::ground::feet_forces;
use crate::pd::{JOINT_NAMES, NJOINT};
use crate::plant::Workspace;

const NCOL: usize = 27 + NJOINT + 1 + 2 * NJOINT + 6 + 2;

/// Records every `every`-th step of a balanced walk.
#[derive(Debug, Clone)]
pub struct BalanceRecorder {
    every: u64,
    count: u64,
    prev: Option<WalkerState>,
    time: Vec<f64>,
    cols: Vec<Vec<f64>>,
}

impl BalanceRecorder {
    /// A recorder of every `every` (≥ 1) steps, starting at `start` (the walk's first state).
    pub fn new(every: u64, start: &WalkerState) -> Self {
        BalanceRecorder {
            every: every.max(1),
            count: 0,
            prev: Some(*start),
            time: Vec::new(),
            cols: vec![Vec::new(); NCOL],
        }
    }

    /// Column names after `time`, with their kinds.
    pub fn columns() -> Vec<(String, ColumnKind)> {
        use ColumnKind::{Angle, Other, Translation};
        let mut v = Vec::with_capacity(NCOL);
        for (i, n) in COORD_NAMES.iter().enumerate() {
            v.push((n.to_string(), if i < 2 { Translation } else { Angle }));
        }
        for (i, n) in COORD_NAMES.iter().enumerate() {
            v.push((format!("{n}_dot"), if i < 2 { Other } else { Angle }));
        }
        for (i, n) in COORD_NAMES.iter().enumerate() {
            v.push((format!("{n}_ddot"), if i < 2 { Other } else { Angle }));
        }
        for n in JOINT_NAMES {
            v.push((format!("ref_{n}"), Angle));
        }
        v.push(("ref_q_UB".into(), Angle));
        for n in JOINT_NAMES {
            v.push((format!("tau_{n}_Nm"), Other));
        }
        for n in JOINT_NAMES {
            v.push((format!("demand_{n}_Nm"), Other));
        }
        for f in ["r", "l"] {
            v.push((format!("grf_{f}_x_N"), Other));
            v.push((format!("grf_{f}_y_N"), Other));
            v.push((format!("cop_{f}_x_m"), Other));
        }
        v.push(("stance_leg".into(), Other));
        v.push(("phase".into(), Other));
        debug_assert_eq!(v.len(), NCOL);
        v
    }

    /// The recording as a table.
    pub fn to_table(&self, origin: &str) -> Result<Table, SimError> {
        let mut t = Table::new(origin, self.time.clone())?;
        for ((name, kind), col) in Self::columns().into_iter().zip(&self.cols) {
            t.push_kind(&name, kind, col.clone())?;
        }
        Ok(t)
    }

    /// Rows recorded.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

impl StepObserver for BalanceRecorder {
    fn on_step(&mut self, w: &Walker, s: &WalkerState, info: &BalanceStep, ws: &Workspace) {
        // A row holds the state at the *start* of a step with what that step applied (its
        // torques, contact forces and accelerations q̈ = ws.data.qdd, evaluated there), so
        // that D(q) q̈ + C q̇ + G = τ + J_GRFᵀ F holds row by row.
        let Some(prev) = self.prev.replace(*s) else {
            return;
        };
        self.count += 1;
        let st = &prev.dyn_state;
        let qdd = ws.data.qdd;
        if !(self.count - 1).is_multiple_of(self.every) {
            return;
        }
        let feet = feet_forces(&ws.contact);
        let mut row = [0.0; NCOL];
        row[..9].copy_from_slice(&st.q);
        row[9..18].copy_from_slice(&st.qd);
        row[18..27].copy_from_slice(&qdd);
        row[27..33].copy_from_slice(&info.q_ref);
        row[33] = info.pitch_ref;
        row[34..40].copy_from_slice(&info.alloc.tau);
        row[40..46].copy_from_slice(&info.alloc.demand);
        for k in 0..2 {
            row[46 + 3 * k] = feet.grf[k][0];
            row[47 + 3 * k] = feet.grf[k][1];
            row[48 + 3 * k] = feet.cop_x[k];
        }
        row[52] = prev.stance as f64;
        row[53] = (prev.clock_s / w.stride_time_s()).rem_euclid(1.0);
        self.time.push(st.t);
        for (c, v) in self.cols.iter_mut().zip(row) {
            c.push(v);
        }
    }
}
