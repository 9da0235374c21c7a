//! The whole human pipeline of issue 6: `.osim` + IK `.mot` + GRF `.mot` (+ ExternalLoads
//! `.xml`) → planar inverse dynamics → generalised forces under OpenSim's names and signs.
//!
//! Sign and name conventions of the output (OpenSim's `InverseDynamicsTool`): one column per
//! coordinate, `<coordinate>_moment` (N·m) for rotations and `<coordinate>_force` (N) for
//! translations, each acting in its coordinate's positive sense. Our joint torques equal
//! OpenSim's joint moments (same angles up to a constant offset); the trunk moment about the
//! hip centre becomes OpenSim's `pelvis_tilt_moment` about the pelvis origin by
//! `Q_tilt = Q_UB + (R h_p) × F` (`HumanModel::pelvis_forces`).

use std::path::Path;

use biped_dyn::{Data, Model, NQ};
use biped_gait::{
    DEFAULT_CUTOFF_HZ, Grf, LoadMapping, ReadOptions, Table, derivatives, read_storage,
};

use crate::error::SizingError;
use crate::human::{HumanModel, HumanOptions};
use crate::inverse::{Loads, Motion, inverse_dynamics_series};
use crate::lumbar::lumbar_correction;
use crate::osim::OsimModel;
use crate::prepare::{OpensimCoordinates, loads_on_grid, motion_from_ik, restrict_to};

/// Inputs of the human pipeline.
#[derive(Debug, Clone)]
pub struct HumanInputs<'a> {
    /// The `.osim` model.
    pub osim: &'a Path,
    /// The IK coordinates (`.mot`).
    pub ik: &'a Path,
    /// The GRF record (`.mot`).
    pub grf: &'a Path,
    /// The ExternalLoads `.xml` mapping the GRF columns to feet (None: beside the GRF file,
    /// else guessed from the labels).
    pub loads: Option<&'a Path>,
    /// Coordinate low-pass cut-off, Hz (OpenSim's setup for this trial: 6).
    pub cutoff_hz: f64,
    /// Body options.
    pub options: HumanOptions,
}

impl<'a> HumanInputs<'a> {
    /// Inputs with the 6 Hz cut-off and default body options.
    pub fn new(osim: &'a Path, ik: &'a Path, grf: &'a Path, loads: Option<&'a Path>) -> Self {
        Self {
            osim,
            ik,
            grf,
            loads,
            cutoff_hz: DEFAULT_CUTOFF_HZ,
            options: HumanOptions::default(),
        }
    }
}

/// The result of the human pipeline.
#[derive(Debug, Clone)]
pub struct HumanId {
    /// The planar human.
    pub human: HumanModel,
    /// Prepared motion (our q).
    pub motion: Motion,
    /// Filtered OpenSim coordinates on the same grid.
    pub coordinates: OpensimCoordinates,
    /// Loads on the grid.
    pub loads: Loads,
    /// Generalised forces in our q's order (residual x, y, moment about hip; joints).
    pub generalised: Vec<[f64; NQ]>,
    /// The force record (for events).
    pub grf: Grf,
    /// OpenSim's lumbar moment, when the IK holds the lumbar coordinate (residuals are then
    /// corrected for the lumbar motion, `crate::lumbar`).
    pub lumbar_moment: Option<Vec<f64>>,
}

/// Reads the ExternalLoads map and checks that it names feet.
pub fn foot_mapping(loads: &Path) -> Result<LoadMapping, SizingError> {
    let text = biped_model::read_text(loads).map_err(|source| SizingError::Io {
        path: loads.to_path_buf(),
        source,
    })?;
    check_feet(&text, &loads.display().to_string())?;
    Ok(LoadMapping::from_xml_str(
        &text,
        &loads.display().to_string(),
    )?)
}

/// Errors unless every enabled ExternalForce acts on a foot body and at least one does.
fn check_feet(xml: &str, origin: &str) -> Result<(), SizingError> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| SizingError::Xml {
        origin: origin.into(),
        line: e.pos().row,
        column: e.pos().col,
        message: e.to_string(),
    })?;
    let mut feet = 0;
    for f in doc
        .descendants()
        .filter(|n| n.has_tag_name("ExternalForce"))
    {
        let text = |tag: &str| {
            f.children()
                .find(|c| c.has_tag_name(tag))
                .and_then(|c| c.text())
                .unwrap_or("")
                .trim()
                .to_string()
        };
        if text("isDisabled") == "true" {
            continue;
        }
        let body = text("applied_to_body");
        let is_foot = ["calcn", "talus", "toes"]
            .iter()
            .any(|p| body.starts_with(p))
            && (body.ends_with("_r") || body.ends_with("_l"));
        if !is_foot {
            return Err(SizingError::NotAFoot {
                force: f.attribute("name").unwrap_or("?").into(),
                body,
            });
        }
        feet += 1;
    }
    if feet == 0 {
        return Err(SizingError::NoFootForces {
            what: origin.into(),
        });
    }
    Ok(())
}

