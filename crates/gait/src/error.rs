//! Typed errors of the gait crate: what was wrong, where (file, line, column, column name)
//! and what would be right. Every reader reports 1-based line and column numbers of the
//! text it was given; `origin` is the file path or `<string>`.

use std::path::PathBuf;

/// Everything that can go wrong when reading, checking or processing gait data.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GaitError {
    /// The file could not be read or written.
    #[error("cannot access {path}: {source}")]
    Io {
        /// File that was asked for.
        path: PathBuf,
        /// Operating-system error.
        source: std::io::Error,
    },
    /// A Storage file ends before its `endheader` line.
    #[error(
        "{origin}: line {line}: no `endheader` line found in the header; an OpenSim Storage \
         file needs `endheader` before the column labels"
    )]
    MissingEndheader {
        /// File name.
        origin: String,
        /// Last line read (1-based).
        line: usize,
    },
    /// A header entry has a value of the wrong kind (e.g. `nRows=abc`).
    #[error("{origin}: line {line}: header `{key}` has value {value:?}; expected {expected}")]
    HeaderValue {
        /// File name.
        origin: String,
        /// 1-based line.
        line: usize,
        /// Header key.
        key: String,
        /// Text found.
        value: String,
        /// What would be right.
        expected: String,
    },
    /// The declared `nColumns` (or `datacolumns`) disagrees with a row or the label line.
    #[error(
        "{origin}: line {line}: header declares nColumns={declared} (line {header_line}) but \
         this line has {found} columns"
    )]
    ColumnCount {
        /// File name.
        origin: String,
        /// 1-based line of the offending row.
        line: usize,
        /// Line of the `nColumns` entry.
        header_line: usize,
        /// Declared count.
        declared: usize,
        /// Count found.
        found: usize,
    },
    /// The declared `nRows` (or `datarows`) disagrees with the rows found.
    #[error(
        "{origin}: line {header_line}: header declares nRows={declared} but the file has \
         {found} data rows"
    )]
    RowCount {
        /// File name.
        origin: String,
        /// Line of the `nRows` entry.
        header_line: usize,
        /// Declared count.
        declared: usize,
        /// Rows found.
        found: usize,
    },
    /// A data row has a different number of cells than the label line.
    #[error("{origin}: line {line}: {found} cells but the label line has {expected} columns")]
    RowLength {
        /// File name.
        origin: String,
        /// 1-based line.
        line: usize,
        /// Number of labels.
        expected: usize,
        /// Cells found.
        found: usize,
    },
    /// A cell is not a number.
    #[error("{origin}: line {line}, column {column} ({name}): {text:?} is not a number")]
    BadNumber {
        /// File name.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column (cell index).
        column: usize,
        /// Column label.
        name: String,
        /// Cell text.
        text: String,
    },
    /// A cell is NaN or infinite.
    #[error(
        "{origin}: line {line}, column {column} ({name}): {text:?} is not finite; gaps must \
         be filled before reading"
    )]
    NonFinite {
        /// File name.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Column label.
        name: String,
        /// Cell text.
        text: String,
    },
    /// A finite cell whose magnitude no gait quantity reaches (see
    /// [`crate::MAX_ABS_VALUE`]); such values overflow the filter, the derivatives and the
    /// plots downstream.
    #[error(
        "{origin}: line {line}, column {column} ({name}): {text:?} is out of range; values of \
         a gait file must lie within ±{limit:e} (angles in deg or rad, lengths in m or mm, \
         forces in N, time in s)"
    )]
    OutOfRange {
        /// File name.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Column label.
        name: String,
        /// Cell text.
        text: String,
        /// The bound.
        limit: f64,
    },
    /// Two consecutive times closer than [`crate::MIN_TIME_STEP_S`].
    #[error(
        "{origin}: line {line}, column 1 (time): time {value} is only {step:e} s after the \
         previous row's {previous}; consecutive samples must be at least {min_step:e} s apart"
    )]
    TimeStepTooSmall {
        /// File name.
        origin: String,
        /// 1-based line.
        line: usize,
        /// Previous time.
        previous: f64,
        /// Time on this line.
        value: f64,
        /// The step found (s).
        step: f64,
        /// The smallest step accepted (s).
        min_step: f64,
    },
    /// A computation gave a NaN or an infinity (inputs at the edge of the bounds).
    #[error("{what}: the result is not finite ({value}); the input is too extreme to process")]
    NonFiniteResult {
        /// What was computed, with the signal's name where known.
        what: String,
        /// The first non-finite value.
        value: f64,
    },
    /// Two columns share a label.
    #[error(
        "{origin}: line {line}, column {column}: duplicate column name {name:?} (first at \
         column {first_column}); labels must be unique"
    )]
    DuplicateColumn {
        /// File name.
        origin: String,
        /// 1-based line of the label row.
        line: usize,
        /// 1-based column of the repeat.
        column: usize,
        /// 1-based column of the first occurrence.
        first_column: usize,
        /// The label.
        name: String,
    },
    /// The time column does not strictly increase.
    #[error(
        "{origin}: line {line}, column 1 (time): time {value} does not increase after the \
         previous row's {previous}; times must be strictly increasing"
    )]
    TimeNotIncreasing {
        /// File name.
        origin: String,
        /// 1-based line.
        line: usize,
        /// Previous time.
        previous: f64,
        /// Time on this line.
        value: f64,
    },
    /// A column was asked for that the table lacks.
    #[error("{origin}: no column {name:?}; available: {available}")]
    NoSuchColumn {
        /// File name of the table.
        origin: String,
        /// Requested label.
        name: String,
        /// Comma-separated labels that exist.
        available: String,
    },
    /// A table with too few rows for the operation.
    #[error("{origin}: {what} needs at least {needed} rows, the table has {found}")]
    TooFewRows {
        /// File name or description.
        origin: String,
        /// Operation.
        what: String,
        /// Rows needed.
        needed: usize,
        /// Rows found.
        found: usize,
    },
    /// Fewer strides than an operation needs.
    #[error(
        "{what}: {found} complete stride(s) found, at least {needed} needed (a stride runs \
         from one heel strike to the next of the same foot)"
    )]
    TooFewStrides {
        /// What was asked for (e.g. `mean cycle of knee_angle_r (right)`).
        what: String,
        /// Strides found.
        found: usize,
        /// Strides needed.
        needed: usize,
    },
    /// The ExternalLoads XML is malformed or incomplete.
    #[error("{origin}: line {line}, column {column}: {message}")]
    Xml {
        /// File name.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong and what would be right.
        message: String,
    },
    /// A parameter out of its valid range.
    #[error("{name} = {value}: {expected}")]
    InvalidParameter {
        /// Parameter name (with unit).
        name: String,
        /// Value given.
        value: f64,
        /// What would be right.
        expected: String,
    },
    /// Two inputs that must agree do not (lengths, time grids).
    #[error("{message}")]
    Mismatch {
        /// What disagrees with what.
        message: String,
    },
    /// The robot description could not be loaded.
    #[error(transparent)]
    Model(#[from] biped_model::ModelError),
}
