//! Typed errors of motor sizing: what was wrong, where (file, line, column, element, column
//! name, time) and what would be right.

use std::path::PathBuf;

/// Everything that can go wrong when reading an `.osim` model, preparing inverse dynamics,
/// sizing motors or reading the motor catalogue.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SizingError {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// File that was asked for.
        path: PathBuf,
        /// Operating-system error.
        source: std::io::Error,
    },
    /// The text is not well-formed XML.
    #[error("{origin}: line {line}, column {column}: not well-formed XML: {message}")]
    Xml {
        /// File name or `<string>`.
        origin: String,
        /// 1-based line.
        line: u32,
        /// 1-based column.
        column: u32,
        /// roxmltree's message.
        message: String,
    },
    /// An element or value of the `.osim` model is missing or malformed.
    #[error("{origin}: line {line}: <{element}>: {message}")]
    Osim {
        /// File name or `<string>`.
        origin: String,
        /// 1-based line of the element.
        line: u32,
        /// Element (and name attribute) concerned, e.g. `Body name="femur_r"`.
        element: String,
        /// What is wrong and what would be right.
        message: String,
    },
    /// A body the planar model needs is absent from the `.osim` file.
    #[error(
        "{origin}: the planar model needs body `{body}` but the model has only [{found}]; \
         expected pelvis, torso, femur_r/l, tibia_r/l, talus_r/l, calcn_r/l (toes_r/l optional)"
    )]
    MissingBody {
        /// File name or `<string>`.
        origin: String,
        /// Body that was looked for.
        body: String,
        /// Bodies present, comma-separated.
        found: String,
    },
    /// A joint the planar model needs is absent or of an unsupported kind.
    #[error("{origin}: joint `{joint}`: {message}")]
    Joint {
        /// File name or `<string>`.
        origin: String,
        /// Joint name.
        joint: String,
        /// What is wrong and what would be supported.
        message: String,
    },
    /// A column the computation needs is missing from a motion or force table.
    #[error("{what}: missing column `{column}` (columns present: {present})")]
    MissingColumn {
        /// Which table (file name or role).
        what: String,
        /// Column that was looked for.
        column: String,
        /// Columns present (truncated list).
        present: String,
    },
    /// The force record and the motion record do not overlap in time.
    #[error(
        "force record covers {force_start} .. {force_end} s but motion covers \
         {motion_start} .. {motion_end} s: they must overlap"
    )]
    NoOverlap {
        /// First force sample, s.
        force_start: f64,
        /// Last force sample, s.
        force_end: f64,
        /// First motion sample, s.
        motion_start: f64,
        /// Last motion sample, s.
        motion_end: f64,
    },
    /// A force applied to a body that is not a foot of the planar model.
    #[error(
        "external force `{force}` is applied to body `{body}`, which is not a foot; \
         the planar model takes forces on calcn_r/talus_r/toes_r (right) or \
         calcn_l/talus_l/toes_l (left)"
    )]
    NotAFoot {
        /// Name of the ExternalForce.
        force: String,
        /// Body it names.
        body: String,
    },
    /// No external force maps to either foot.
    #[error(
        "{what}: no external force is applied to a foot (need at least one on calcn_r or calcn_l)"
    )]
    NoFootForces {
        /// Which ExternalLoads.
        what: String,
    },
    /// A parameter is out of its valid range.
    #[error("{field}: {message}")]
    Invalid {
        /// Name of the parameter or field.
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
    /// The motor catalogue is malformed.
    #[error("{origin}: line {line}, column {column}: {message}")]
    Json {
        /// File name or `<string>`.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// serde_json's message.
        message: String,
    },
    /// No motor in the catalogue covers the demand.
    #[error(
        "no motor covers {joint}: needs peak {needed_nm:.1} N·m (peak {peak_nm:.1} × safety \
         {safety:.2}) and its (τ, ω) points; largest catalogue peak is {largest_nm:.1} N·m"
    )]
    NoMotor {
        /// Joint (or "all joints").
        joint: String,
        /// Required peak torque, N·m.
        needed_nm: f64,
        /// Demanded peak torque, N·m.
        peak_nm: f64,
        /// Safety factor used.
        safety: f64,
        /// Largest peak torque available, N·m.
        largest_nm: f64,
    },
    /// The robot description was rejected.
    #[error(transparent)]
    Model(#[from] biped_model::ModelError),
    /// A gait file or signal operation failed.
    #[error(transparent)]
    Gait(#[from] biped_gait::GaitError),
    /// The dynamics failed.
    #[error(transparent)]
    Dyn(#[from] biped_dyn::DynError),
}

impl SizingError {
    /// Shorthand for [`SizingError::Invalid`].
    pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        SizingError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Builds a [`SizingError::Json`] from a serde_json error.
    pub(crate) fn json(origin: &str, e: &serde_json::Error) -> Self {
        let full = e.to_string();
        let message = match full.rfind(" at line ") {
            Some(i) => full[..i].to_string(),
            None => full,
        };
        SizingError::Json {
            origin: origin.to_string(),
            line: e.line(),
            column: e.column(),
            message,
        }
    }
}
