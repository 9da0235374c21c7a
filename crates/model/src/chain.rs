//! DH chain description (report §2.1, Table 2.1; eq. 2.1 for the standard product and Craig's
//! modified product for the table, see `docs/errata.md`, erratum 2).
//!
//! A chain is a list of revolute joints, each with its DH parameters (a, α, d), a joint offset
//! added to the joint value (θ = q + offset) and a joint range. Lengths are in the chain's
//! [`LengthUnit`]; angles are in radians.

use serde::{Deserialize, Serialize};

use crate::error::{ModelError, finite};

/// Which DH convention the table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DhConvention {
    /// Standard (distal) DH: `Rz(θi)·Tz(di)·Tx(ai)·Rx(αi)` (report eq. 2.1 as printed).
    Standard,
    /// Modified (proximal, Craig) DH: `Rx(αi−1)·Tx(ai−1)·Rz(θi)·Tz(di)` (Table 2.1's header).
    Modified,
}

/// Unit of the chain's lengths (`a`, `d`). Outputs of forward kinematics are in this unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LengthUnit {
    /// Metres.
    #[serde(rename = "m")]
    Metre,
    /// Millimetres.
    #[serde(rename = "mm")]
    Millimetre,
    /// No unit (the report's worked example, eq. 2.4).
    #[serde(rename = "unitless")]
    Unitless,
}

impl LengthUnit {
    /// Factor that converts this unit to metres (1 for unitless).
    pub fn to_metres(self) -> f64 {
        match self {
            LengthUnit::Metre | LengthUnit::Unitless => 1.0,
            LengthUnit::Millimetre => 1e-3,
        }
    }
    /// Short name, as written in JSON.
    pub fn as_str(self) -> &'static str {
        match self {
            LengthUnit::Metre => "m",
            LengthUnit::Millimetre => "mm",
            LengthUnit::Unitless => "unitless",
        }
    }
}

/// One revolute joint of a DH chain. In the modified convention `a` and `alpha_rad` are
/// a(i−1) and α(i−1) of Table 2.1; in the standard one they are ai and αi.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointDesc {
    /// Joint name (unique within the chain).
    pub name: String,
    /// Link length a, in the chain's unit.
    pub a: f64,
    /// Link twist α, rad.
    pub alpha_rad: f64,
    /// Link offset d, in the chain's unit.
    pub d: f64,
    /// Joint offset, rad: θ = q + offset.
    pub offset_rad: f64,
    /// Lower joint limit of q, rad.
    pub min_rad: f64,
    /// Upper joint limit of q, rad.
    pub max_rad: f64,
}

/// A serial DH chain: convention, unit, joints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainDesc {
    /// Name of the chain.
    pub name: String,
    /// DH convention of the table.
    pub convention: DhConvention,
    /// Unit of `a` and `d`.
    pub length_unit: LengthUnit,
    /// Free-text provenance note (where the numbers come from).
    #[serde(default)]
    pub note: String,
    /// The joints, base to tip.
    pub joints: Vec<JointDesc>,
}

impl ChainDesc {
    /// Parses and validates a chain from JSON text; `origin` names the source in errors.
    pub fn from_json_str(text: &str, origin: &str) -> Result<Self, ModelError> {
        let chain: ChainDesc =
            serde_json::from_str(text).map_err(|e| ModelError::json(origin, &e))?;
        chain.validate("")?;
        Ok(chain)
    }

    /// Reads, parses and validates a chain file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|source| ModelError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json_str(&text, &path.display().to_string())
    }

    /// Validates every joint; `prefix` is prepended to field paths (e.g. `leg_chain.`).
    pub fn validate(&self, prefix: &str) -> Result<(), ModelError> {
        if self.joints.is_empty() {
            return Err(ModelError::Invalid {
                field: format!("{prefix}joints"),
                message: "a chain needs at least one joint".into(),
            });
        }
        for (i, j) in self.joints.iter().enumerate() {
            let f = |name: &str| format!("{prefix}joints[{i}].{name}");
            if j.name.trim().is_empty() {
                return Err(ModelError::Invalid {
                    field: f("name"),
                    message: "joint name must not be empty".into(),
                });
            }
            if self.joints[..i].iter().any(|k| k.name == j.name) {
                return Err(ModelError::Invalid {
                    field: f("name"),
                    message: format!("duplicate joint name {:?}; names must be unique", j.name),
                });
            }
            finite(|| f("a"), j.a)?;
            finite(|| f("alpha_rad"), j.alpha_rad)?;
            finite(|| f("d"), j.d)?;
            finite(|| f("offset_rad"), j.offset_rad)?;
            finite(|| f("min_rad"), j.min_rad)?;
            finite(|| f("max_rad"), j.max_rad)?;
            if j.min_rad >= j.max_rad {
                return Err(ModelError::BadRange {
                    field: format!("{prefix}joints[{i}] ({})", j.name),
                    min: j.min_rad,
                    max: j.max_rad,
                });
            }
        }
        Ok(())
    }
}
