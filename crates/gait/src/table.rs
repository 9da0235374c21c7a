//! A time series table: one strictly increasing time column (s) and named data columns,
//! each tagged with what it holds ([`ColumnKind`]). Readers (`storage`, `csv`) build it;
//! every numerical routine of the crate reads columns from it by name. Angles are stored in
//! radians whatever the file held (report §4.2 uses OpenSim IK output in degrees).

use crate::error::GaitError;

/// What a column holds, decided from its label when the file is read (see
/// [`ColumnKind::from_label`]) or set explicitly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnKind {
    /// A rotational coordinate (stored in rad; converted from degrees when the file said so).
    Angle,
    /// A translational coordinate (m), e.g. `pelvis_tx`.
    Translation,
    /// Anything else (forces, points, torques, moments, activations): never converted.
    Other,
}

/// Label fragments of OpenSim's rotational coordinates (gait2392, Gait10dof18musc, Rajagopal).
const ANGLE_WORDS: [&str; 13] = [
    "angle",
    "flexion",
    "extension",
    "adduction",
    "abduction",
    "rotation",
    "tilt",
    "list",
    "bending",
    "pronation",
    "supination",
    "deviation",
    "elevation",
];

/// Label fragments that mark a non-coordinate column even if an angle word appears.
const OTHER_WORDS: [&str; 7] = [
    "force",
    "torque",
    "moment",
    "activation",
    "power",
    "speed",
    "velocity",
];

impl ColumnKind {
    /// Classifies an OpenSim label: `*_tx`, `*_ty`, `*_tz` are translations; labels holding
    /// `force`, `torque`, `moment`, … are [`ColumnKind::Other`]; labels holding a rotational
    /// word (`angle`, `flexion`, `tilt`, `list`, `rotation`, …) are angles; the rest `Other`.
    /// This is how `inDegrees=yes` is applied without the model: OpenSim itself converts
    /// only the model's rotational coordinates, which these words cover for the gait models.
    pub fn from_label(label: &str) -> Self {
        let l = label.to_ascii_lowercase();
        let last = l.rsplit(['/', '|']).next().unwrap_or(&l);
        if OTHER_WORDS.iter().any(|w| last.contains(w)) {
            return ColumnKind::Other;
        }
        if last.ends_with("_tx") || last.ends_with("_ty") || last.ends_with("_tz") {
            return ColumnKind::Translation;
        }
        if ANGLE_WORDS.iter().any(|w| last.contains(w)) {
            ColumnKind::Angle
        } else {
            ColumnKind::Other
        }
    }
}

/// One named data column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Label as in the file.
    pub name: String,
    /// What it holds.
    pub kind: ColumnKind,
    /// Values, one per time sample (SI: rad for angles).
    pub values: Vec<f64>,
}

/// Time plus named columns, all of equal length.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Where it came from (file path or `<string>`), used in error messages.
    pub origin: String,
    /// Label of the time column (usually `time`).
    pub time_label: String,
    /// Sample times (s), strictly increasing.
    pub time: Vec<f64>,
    /// Data columns in file order.
    pub columns: Vec<Column>,
    /// Header entries `key=value` in file order (OpenSim Storage only; empty for CSV).
    pub header: Vec<(String, String)>,
}

