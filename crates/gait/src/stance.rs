//! The mean ground reaction force of one stance (report §1.3: GRF scaled by the robot's
//! weight, centre-of-pressure path mapped onto the robot's foot), from the embedded
//! `fixtures/gait/stance_grf.sto`: horizontal and vertical force (N) and the CoP's forward
//! offset from the ankle (m) at 0…100 % of stance, scaled by [`Scaling`].

use crate::error::GaitError;
use crate::reference::STANCE_GRF_STO;
use crate::scaling::Scaling;
use crate::storage::{ReadOptions, parse_storage};

/// Mean GRF over one stance, normalised to 0…100 % of stance.
#[derive(Debug, Clone, PartialEq)]
pub struct StanceGrf {
    /// Stance fraction points (0…1).
    pub fraction: Vec<f64>,
    /// Forward force (N).
    pub fx_n: Vec<f64>,
    /// Vertical force (N).
    pub fy_n: Vec<f64>,
    /// CoP forward offset from the ankle (m).
    pub cop_x_from_ankle_m: Vec<f64>,
    /// Stance duration (s).
    pub stance_time_s: f64,
}

impl StanceGrf {
    /// The embedded subject01 stance, scaled (forces × mass ratio, CoP ÷ λ, time × factor).
    pub fn embedded(scaling: Scaling) -> Result<Self, GaitError> {
        scaling.validate()?;
        let t = parse_storage(
            STANCE_GRF_STO,
            "fixtures/gait/stance_grf.sto",
            &ReadOptions::default(),
        )?;
        let st = t
            .header_value("stance_time_s")
            .and_then(|v| v.parse::<f64>().ok())
            .ok_or_else(|| GaitError::Mismatch {
                message: "fixtures/gait/stance_grf.sto: header entry stance_time_s missing".into(),
            })?;
        Ok(StanceGrf {
            fraction: t.time.iter().map(|p| p / 100.0).collect(),
            fx_n: t
                .column("fx_n")?
                .iter()
                .map(|v| scaling.force(*v))
                .collect(),
            fy_n: t
                .column("fy_n")?
                .iter()
                .map(|v| scaling.force(*v))
                .collect(),
            cop_x_from_ankle_m: t
                .column("cop_x_from_ankle_m")?
                .iter()
                .map(|v| scaling.cop_from_ankle(*v))
                .collect(),
            stance_time_s: scaling.duration(st),
        })
    }
}
