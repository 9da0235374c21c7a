//! The 3-D human pipeline (issue 11): `.osim` + 3-D IK `.mot` + GRF `.mot` (+ ExternalLoads
//! `.xml`) → 3-D recursive Newton–Euler ([`crate::rnea3`]) over OpenSim's own joint tree
//! ([`crate::tree_osim`]) → generalised forces under OpenSim's names and signs.
//!
//! Preparation as OpenSim's InverseDynamicsTool does it (as the planar pipeline,
//! [`crate::prepare`]): every coordinate through the zero-lag low-pass filter (6 Hz) and
//! differentiated (`biped_gait::derivatives`); each foot's measured force, centre of pressure
//! and free moment (ground frame) linearly interpolated at the motion's times and applied to
//! the body its ExternalForce names; the motion cut to the force record's span.
//! A coordinate set by an enforced `CoordinateCouplerConstraint` (the Rajagopal models'
//! patella) is not read from the IK file: its value, rate and acceleration are the coupler's
//! function of the filtered independent coordinate ([`crate::coupler`]).
//! Output columns: `<coordinate>_moment` (N·m) for coordinates OpenSim calls rotational,
//! `<coordinate>_force` for the others (translational and coupled, [`crate::coupler`]), each
//! acting in its coordinate's positive sense and, as OpenSim's InverseDynamicsTool computes
//! them, ignoring the constraints — OpenSim's `inverse_dynamics.sto`.

use std::path::Path;

use biped_gait::{
    ColumnKind, DEFAULT_CUTOFF_HZ, Derivatives, Grf, LoadMapping, ReadOptions, Table, derivatives,
    read_storage,
};

use crate::coupler::{Coupling, opensim_rotational, resolve};
use crate::error::SizingError;
use crate::osim::OsimModel;
use crate::pipeline::foot_mapping;
use crate::rnea3::{JointKind, Tree, TreeData, Wrench3, rnea3};
use crate::tree_osim::{body_frame, tree_from_osim};

/// Inputs of the 3-D human pipeline.
#[derive(Debug, Clone)]
pub struct Human3Inputs<'a> {
    /// The `.osim` model (3-D).
    pub osim: &'a Path,
    /// The IK coordinates (`.mot`).
    pub ik: &'a Path,
    /// The GRF record (`.mot`).
    pub grf: &'a Path,
    /// The ExternalLoads `.xml` (None: beside the GRF file, else guessed from the labels).
    pub loads: Option<&'a Path>,
    /// Coordinate low-pass cut-off, Hz.
    pub cutoff_hz: f64,
}

impl<'a> Human3Inputs<'a> {
    /// Inputs with the 6 Hz cut-off.
    pub fn new(osim: &'a Path, ik: &'a Path, grf: &'a Path, loads: Option<&'a Path>) -> Self {
        Self {
            osim,
            ik,
            grf,
            loads,
            cutoff_hz: DEFAULT_CUTOFF_HZ,
        }
    }
}

/// The result of the 3-D pipeline.
#[derive(Debug, Clone)]
pub struct Human3Id {
    /// The joint tree.
    pub tree: Tree,
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Filtered coordinates (rad, m), per sample in the tree's coordinate order.
    pub q: Vec<Vec<f64>>,
    /// Their rates.
    pub qd: Vec<Vec<f64>>,
    /// Their accelerations.
    pub qdd: Vec<Vec<f64>>,
    /// Generalised forces, per sample.
    pub generalised: Vec<Vec<f64>>,
    /// The force record (for events).
    pub grf: Grf,
    /// The enforced couplers onto the tree's coordinates, in the order they were applied.
    pub couplings: Vec<Coupling>,
    /// Per coordinate: whether OpenSim calls it rotational (`_moment`, else `_force`).
    pub rotational: Vec<bool>,
}