impl Table {
    /// An empty table with a time grid. Errors if `time` is not strictly increasing.
    pub fn new(origin: &str, time: Vec<f64>) -> Result<Self, GaitError> {
        for (i, w) in time.windows(2).enumerate() {
            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                return Err(GaitError::TimeNotIncreasing {
                    origin: origin.to_string(),
                    line: i + 2,
                    previous: w[0],
                    value: w[1],
                });
            }
        }
        Ok(Table {
            origin: origin.to_string(),
            time_label: "time".to_string(),
            time,
            columns: Vec::new(),
            header: Vec::new(),
        })
    }

    /// Appends a column (kind from its label). Errors on a wrong length or a duplicate name.
    pub fn push(&mut self, name: &str, values: Vec<f64>) -> Result<&mut Self, GaitError> {
        let kind = ColumnKind::from_label(name);
        self.push_kind(name, kind, values)
    }

    /// Appends a column with an explicit kind.
    pub fn push_kind(
        &mut self,
        name: &str,
        kind: ColumnKind,
        values: Vec<f64>,
    ) -> Result<&mut Self, GaitError> {
        if values.len() != self.time.len() {
            return Err(GaitError::Mismatch {
                message: format!(
                    "{}: column {name:?} has {} values but the time column has {}",
                    self.origin,
                    values.len(),
                    self.time.len()
                ),
            });
        }
        if let Some(i) = self.columns.iter().position(|c| c.name == name) {
            return Err(GaitError::DuplicateColumn {
                origin: self.origin.clone(),
                line: 0,
                column: self.columns.len() + 2,
                first_column: i + 2,
                name: name.to_string(),
            });
        }
        self.columns.push(Column {
            name: name.to_string(),
            kind,
            values,
        });
        Ok(self)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True when the table has no rows.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Column labels in order (without time).
    pub fn names(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.name.as_str()).collect()
    }

    /// Index of a column, or an error listing the available names.
    pub fn index(&self, name: &str) -> Result<usize, GaitError> {
        self.columns
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| GaitError::NoSuchColumn {
                origin: self.origin.clone(),
                name: name.to_string(),
                available: self.names().join(", "),
            })
    }

    /// The values of a column (SI), or an error listing the available names.
    pub fn column(&self, name: &str) -> Result<&[f64], GaitError> {
        Ok(&self.columns[self.index(name)?].values)
    }

    /// The full column record.
    pub fn column_info(&self, name: &str) -> Result<&Column, GaitError> {
        Ok(&self.columns[self.index(name)?])
    }

    /// True if the column exists.
    pub fn has(&self, name: &str) -> bool {
        self.columns.iter().any(|c| c.name == name)
    }

    /// True if the column exists and is an angle (rad).
    pub fn is_angle(&self, name: &str) -> bool {
        self.columns
            .iter()
            .any(|c| c.name == name && c.kind == ColumnKind::Angle)
    }

    /// Labels of the angle columns.
    pub fn angle_columns(&self) -> Vec<&str> {
        self.columns
            .iter()
            .filter(|c| c.kind == ColumnKind::Angle)
            .map(|c| c.name.as_str())
            .collect()
    }

    /// A header value by key (Storage files).
    pub fn header_value(&self, key: &str) -> Option<&str> {
        self.header
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// Mean sampling interval (s): (t_last − t_first)/(n − 1).
    pub fn mean_dt(&self) -> Result<f64, GaitError> {
        let n = self.len();
        if n < 2 {
            return Err(GaitError::TooFewRows {
                origin: self.origin.clone(),
                what: "a sampling interval".into(),
                needed: 2,
                found: n,
            });
        }
        Ok((self.time[n - 1] - self.time[0]) / (n - 1) as f64)
    }

    /// Value of a column at time `t` by linear interpolation (clamped at the ends).
    pub fn interpolate(&self, name: &str, t: f64) -> Result<f64, GaitError> {
        Ok(interpolate_linear(&self.time, self.column(name)?, t))
    }
}

/// Where `x` falls among the first `n` (increasing) samples `xs`.
enum Bracket {
    /// No samples.
    Empty,
    /// Outside the range: clamp to sample k (the first or the last).
    Clamped(usize),
    /// Inside the interval [xs[i], xs[i + 1]].
    Inside(usize),
}

fn bracket(xs: &[f64], n: usize, x: f64) -> Bracket {
    if n == 0 {
        Bracket::Empty
    } else if x <= xs[0] {
        Bracket::Clamped(0)
    } else if x >= xs[n - 1] {
        Bracket::Clamped(n - 1)
    } else {
        Bracket::Inside(xs[..n].partition_point(|&v| v <= x).saturating_sub(1))
    }
}

