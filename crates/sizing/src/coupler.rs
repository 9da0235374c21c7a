//! OpenSim's `CoordinateCouplerConstraint` and coordinate motion types, as far as inverse
//! dynamics of a joint tree needs them.
//!
//! A coupler makes its dependent coordinate a function of its independent one:
//! `q_d = scale_factor · f(q_i)` (`CoordinateCouplerConstraint.cpp`: the constraint error is
//! `scale · f(q_i) − q_d`), so its rate and acceleration follow by the chain rule,
//! `q̇_d = s f′ q̇_i`, `q̈_d = s (f″ q̇_i² + f′ q̈_i)`. The 3-D pipeline ([`crate::human3`])
//! computes every enforced coupler's dependent coordinate so (the file's column for it, if
//! any, is not read) — the Rajagopal models' patella (`knee_angle_r_beta`, the patellofemoral
//! joint) follows the walker knee's `knee_angle_r` this way. Like OpenSim's
//! InverseDynamicsTool (`calcResidualForceIgnoringConstraints`) the generalised forces are then
//! those of the unconstrained tree, one per coordinate; [`Coupling::fold`] adds a dependent
//! coordinate's force to its independent one by virtual work (`Q_i + s f′ Q_d`), the load the
//! independent coordinate carries when the coupler holds.
//!
//! Motion types (the `_moment`/`_force` suffix of OpenSim's output): `CustomJoint.cpp` makes a
//! coordinate *rotational* when the last of its axes (rotation1…3, translation1…3) whose
//! function is a `LinearFunction` of slope ±1 is a rotation, *translational* when it is a
//! translation, and *coupled* when it has no such axis; a `PinJoint`'s is rotational.
//! OpenSim writes `_moment` for rotational coordinates and `_force` for all others.

use roxmltree::Node;

use crate::error::SizingError;
use crate::osim::{Ctx, OsimModel, child, objects};
use crate::osim_function::AxisFunction;

/// One `CoordinateCouplerConstraint`.
#[derive(Debug, Clone, PartialEq)]
pub struct Coupler {
    /// Constraint name.
    pub name: String,
    /// The coordinate it sets.
    pub dependent: String,
    /// The coordinates it reads (one can be evaluated).
    pub independent: Vec<String>,
    /// `coupled_coordinates_function`.
    pub function: AxisFunction,
    /// `scale_factor` (default 1).
    pub scale: f64,
    /// `isEnforced` (default true; OpenSim 3's `isDisabled` negated).
    pub enforced: bool,
    /// 1-based line of the constraint element.
    pub line: u32,
}

/// A coupler resolved onto a tree's coordinate indices.
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// Index of the dependent coordinate.
    pub dependent: usize,
    /// Index of the independent coordinate.
    pub independent: usize,
    /// The coupler.
    pub coupler: Coupler,
}

impl Coupler {
    /// (q_d, q̇_d, q̈_d) from the independent coordinate's (module header); None if the
    /// function cannot be evaluated.
    pub fn coupled(&self, q: f64, qd: f64, qdd: f64) -> Option<(f64, f64, f64)> {
        let (f, f1, f2) = self.function.derivatives(q)?;
        let s = self.scale;
        Some((s * f, s * f1 * qd, s * (f2 * qd * qd + f1 * qdd)))
    }

    fn error(&self, m: &OsimModel, message: String) -> SizingError {
        SizingError::Osim {
            origin: m.origin.clone(),
            line: self.line,
            element: format!("CoordinateCouplerConstraint name=\"{}\"", self.name),
            message,
        }
    }
}

impl Coupling {
    /// Adds the dependent coordinate's generalised force to the independent one's by virtual
    /// work, given the independent coordinate's value `q_i` (module header).
    pub fn fold(&self, q_i: f64, generalised: &mut [f64]) {
        let slope = self
            .coupler
            .function
            .derivatives(q_i)
            .map_or(0.0, |d| d.1 * self.coupler.scale);
        generalised[self.independent] += slope * generalised[self.dependent];
    }
}

