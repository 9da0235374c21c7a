//! The time series of a walk, sampled every `every` live steps: time, q and q̇ (eq. 3.1),
//! the joint and trunk reference, the joint torques, the residuals, the gains in force and
//! which particle applied them, and the GRF and CoP of each foot — as a `biped-gait`
//! [`Table`] (angles tagged so that `.sto` files write them in degrees).

use biped_dyn::COORD_NAMES;
use biped_gait::{ColumnKind, Table};

use crate::error::SimError;
use crate::ground::feet_forces;
use crate::pd::{Gains, JOINT_NAMES, NGAIN, NJOINT};
use crate::plant::{SimState, StepInfo, Workspace};
use crate::schedule::{Observer, Slot};
use crate::target::Target;

/// Number of recorded columns besides time.
const NCOL: usize = 9 + 9 + 3 + NJOINT + 3 + NJOINT + NJOINT + 3 + NGAIN + 2 + 6;

/// Records every `every`-th live step.
#[derive(Debug, Clone)]
pub struct Recorder<'a> {
    target: &'a Target,
    every: u64,
    count: u64,
    time: Vec<f64>,
    cols: Vec<Vec<f64>>,
}

impl<'a> Recorder<'a> {
    /// A recorder sampling every `every` (≥ 1) steps, with the trunk reference of `target`.
    pub fn new(target: &'a Target, every: u64) -> Self {
        Recorder {
            target,
            every: every.max(1),
            count: 0,
            time: Vec::new(),
            cols: vec![Vec::new(); NCOL],
        }
    }

    /// Number of rows recorded.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Column names in order (after `time`) with their kinds.
    pub fn columns() -> Vec<(String, ColumnKind)> {
        use ColumnKind::{Angle, Other, Translation};
        let mut v = Vec::with_capacity(NCOL);
        for (i, n) in COORD_NAMES.iter().enumerate() {
            v.push((n.to_string(), if i < 2 { Translation } else { Angle }));
        }
        for (i, n) in COORD_NAMES.iter().enumerate() {
            v.push((format!("{n}_dot"), if i < 2 { Other } else { Angle }));
        }
        v.push(("ref_x_UB".into(), Translation));
        v.push(("ref_y_UB".into(), Translation));
        v.push(("ref_q_UB".into(), Angle));
        for n in JOINT_NAMES {
            v.push((format!("ref_{n}"), Angle));
        }
        v.push(("ref_x_UB_dot".into(), Other));
        v.push(("ref_y_UB_dot".into(), Other));
        v.push(("ref_q_UB_dot".into(), Angle));
        for n in JOINT_NAMES {
            v.push((format!("ref_{n}_dot"), Angle));
        }
        for n in JOINT_NAMES {
            v.push((format!("tau_{n}_Nm"), Other));
        }
        for n in ["residual_x_N", "residual_y_N", "residual_pitch_Nm"] {
            v.push((n.into(), Other));
        }
        for n in JOINT_NAMES {
            v.push((format!("kp_{n}"), Other));
        }
        for n in JOINT_NAMES {
            v.push((format!("kd_{n}"), Other));
        }
        v.push(("iteration".into(), Other));
        v.push(("particle".into(), Other));
        for f in ["r", "l"] {
            v.push((format!("grf_{f}_x_N"), Other));
            v.push((format!("grf_{f}_y_N"), Other));
            v.push((format!("cop_{f}_x_m"), Other));
        }
        debug_assert_eq!(v.len(), NCOL);
        v
    }

    /// The recording as a table (time in s, SI values; angle columns tagged as angles).
    pub fn to_table(&self, origin: &str) -> Result<Table, SimError> {
        let mut t = Table::new(origin, self.time.clone())?;
        for ((name, kind), col) in Self::columns().into_iter().zip(&self.cols) {
            t.push_kind(&name, kind, col.clone())?;
        }
        Ok(t)
    }

    /// The recorded values of column `name` (see [`Recorder::columns`]), if it exists.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        if name == "time" {
            return Some(&self.time);
        }
        let i = Self::columns().iter().position(|(n, _)| n == name)?;
        Some(&self.cols[i])
    }
}

impl Observer for Recorder<'_> {
    fn on_step(
        &mut self,
        s: &SimState,
        info: &StepInfo,
        ws: &Workspace,
        gains: &Gains,
        slot: Slot,
    ) {
        self.count += 1;
        if !(self.count - 1).is_multiple_of(self.every) {
            return;
        }
        let st = &s.dyn_state;
        let (b, bd) = self.target.trunk(st.t);
        let feet = feet_forces(&ws.contact);
        let (it, p) = match slot {
            Slot::Particle {
                iteration,
                particle,
            } => (iteration as f64, particle as f64),
            Slot::Best { iteration } => (iteration as f64, -1.0),
            Slot::Fixed => (-1.0, -1.0),
        };
        self.time.push(st.t);
        let mut row = [0.0; NCOL];
        row[..9].copy_from_slice(&st.q);
        row[9..18].copy_from_slice(&st.qd);
        row[18..21].copy_from_slice(&b);
        for j in 0..NJOINT {
            row[21 + j] = s.e[j] + st.q[3 + j];
            row[30 + j] = s.ed_measured[j] + st.qd[3 + j];
            row[36 + j] = info.tau[j];
        }
        row[27..30].copy_from_slice(&bd);
        row[42..45].copy_from_slice(&info.residual);
        row[45..57].copy_from_slice(&gains.to_array());
        row[57] = it;
        row[58] = p;
        for k in 0..2 {
            row[59 + 3 * k] = feet.grf[k][0];
            row[60 + 3 * k] = feet.grf[k][1];
            row[61 + 3 * k] = feet.cop_x[k];
        }
        for (c, v) in self.cols.iter_mut().zip(row) {
            c.push(v);
        }
    }
}