/// Linear interpolation of `(xs, ys)` at `x`, clamped to the end values outside the range.
/// `xs` must be increasing and of the same length as `ys` (non-empty).
pub fn interpolate_linear(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let i = match bracket(xs, xs.len().min(ys.len()), x) {
        Bracket::Empty => return f64::NAN,
        Bracket::Clamped(k) => return ys[k],
        Bracket::Inside(i) => i,
    };
    let (x0, x1) = (xs[i], xs[i + 1]);
    let u = (x - x0) / (x1 - x0);
    ys[i] + u * (ys[i + 1] - ys[i])
}

/// Cubic Hermite interpolation of `(xs, ys)` with slopes `dys` at `x` (clamped outside):
/// C¹, exact for cubics when the slopes are exact (used to resample filtered data whose
/// derivatives are known, so resampled curves carry no kinks at the original samples).
pub fn interpolate_hermite(xs: &[f64], ys: &[f64], dys: &[f64], x: f64) -> f64 {
    let i = match bracket(xs, xs.len().min(ys.len()).min(dys.len()), x) {
        Bracket::Empty => return f64::NAN,
        Bracket::Clamped(k) => return ys[k],
        Bracket::Inside(i) => i,
    };
    let h = xs[i + 1] - xs[i];
    let u = (x - xs[i]) / h;
    let (u2, u3) = (u * u, u * u * u);
    (2.0 * u3 - 3.0 * u2 + 1.0) * ys[i]
        + (u3 - 2.0 * u2 + u) * h * dys[i]
        + (-2.0 * u3 + 3.0 * u2) * ys[i + 1]
        + (u3 - u2) * h * dys[i + 1]
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn classifies_opensim_labels() {
        assert_eq!(ColumnKind::from_label("knee_angle_r"), ColumnKind::Angle);
        assert_eq!(ColumnKind::from_label("pelvis_tilt"), ColumnKind::Angle);
        assert_eq!(ColumnKind::from_label("pelvis_tx"), ColumnKind::Translation);
        assert_eq!(ColumnKind::from_label("ground_force_vx"), ColumnKind::Other);
        assert_eq!(
            ColumnKind::from_label("1_ground_torque_y"),
            ColumnKind::Other
        );
        assert_eq!(
            ColumnKind::from_label("hip_flexion_r_moment"),
            ColumnKind::Other
        );
        assert_eq!(
            ColumnKind::from_label("lumbar_extension"),
            ColumnKind::Angle
        );
    }

    #[test]
    fn missing_column_lists_names() {
        let mut t = Table::new("x.sto", vec![0.0, 1.0]).unwrap();
        t.push("a", vec![1.0, 2.0]).unwrap();
        let e = t.column("b").unwrap_err().to_string();
        assert!(
            e.contains("x.sto") && e.contains("\"b\"") && e.contains("available: a"),
            "{e}"
        );
    }

    #[test]
    fn interpolation_is_linear_and_clamped() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [0.0, 2.0, 0.0];
        approx::assert_relative_eq!(interpolate_linear(&xs, &ys, 0.5), 1.0);
        approx::assert_relative_eq!(interpolate_linear(&xs, &ys, 2.0), 1.0);
        approx::assert_relative_eq!(interpolate_linear(&xs, &ys, -1.0), 0.0);
        approx::assert_relative_eq!(interpolate_linear(&xs, &ys, 9.0), 0.0);
    }

    #[test]
    fn hermite_is_exact_for_a_cubic() {
        let f = |x: f64| 0.5 * x * x * x - x * x + 2.0;
        let df = |x: f64| 1.5 * x * x - 2.0 * x;
        let xs = [0.0, 0.7, 1.5, 2.0];
        let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
        let ds: Vec<f64> = xs.iter().map(|&x| df(x)).collect();
        for k in 0..20 {
            let x = 0.1 * k as f64;
            approx::assert_relative_eq!(
                interpolate_hermite(&xs, &ys, &ds, x),
                f(x),
                epsilon = 1e-12
            );
        }
    }
}