/// The enforced couplers of `m` whose dependent coordinate is in `coordinates`, each after the
/// couplers its independent coordinate depends on. A coupler with an unsupported function,
/// other than one independent coordinate, an independent coordinate that is not in
/// `coordinates`, or a cycle is an error naming the constraint.
pub fn resolve(m: &OsimModel, coordinates: &[String]) -> Result<Vec<Coupling>, SizingError> {
    let index = |n: &str| coordinates.iter().position(|c| c == n);
    let mut pending: Vec<&Coupler> = m
        .couplers
        .iter()
        .filter(|c| c.enforced && index(&c.dependent).is_some())
        .collect();
    for c in &pending {
        if let AxisFunction::Unsupported(f) = &c.function {
            return Err(c.error(
                m,
                format!("coupled_coordinates_function {f} is not supported"),
            ));
        }
        if c.independent.len() != 1 {
            return Err(c.error(
                m,
                format!(
                    "couples {} to {} independent coordinates ({}); one can be evaluated",
                    c.dependent,
                    c.independent.len(),
                    c.independent.join(", ")
                ),
            ));
        }
        if index(&c.independent[0]).is_none() {
            return Err(c.error(
                m,
                format!(
                    "independent coordinate `{}` is not a coordinate of the model's joints",
                    c.independent[0]
                ),
            ));
        }
    }
    let mut out: Vec<Coupling> = Vec::new();
    while !pending.is_empty() {
        let before = pending.len();
        pending.retain(|c| {
            let ind = &c.independent[0];
            let waits = pending_dependent(&out, m, ind, coordinates);
            if waits {
                return true;
            }
            out.push(Coupling {
                dependent: index(&c.dependent).unwrap_or(0),
                independent: index(ind).unwrap_or(0),
                coupler: (*c).clone(),
            });
            false
        });
        if pending.len() == before {
            return Err(pending[0].error(m, "couplers form a cycle".into()));
        }
    }
    Ok(out)
}

/// Whether `coordinate` is the dependent of an enforced coupler not yet in `done`.
fn pending_dependent(
    done: &[Coupling],
    m: &OsimModel,
    coordinate: &str,
    coordinates: &[String],
) -> bool {
    m.coupler_of(coordinate).is_some()
        && coordinates.iter().any(|c| c == coordinate)
        && !done.iter().any(|d| d.coupler.dependent == coordinate)
}

/// Whether OpenSim makes `coordinate` rotational (its generalised force a `_moment`; module
/// header). Coordinates of no joint count as rotational.
pub fn opensim_rotational(m: &OsimModel, coordinate: &str) -> bool {
    let Some(j) = m
        .joints
        .iter()
        .find(|j| j.coordinates.iter().any(|c| c == coordinate))
    else {
        return true;
    };
    if j.kind != "CustomJoint" {
        return j.kind != "SliderJoint";
    }
    let mut axes: Vec<_> = j
        .transform
        .iter()
        .filter(|a| a.coordinates.iter().any(|c| c == coordinate))
        .collect();
    let order = |n: &str| (u8::from(n.starts_with("translation")), n.to_string());
    axes.sort_by_key(|a| order(&a.name));
    let mut rotational = None;
    for a in axes {
        if a.unit_linear {
            rotational = Some(a.name.starts_with("rotation"));
        }
    }
    rotational.unwrap_or(false)
}

impl Ctx<'_, '_> {
    /// The `CoordinateCouplerConstraint`s of `model`'s `<ConstraintSet>` (others are skipped:
    /// OpenSim's inverse dynamics ignores constraints).
    pub(crate) fn couplers(&self, model: Node) -> Result<Vec<Coupler>, SizingError> {
        let Some(set) = child(model, "ConstraintSet") else {
            return Ok(Vec::new());
        };
        let mut out = Vec::new();
        for c in objects(set).filter(|n| n.has_tag_name("CoordinateCouplerConstraint")) {
            let name = c.attribute("name").unwrap_or("").to_string();
            let text = |tag: &str| {
                child(c, tag)
                    .and_then(|n| n.text())
                    .map(|t| t.trim().to_string())
            };
            let dependent = text("dependent_coordinate_name")
                .filter(|t| !t.is_empty())
                .ok_or_else(|| self.err(c, "missing <dependent_coordinate_name>"))?;
            let independent: Vec<String> = text("independent_coordinate_names")
                .map(|t| t.split_whitespace().map(String::from).collect())
                .unwrap_or_default();
            let enforced = match (text("isEnforced"), text("isDisabled")) {
                (Some(e), _) => e != "false",
                (None, Some(d)) => d != "true",
                (None, None) => true,
            };
            let scale = match child(c, "scale_factor") {
                Some(n) => self.fixed::<1>(n)?[0],
                None => 1.0,
            };
            let holder = self.required(c, "coupled_coordinates_function")?;
            let f = holder
                .children()
                .find(|n| n.is_element())
                .ok_or_else(|| self.err(holder, "holds no function"))?;
            let owner = format!(
                "coupled_coordinates_function of CoordinateCouplerConstraint `{name}` ({dependent} of {})",
                independent.join(", ")
            );
            out.push(Coupler {
                function: self.function(f, &owner)?,
                name,
                dependent,
                independent,
                scale,
                enforced,
                line: self.doc.text_pos_at(c.range().start).row,
            });
        }
        Ok(out)
    }
}