/// Runs the human pipeline (`threshold_n` = 0 applies every recorded load, as OpenSim does).
pub fn human_inverse_dynamics(inp: &HumanInputs, threshold_n: f64) -> Result<HumanId, SizingError> {
    let osim = OsimModel::from_file(inp.osim)?;
    let human = HumanModel::from_osim(&osim, inp.options)?;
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
    run_human(human, &ik, grf, inp.cutoff_hz)
}

/// As [`human_inverse_dynamics`] from parsed inputs.
pub fn run_human(
    human: HumanModel,
    ik: &Table,
    grf: Grf,
    cutoff_hz: f64,
) -> Result<HumanId, SizingError> {
    let (mut motion, mut coordinates) = motion_from_ik(&human, ik, cutoff_hz)?;
    let (a, b) = (
        grf.time.first().copied().unwrap_or(f64::NAN),
        grf.time.last().copied().unwrap_or(f64::NAN),
    );
    let range = restrict_to(&mut motion, a, b)?;
    for s in &mut coordinates.series {
        s.q = s.q[range.clone()].to_vec();
        s.qd = s.qd[range.clone()].to_vec();
        s.qdd = s.qdd[range.clone()].to_vec();
    }
    let loads = loads_on_grid(&grf, &motion.time)?;
    let model = Model::new(&human.robot)?;
    let mut data = Data::new(&model);
    let mut generalised = Vec::new();
    inverse_dynamics_series(&model, &mut data, &motion, &loads, &mut generalised)?;
    let lumbar_name = human.trunk_parts.lumbar_name.clone();
    let lumbar_moment = if ik.has(&lumbar_name) {
        let l = derivatives(ik.column(&lumbar_name)?, ik.mean_dt()?, cutoff_hz)?;
        let mut out = Vec::with_capacity(motion.time.len());
        for (k, i) in range.clone().enumerate() {
            let m = &motion;
            out.push(lumbar_correction(
                &human,
                &m.q[k],
                &m.qd[k],
                &m.qdd[k],
                [l.q[i], l.qd[i], l.qdd[i]],
                &mut generalised[k],
            ));
        }
        Some(out)
    } else {
        None
    };
    Ok(HumanId {
        human,
        motion,
        coordinates,
        loads,
        generalised,
        grf,
        lumbar_moment,
    })
}

impl HumanId {
    /// OpenSim-named generalised forces (module header): pelvis tilt/tx/ty first, then the
    /// right and left hip, knee and ankle, as a Storage table.
    pub fn opensim_table(&self) -> Result<Table, SizingError> {
        let mut t = Table::new("inverse_dynamics.sto", self.motion.time.clone())?;
        let names = &self.coordinates.names;
        let n = self.motion.time.len();
        let mut cols = (0..NQ)
            .map(|_| Vec::with_capacity(n))
            .collect::<Vec<Vec<f64>>>();
        for (i, g) in self.generalised.iter().enumerate() {
            let tilt = self.coordinates.series[0].q[i];
            let p = self.human.pelvis_forces(tilt, g[2], g[0], g[1]);
            cols[0].push(p[0]);
            cols[1].push(p[1]);
            cols[2].push(p[2]);
            for k in 3..NQ {
                cols[k].push(g[k]);
            }
        }
        for (k, c) in cols.into_iter().enumerate() {
            let suffix = if k == 1 || k == 2 { "force" } else { "moment" };
            t.push_kind(
                &format!("{}_{suffix}", names[k]),
                biped_gait::ColumnKind::Other,
                c,
            )?;
        }
        if let Some(l) = &self.lumbar_moment {
            t.push_kind(
                &format!("{}_moment", self.human.trunk_parts.lumbar_name),
                biped_gait::ColumnKind::Other,
                l.clone(),
            )?;
        }
        Ok(t)
    }
}