/// Runs the pipeline from files (`threshold_n` 0 applies every recorded load, as OpenSim).
pub fn human3_inverse_dynamics(
    inp: &Human3Inputs,
    threshold_n: f64,
) -> Result<Human3Id, SizingError> {
    let osim = OsimModel::from_file(inp.osim)?;
    // A model whose joints cannot be mapped fails before any data is read.
    tree_from_osim(&osim)?;
    let ik = read_storage(inp.ik, &ReadOptions::default())?;
    let force_table = read_storage(inp.grf, &ReadOptions::default())?;
    let map = match inp.loads {
        Some(x) => foot_mapping(x)?,
        None => {
            let beside = inp.grf.with_extension("xml");
            if beside.is_file() {
                foot_mapping(&beside)?
            } else {
                LoadMapping::guess(&force_table)?
            }
        }
    };
    let grf = Grf::from_table(&force_table, &map, threshold_n)?;
    run_human3(&osim, &ik, grf, &map, inp.cutoff_hz)
}

/// As [`human3_inverse_dynamics`] from parsed inputs.
pub fn run_human3(
    osim: &OsimModel,
    ik: &Table,
    grf: Grf,
    map: &LoadMapping,
    cutoff_hz: f64,
) -> Result<Human3Id, SizingError> {
    let tree = tree_from_osim(osim)?;
    let nc = tree.coordinates.len();
    let couplings = resolve(osim, &tree.coordinates)?;
    let dt = ik.mean_dt()?;
    let mut series = Vec::with_capacity(nc);
    for (k, name) in tree.coordinates.iter().enumerate() {
        if couplings.iter().any(|c| c.dependent == k) {
            series.push(Derivatives::default());
            continue;
        }
        if !ik.has(name) {
            return Err(SizingError::MissingColumn {
                what: format!("{} (coordinates of {})", ik.origin, osim.origin),
                column: name.clone(),
                present: ik
                    .names()
                    .iter()
                    .take(12)
                    .copied()
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        series.push(derivatives(ik.column(name)?, dt, cutoff_hz)?);
    }
    for c in &couplings {
        let src = &series[c.independent];
        let mut d = Derivatives::default();
        for i in 0..src.q.len() {
            let (q, qd, qdd) = c
                .coupler
                .coupled(src.q[i], src.qd[i], src.qdd[i])
                .ok_or_else(|| {
                    SizingError::invalid(&c.coupler.name, "its function cannot be evaluated")
                })?;
            d.q.push(q);
            d.qd.push(qd);
            d.qdd.push(qdd);
        }
        series[c.dependent] = d;
    }
    let (Some(&fa), Some(&fb)) = (grf.time.first(), grf.time.last()) else {
        return Err(SizingError::invalid("force record", "has no samples"));
    };
    let idx: Vec<usize> = (0..ik.time.len())
        .filter(|&i| ik.time[i] >= fa - 1e-6 && ik.time[i] <= fb + 1e-6)
        .collect();
    if idx.is_empty() {
        return Err(SizingError::NoOverlap {
            force_start: fa,
            force_end: fb,
            motion_start: ik.time.first().copied().unwrap_or(f64::NAN),
            motion_end: ik.time.last().copied().unwrap_or(f64::NAN),
        });
    }
    let feet = [
        (&grf.right, map.right.body.as_str()),
        (&grf.left, map.left.body.as_str()),
    ];
    let mut frames = [0usize; 2];
    for (k, (_, body)) in feet.iter().enumerate() {
        frames[k] = body_frame(osim, &tree, body).ok_or_else(|| SizingError::NotAFoot {
            force: ["right", "left"][k].into(),
            body: body.to_string(),
        })?;
    }
    let mut data = TreeData::new(&tree);
    let mut out = Human3Id {
        tree: tree.clone(),
        time: Vec::with_capacity(idx.len()),
        q: Vec::with_capacity(idx.len()),
        qd: Vec::with_capacity(idx.len()),
        qdd: Vec::with_capacity(idx.len()),
        generalised: Vec::with_capacity(idx.len()),
        grf: grf.clone(),
        rotational: tree
            .coordinates
            .iter()
            .map(|c| opensim_rotational(osim, c))
            .collect(),
        couplings,
    };
    let mut loads = Vec::with_capacity(2);
    for &i in &idx {
        let t = ik.time[i];
        let q: Vec<f64> = series.iter().map(|s| s.q[i]).collect();
        let qd: Vec<f64> = series.iter().map(|s| s.qd[i]).collect();
        let qdd: Vec<f64> = series.iter().map(|s| s.qdd[i]).collect();
        loads.clear();
        for (k, (foot, _)) in feet.iter().enumerate() {
            if let Some(w) = wrench_at(&grf.time, foot, t, frames[k]) {
                loads.push(w);
            }
        }
        let mut g = vec![0.0; nc];
        rnea3(&tree, &mut data, &q, &qd, &qdd, &loads, &mut g)?;
        out.time.push(t);
        out.q.push(q);
        out.qd.push(qd);
        out.qdd.push(qdd);
        out.generalised.push(g);
    }
    Ok(out)
}

/// One foot's wrench at time `t` (None where the CoP is masked on either neighbour).
pub fn wrench_at(
    time: &[f64],
    foot: &biped_gait::FootLoad,
    t: f64,
    frame: usize,
) -> Option<Wrench3> {
    let k = time
        .partition_point(|&x| x < t)
        .min(time.len().saturating_sub(1));
    let lo = k.saturating_sub(1);
    let (a, b) = (foot.cop_m.get(lo)?.as_ref(), foot.cop_m.get(k)?.as_ref());
    let (pa, pb) = (a?, b?);
    let (ta, tb) = (time[lo], time[k]);
    let s = if tb > ta {
        ((t - ta) / (tb - ta)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let lerp = |x: [f64; 3], y: [f64; 3]| std::array::from_fn(|j| x[j] + s * (y[j] - x[j]));
    Some(Wrench3 {
        frame,
        force_n: lerp(foot.force_n[lo], foot.force_n[k]),
        point_m: lerp(*pa, *pb),
        moment_nm: lerp(foot.torque_nm[lo], foot.torque_nm[k]),
    })
}

/// Whether coordinate `k` translates a frame (its generalised force is a force).
pub fn is_translation(tree: &Tree, k: usize) -> bool {
    tree.frames
        .iter()
        .any(|f| f.coordinate == Some(k) && f.kind == JointKind::Prismatic)
        && !tree
            .frames
            .iter()
            .any(|f| f.coordinate == Some(k) && f.kind == JointKind::Revolute)
}

impl Human3Id {
    /// OpenSim-named generalised forces as a Storage table (module header).
    pub fn opensim_table(&self) -> Result<Table, SizingError> {
        let mut t = Table::new("inverse_dynamics.sto", self.time.clone())?;
        for (k, name) in self.tree.coordinates.iter().enumerate() {
            let suffix = if self.rotational.get(k).copied().unwrap_or(true) {
                "moment"
            } else {
                "force"
            };
            t.push_kind(
                &format!("{name}_{suffix}"),
                ColumnKind::Other,
                self.generalised.iter().map(|g| g[k]).collect(),
            )?;
        }
        Ok(t)
    }

    /// Generalised force series of one coordinate.
    pub fn column(&self, coordinate: &str) -> Option<Vec<f64>> {
        let k = self.tree.coordinate(coordinate)?;
        Some(self.generalised.iter().map(|g| g[k]).collect())
    }

    /// Generalised force series of one coordinate with the forces of the coordinates coupled
    /// to it added by virtual work ([`Coupling::fold`], dependents of dependents first): the
    /// load on `coordinate` when the couplers hold (equal to [`Self::column`] without couplers).
    pub fn constrained_column(&self, coordinate: &str) -> Option<Vec<f64>> {
        let k = self.tree.coordinate(coordinate)?;
        let mut out = Vec::with_capacity(self.generalised.len());
        let mut g = Vec::new();
        for (i, gi) in self.generalised.iter().enumerate() {
            g.clone_from(gi);
            for c in self.couplings.iter().rev() {
                c.fold(self.q[i][c.independent], &mut g);
            }
            out.push(g[k]);
        }
        Some(out)
    }
}
