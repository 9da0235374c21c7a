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

/// Largest |a| or |d| of a DH joint, in the chain's unit (1e9 mm = 1000 km): far beyond any
/// robot, and small enough that sums and products of the FK stay finite.
pub const MAX_CHAIN_LENGTH: f64 = 1e9;

/// Largest |angle| (twist, offset, limit) of a DH joint, rad: 1e4 rad ≈ 1600 turns, so
/// θ = q + offset stays inside the fast, accurate range of the FK's sine (|θ| < 1e5).
pub const MAX_CHAIN_ANGLE_RAD: f64 = 1e4;

/// serde_json quotes the offending key, which may hold a line break (`unknown field
/// "m\n_rad"`): escape control characters so that the message stays one line (issue 13).
fn one_line(e: ModelError) -> ModelError {
    match e {
        ModelError::Json {
            origin,
            line,
            column,
            message,
        } => ModelError::Json {
            origin,
            line,
            column,
            message: message
                .chars()
                .map(|c| {
                    if c.is_control() {
                        c.escape_default().to_string()
                    } else {
                        c.to_string()
                    }
                })
                .collect(),
        },
        other => other,
    }
}

impl ChainDesc {
    /// Parses and validates a chain from JSON text; `origin` names the source in errors.
    pub fn from_json_str(text: &str, origin: &str) -> Result<Self, ModelError> {
        let chain: ChainDesc =
            serde_json::from_str(text).map_err(|e| one_line(ModelError::json(origin, &e)))?;
        chain.validate("")?;
        Ok(chain)
    }

    /// Reads, parses and validates a chain file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ModelError> {
        let text = crate::read_text(path).map_err(|source| ModelError::Io {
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
            for (name, v, limit, what) in [
                ("a", j.a, MAX_CHAIN_LENGTH, "lengths"),
                ("d", j.d, MAX_CHAIN_LENGTH, "lengths"),
                ("alpha_rad", j.alpha_rad, MAX_CHAIN_ANGLE_RAD, "angles"),
                ("offset_rad", j.offset_rad, MAX_CHAIN_ANGLE_RAD, "angles"),
                ("min_rad", j.min_rad, MAX_CHAIN_ANGLE_RAD, "angles"),
                ("max_rad", j.max_rad, MAX_CHAIN_ANGLE_RAD, "angles"),
            ] {
                if v.abs() > limit {
                    return Err(ModelError::Invalid {
                        field: f(name),
                        message: format!(
                            "{v} is out of range; {what} of a DH chain must lie within \
                             ±{limit:e} (in the chain's unit for lengths, rad for angles)"
                        ),
                    });
                }
            }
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
