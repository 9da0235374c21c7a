//! The inputs that are fuzzed and what is checked on each (issue 13): every parser and the
//! library path behind each command, with the real files as seeds.
//!
//! Per input: a typed error whose message is one non-empty line ([`Verdict::Rejected`]), or
//! a result whose every number is finite ([`Verdict::Accepted`]); anything else is a
//! [`Problem`]. Panics and hangs are caught by the campaign around these functions.
//!
//! Sweep specs: `sweep_target.rs`.

use std::path::PathBuf;

use biped_dyn::{Data, Model, NQ, forward_dynamics};
use biped_gait::{
    Grf, LegLengths, LoadMapping, ReadOptions, ReferenceTrajectory, Scaling, Table, derivatives,
    events_from_force, events_from_kinematics, mean_cycle, parse_csv, parse_storage, stride_stats,
    strides,
};
use biped_kin::workspace::default_voxel;
use biped_kin::{Chain, WorkspaceConfig, geometric_jacobian, sample_workspace};
use biped_model::{ChainDesc, Robot};
use biped_sizing::{HumanModel, HumanOptions, OsimModel, tree_from_osim};

/// A kind of input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Target {
    /// Robot description JSON (`fixtures/robot.json`).
    Robot,
    /// DH chain JSON (`fixtures/report_chain.json`).
    Chain,
    /// OpenSim Storage `.mot`/`.sto`.
    Storage,
    /// CSV time series.
    Csv,
    /// OpenSim ExternalLoads XML.
    ExternalLoads,
    /// OpenSim model `.osim`.
    Osim,
    /// Sweep spec JSON (`fixtures/sweeps/legs.json`).
    SweepSpec,
}

impl Target {
    /// Name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Target::Robot => "robot JSON",
            Target::Chain => "DH chain JSON",
            Target::Storage => ".mot/.sto",
            Target::Csv => "CSV",
            Target::ExternalLoads => "ExternalLoads XML",
            Target::Osim => ".osim",
            Target::SweepSpec => "sweep spec JSON",
        }
    }
}

/// A valid input file to mutate.
#[derive(Debug, Clone)]
pub struct Seed {
    /// Its kind.
    pub target: Target,
    /// Where it came from.
    pub name: String,
    /// Its bytes.
    pub bytes: Vec<u8>,
}

/// What a target made of an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Read and processed; every output finite.
    Accepted,
    /// Rejected with a one-line typed error.
    Rejected,
}

/// A violated check.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Which check (`non-finite output`, `multi-line error`, `panic`, `hang`, …).
    pub kind: &'static str,
    /// What and where.
    pub detail: String,
}

/// Fixed inputs the targets need beside the mutated one.
#[derive(Debug, Clone, Default)]
pub struct Context {
    /// A force table to apply mutated ExternalLoads mappings to.
    pub grf: Option<Table>,
    /// Directory relative files of a sweep spec resolve against (`fixtures/sweeps`).
    pub spec_dir: PathBuf,
}

/// A typed error whose message is one non-empty line is a rejection; anything else a
/// problem.
pub(crate) fn rejected(e: impl std::fmt::Display) -> Result<Verdict, Problem> {
    let m = e.to_string();
    if m.trim().is_empty() {
        return Err(Problem {
            kind: "empty error",
            detail: "an error with an empty message".into(),
        });
    }
    if m.contains('\n') {
        return Err(Problem {
            kind: "multi-line error",
            detail: m,
        });
    }
    Ok(Verdict::Rejected)
}

fn finite(what: &str, v: impl IntoIterator<Item = f64>) -> Result<(), Problem> {
    match v.into_iter().find(|x| !x.is_finite()) {
        None => Ok(()),
        Some(x) => Err(Problem {
            kind: "non-finite output",
            detail: format!("{what} = {x}"),
        }),
    }
}

/// Runs one input of `target`.
pub fn run(target: Target, bytes: &[u8], ctx: &Context) -> Result<Verdict, Problem> {
    let Ok(text) = std::str::from_utf8(bytes) else {
        // Every reader takes text; invalid UTF-8 is rejected by the file read itself
        // (`read_to_string`), which the CLI sample covers.
        return Ok(Verdict::Rejected);
    };
    match target {
        Target::Robot => robot(text),
        Target::Chain => match ChainDesc::from_json_str(text, "chain.json") {
            Ok(d) => chain(&Chain::new(&d)).map(|()| Verdict::Accepted),
            Err(e) => rejected(e),
        },
        Target::Storage => match parse_storage(text, "fuzz.mot", &ReadOptions::default()) {
            Ok(t) => table(&t),
            Err(e) => rejected(e),
        },
        Target::Csv => match parse_csv(text, "fuzz.csv", &ReadOptions::default()) {
            Ok(t) => table(&t),
            Err(e) => rejected(e),
        },
        Target::ExternalLoads => match LoadMapping::from_xml_str(text, "loads.xml") {
            Ok(m) => match &ctx.grf {
                Some(g) => match Grf::from_table(g, &m, 20.0) {
                    Ok(grf) => force_events(&grf).map(|()| Verdict::Accepted),
                    Err(e) => rejected(e),
                },
                None => Ok(Verdict::Accepted),
            },
            Err(e) => rejected(e),
        },
        Target::Osim => osim(text),
        Target::SweepSpec => crate::sweep_target::sweep_spec(text, &ctx.spec_dir),
    }
}

