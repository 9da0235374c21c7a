//! Ground reaction forces per foot (report §1.3): force (N), centre of pressure (m, ground
//! frame) and free torque (N·m) from an OpenSim force Storage, with the column-to-foot map
//! read from its ExternalLoads `.xml` (each `ExternalForce` names `applied_to_body`, and
//! `force_identifier`/`point_identifier`/`torque_identifier` prefixes to which `x`, `y`, `z`
//! are appended) or given explicitly. Where the vertical force is below a threshold
//! (default 20 N) the centre of pressure is undefined (the files hold junk there) and is
//! masked (`None`).

use std::path::Path;

use crate::error::GaitError;
use crate::table::Table;

/// Default threshold on the vertical force (N) for contact and CoP masking.
pub const DEFAULT_THRESHOLD_N: f64 = 20.0;

/// Which foot a load acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Foot {
    /// Right foot.
    Right,
    /// Left foot.
    Left,
}

/// Column prefixes of one foot's load.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ForceColumns {
    /// Body the load acts on (e.g. `calcn_r`).
    pub body: String,
    /// Force prefix; `x`, `y`, `z` (or `_x`, …) appended, e.g. `ground_force_v`.
    pub force: String,
    /// Point (CoP) prefix, e.g. `ground_force_p`.
    pub point: String,
    /// Free-torque prefix, e.g. `ground_torque_` (may be absent from the file).
    pub torque: String,
}

/// Column map for both feet.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoadMapping {
    /// Right foot.
    pub right: ForceColumns,
    /// Left foot.
    pub left: ForceColumns,
}

impl LoadMapping {
    /// An explicit map from prefixes.
    pub fn explicit(right: (&str, &str, &str), left: (&str, &str, &str)) -> Self {
        let f = |body: &str, (fo, p, t): (&str, &str, &str)| ForceColumns {
            body: body.into(),
            force: fo.into(),
            point: p.into(),
            torque: t.into(),
        };
        LoadMapping {
            right: f("calcn_r", right),
            left: f("calcn_l", left),
        }
    }

    /// Guesses the map from the labels: right = `ground_force_v*`; left = the other
    /// `*ground_force_v*` prefix (`1_ground_force_v`, `l_ground_force_v`).
    pub fn guess(table: &Table) -> Result<Self, GaitError> {
        let left_prefix = table
            .names()
            .iter()
            .filter_map(|n| n.strip_suffix("ground_force_vy"))
            .find(|p| !p.is_empty())
            .map(str::to_string)
            .ok_or_else(|| GaitError::NoSuchColumn {
                origin: table.origin.clone(),
                name: "<prefix>ground_force_vy (left foot)".into(),
                available: table.names().join(", "),
            })?;
        let lp = |s: &str| format!("{left_prefix}{s}");
        Ok(LoadMapping::explicit(
            ("ground_force_v", "ground_force_p", "ground_torque_"),
            (
                &lp("ground_force_v"),
                &lp("ground_force_p"),
                &lp("ground_torque_"),
            ),
        ))
    }