fn robot(text: &str) -> Result<Verdict, Problem> {
    let robot = match Robot::from_json_str(text, "robot.json") {
        Ok(r) => r,
        Err(e) => return rejected(e),
    };
    chain(&Chain::new(&robot.leg_chain))?;
    let model = match Model::new(&robot) {
        Ok(m) => m,
        Err(e) => return rejected(e),
    };
    let mut data = Data::new(&model);
    let q = model.standing_configuration(0.0);
    finite("standing configuration", q)?;
    match forward_dynamics(&model, &mut data, &q, &[0.0; NQ], &[0.0; NQ]) {
        Ok(a) => finite("q̈ at the standing configuration", a)?,
        Err(e) => return rejected(e),
    }
    Ok(Verdict::Accepted)
}

fn chain(c: &Chain) -> Result<(), Problem> {
    let mid: Vec<f64> = c.joints.iter().map(|j| 0.5 * (j.min + j.max)).collect();
    let pose = c.fk(&mid).map_err(|e| Problem {
        kind: "rejected valid q",
        detail: e.to_string(),
    })?;
    finite("fk translation", pose.translation.iter().copied())?;
    finite("fk rotation", pose.rotation.iter().copied())?;
    if let Ok(j) = geometric_jacobian(c, &mid) {
        finite("jacobian", j.iter().copied())?;
    }
    let cfg = WorkspaceConfig {
        samples: 64,
        seed: 1,
        voxel: default_voxel(c),
        keep_points: true,
    };
    match sample_workspace(c, &cfg) {
        Ok(ws) => {
            finite("workspace bounds", ws.min.into_iter().chain(ws.max))?;
            finite("workspace volume", [ws.volume])?;
            finite("workspace points", ws.points.iter().flatten().copied())?;
        }
        Err(e) => {
            rejected(e)?;
        }
    }
    Ok(())
}

fn force_events(g: &Grf) -> Result<(), Problem> {
    for foot in [&g.right, &g.left] {
        let ev = events_from_force(&g.time, &foot.vertical_n(), g.threshold_n, 0.05);
        finite("heel strikes", ev.heel_strikes_s.iter().copied())?;
        finite("toe-offs", ev.toe_offs_s.iter().copied())?;
        if let Ok(s) = stride_stats(&strides(&ev), "fuzz") {
            finite("stride statistics", [s.stride_time_s, s.stance_fraction])?;
        }
    }
    Ok(())
}

fn table(t: &Table) -> Result<Verdict, Problem> {
    finite("time", t.time.iter().copied())?;
    for c in &t.columns {
        finite(&c.name, c.values.iter().copied())?;
    }
    let Ok(dt) = t.mean_dt() else {
        return Ok(Verdict::Accepted);
    };
    for c in t.columns.iter().take(12) {
        match derivatives(&c.values, dt, 6.0) {
            Ok(d) => finite(
                &format!("derivatives of {}", c.name),
                d.q.iter().chain(&d.qd).chain(&d.qdd).copied(),
            )?,
            Err(e) => {
                rejected(e)?;
            }
        }
    }
    let legs = LegLengths::from_robot(&Robot::default_robot().map_err(|e| Problem {
        kind: "default robot",
        detail: e.to_string(),
    })?);
    for side in ["r", "l"] {
        match events_from_kinematics(t, side, &legs, 6.0) {
            Ok(ev) => {
                finite(
                    "kinematic events",
                    ev.heel_strikes_s.iter().chain(&ev.toe_offs_s).copied(),
                )?;
                let st = strides(&ev);
                if let Ok(x) = t.column(&format!("hip_flexion_{side}"))
                    && let Ok(m) = mean_cycle(&t.time, x, &st, 101, "hip")
                {
                    finite("mean cycle", m.mean.iter().chain(&m.sd).copied())?;
                }
            }
            Err(e) => {
                rejected(e)?;
            }
        }
    }
    if let Ok(map) = LoadMapping::guess(t) {
        match Grf::from_table(t, &map, 20.0) {
            Ok(g) => force_events(&g)?,
            Err(e) => {
                rejected(e)?;
            }
        }
    }
    match ReferenceTrajectory::from_mean_stride(t, Scaling::report()) {
        Ok(r) => {
            for time in [0.0, 0.37, 1.9, -3.0, 1e6] {
                let (q, qd, qdd) = r.eval(time);
                finite("reference trajectory", q.into_iter().chain(qd).chain(qdd))?;
            }
        }
        Err(e) => {
            rejected(e)?;
        }
    }
    Ok(Verdict::Accepted)
}

fn osim(text: &str) -> Result<Verdict, Problem> {
    let m = match OsimModel::from_str(text, "model.osim") {
        Ok(m) => m,
        Err(e) => return rejected(e),
    };
    finite("total mass", [m.total_mass_kg()])?;
    if let Err(e) = tree_from_osim(&m) {
        rejected(e)?;
    }
    match HumanModel::from_osim(&m, HumanOptions::default()) {
        Ok(h) => {
            finite("hip in pelvis", h.hip_in_pelvis_m)?;
            finite("knee in femur", h.knee_in_femur_m)?;
            finite("thigh offset", [h.thigh_offset_rad])?;
            finite(
                "q from OpenSim at 0",
                h.q_from_opensim([0.0; 3], [0.0; 3], [0.0; 3]),
            )?;
            Ok(Verdict::Accepted)
        }
        Err(e) => rejected(e),
    }
}