    /// Reads an ExternalLoads file.
    pub fn from_external_loads(path: &Path) -> Result<Self, GaitError> {
        let text = biped_model::read_text(path).map_err(|source| GaitError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_xml_str(&text, &path.display().to_string())
    }

    /// Parses ExternalLoads XML: one `ExternalForce` per foot, foot from `applied_to_body`
    /// (`…_r` / `…_l`).
    pub fn from_xml_str(text: &str, origin: &str) -> Result<Self, GaitError> {
        let doc = roxmltree::Document::parse(text).map_err(|e| {
            let p = e.pos();
            GaitError::Xml {
                origin: origin.into(),
                line: p.row as usize,
                column: p.col as usize,
                // roxmltree quotes the offending character, which may be a line break:
                // escape control characters so that the message stays one line.
                message: e
                    .to_string()
                    .chars()
                    .map(|c| {
                        if c.is_control() {
                            c.escape_default().to_string()
                        } else {
                            c.to_string()
                        }
                    })
                    .collect(),
            }
        })?;
        let at = |node: roxmltree::Node, message: String| {
            let p = doc.text_pos_at(node.range().start);
            GaitError::Xml {
                origin: origin.into(),
                line: p.row as usize,
                column: p.col as usize,
                message,
            }
        };
        let mut right = None;
        let mut left = None;
        for ef in doc
            .descendants()
            .filter(|n| n.has_tag_name("ExternalForce"))
        {
            let child = |tag: &str| {
                ef.children()
                    .find(|c| c.has_tag_name(tag))
                    .and_then(|c| c.text())
                    .map(|t| t.trim().to_string())
                    .filter(|t| !t.is_empty())
            };
            let disabled = child("isDisabled").is_some_and(|v| v == "true")
                || child("appliesForce").is_some_and(|v| v == "false");
            if disabled {
                continue;
            }
            let body = child("applied_to_body").ok_or_else(|| {
                at(
                    ef,
                    "ExternalForce has no <applied_to_body>; expected e.g. calcn_r".into(),
                )
            })?;
            let need = |tag: &str| {
                child(tag).ok_or_else(|| {
                    at(
                        ef,
                        format!("ExternalForce on {body} has no <{tag}> (column prefix)"),
                    )
                })
            };
            for frame in ["force_expressed_in_body", "point_expressed_in_body"] {
                if let Some(f) = child(frame)
                    && f != "ground"
                {
                    return Err(at(
                        ef,
                        format!("<{frame}> is {f:?}; only loads expressed in ground are supported"),
                    ));
                }
            }
            let cols = ForceColumns {
                force: need("force_identifier")?,
                point: need("point_identifier")?,
                torque: child("torque_identifier").unwrap_or_default(),
                body: body.clone(),
            };
            let b = body.to_ascii_lowercase();
            if b.ends_with("_r") || b.ends_with("right") {
                right = Some(cols);
            } else if b.ends_with("_l") || b.ends_with("left") {
                left = Some(cols);
            } else {
                return Err(at(
                    ef,
                    format!(
                        "cannot tell the foot of body {body:?}; expected a name ending _r or _l"
                    ),
                ));
            }
        }
        match (right, left) {
            (Some(right), Some(left)) => Ok(LoadMapping { right, left }),
            _ => Err(GaitError::Xml {
                origin: origin.into(),
                line: 1,
                column: 1,
                message: "need one enabled ExternalForce on a right body (…_r) and one on a \
                          left body (…_l)"
                    .into(),
            }),
        }
    }
}

/// One foot's load time series.
#[derive(Debug, Clone, PartialEq)]
pub struct FootLoad {
    /// Force on the foot, ground frame (N): x forward, y up, z lateral.
    pub force_n: Vec<[f64; 3]>,
    /// Centre of pressure, ground frame (m); `None` where the vertical force < threshold.
    pub cop_m: Vec<Option<[f64; 3]>>,
    /// Free torque (N·m); zeros if the file has no torque columns.
    pub torque_nm: Vec<[f64; 3]>,
}

impl FootLoad {
    /// Vertical force series (N).
    pub fn vertical_n(&self) -> Vec<f64> {
        self.force_n.iter().map(|f| f[1]).collect()
    }
}

/// Ground reaction forces of both feet on one time grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Grf {
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Right foot.
    pub right: FootLoad,
    /// Left foot.
    pub left: FootLoad,
    /// Threshold used for masking (N).
    pub threshold_n: f64,
}

fn triple<'a>(table: &'a Table, prefix: &str) -> Result<[&'a [f64]; 3], GaitError> {
    let pick = |axis: &str| -> Result<&'a [f64], GaitError> {
        let a = format!("{prefix}{axis}");
        if table.has(&a) {
            return table.column(&a);
        }
        table.column(&format!("{prefix}_{axis}"))
    };
    Ok([pick("x")?, pick("y")?, pick("z")?])
}

fn foot(table: &Table, c: &ForceColumns, threshold: f64) -> Result<FootLoad, GaitError> {
    let f = triple(table, &c.force)?;
    let p = triple(table, &c.point)?;
    let t = if c.torque.is_empty() {
        None
    } else {
        Some(triple(table, &c.torque)?)
    };
    let n = table.len();
    Ok(FootLoad {
        force_n: (0..n).map(|i| [f[0][i], f[1][i], f[2][i]]).collect(),
        cop_m: (0..n)
            .map(|i| (f[1][i] >= threshold).then(|| [p[0][i], p[1][i], p[2][i]]))
            .collect(),
        torque_nm: (0..n)
            .map(|i| t.map_or([0.0; 3], |t| [t[0][i], t[1][i], t[2][i]]))
            .collect(),
    })
}

impl Grf {
    /// Builds the per-foot series from a force table and a column map.
    pub fn from_table(
        table: &Table,
        map: &LoadMapping,
        threshold_n: f64,
    ) -> Result<Self, GaitError> {
        if !(threshold_n.is_finite() && threshold_n >= 0.0) {
            return Err(GaitError::InvalidParameter {
                name: "threshold_n".into(),
                value: threshold_n,
                expected: "a finite force ≥ 0 N".into(),
            });
        }
        Ok(Grf {
            time: table.time.clone(),
            right: foot(table, &map.right, threshold_n)?,
            left: foot(table, &map.left, threshold_n)?,
            threshold_n,
        })
    }

    /// Reads a force Storage; the map comes from `loads` if given, else from the `.xml` of
    /// the same stem beside the file if present, else from the labels
    /// ([`LoadMapping::guess`]).
    pub fn from_files(
        mot: &Path,
        loads: Option<&Path>,
        threshold_n: f64,
    ) -> Result<Self, GaitError> {
        let table = crate::storage::read_storage(mot, &crate::storage::ReadOptions::default())?;
        let beside = mot.with_extension("xml");
        let map = match loads {
            Some(x) => LoadMapping::from_external_loads(x)?,
            None if beside.is_file() => LoadMapping::from_external_loads(&beside)?,
            None => LoadMapping::guess(&table)?,
        };
        Self::from_table(&table, &map, threshold_n)
    }

    /// The load of one foot.
    pub fn foot(&self, foot: Foot) -> &FootLoad {
        match foot {
            Foot::Right => &self.right,
            Foot::Left => &self.left,
        }
    }
}
