//! Reader of OpenSim 4 model files (`.osim`, XML): bodies, joints and coordinate couplers, as
//! far as the sizing models need them.
//!
//! Read: every `<Body>` of the `<BodySet>` (`mass`, `mass_center` x y z, `inertia`
//! Ixx Iyy Izz Ixy Ixz Iyz about the COM in the body frame); every joint of the `<JointSet>`
//! (its element name is its type: `PinJoint`, `WeldJoint`, `CustomJoint`, …), its
//! `socket_parent_frame`/`socket_child_frame` resolved through the joint's own
//! `PhysicalOffsetFrame`s (`socket_parent` body path, `translation`, `orientation`), its
//! coordinates, and for a `CustomJoint` the six `TransformAxis` functions (OpenSim's function
//! types, [`crate::osim_function`]); every `CoordinateCouplerConstraint` of the
//! `<ConstraintSet>` ([`crate::coupler`]). A function this reader does not evaluate is kept as
//! [`AxisFunction::Unsupported`] with its element name, so the model builder can say which
//! function it cannot use; malformed coefficients are an error naming the function and its
//! owner. The OpenSim 3 format (`<joint>` inside `<Body>`) is reported as unsupported.
//! Errors carry the file, the line and the element.

use roxmltree::{Document, Node};

use crate::coupler::Coupler;
use crate::error::SizingError;
pub use crate::osim_function::AxisFunction;

/// One rigid body of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimBody {
    /// Body name (`femur_r`).
    pub name: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the body frame, m.
    pub com_m: [f64; 3],
    /// Inertia about the COM, body axes: Ixx, Iyy, Izz, Ixy, Ixz, Iyz (kg·m²).
    pub inertia_kgm2: [f64; 6],
}

/// A joint frame: a fixed offset from a body's origin.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimFrame {
    /// Body the frame is fixed to (`ground` for the ground).
    pub body: String,
    /// Origin of the frame in the body frame, m.
    pub translation_m: [f64; 3],
    /// Body-fixed x-y-z rotation of the frame, rad.
    pub orientation_rad: [f64; 3],
}

/// One `TransformAxis` of a `CustomJoint`'s `SpatialTransform`.
#[derive(Debug, Clone, PartialEq)]
pub struct TransformAxis {
    /// `rotation1..3` or `translation1..3`.
    pub name: String,
    /// Coordinates the function depends on (empty: constant).
    pub coordinates: Vec<String>,
    /// Axis, in the parent frame.
    pub axis: [f64; 3],
    /// The function of the coordinate.
    pub function: AxisFunction,
    /// The function element is a `LinearFunction` of slope ±1: OpenSim's test for a pure
    /// rotation or translation, which sets the coordinate's motion type (`CustomJoint.cpp`).
    pub unit_linear: bool,
}

/// One joint of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimJoint {
    /// Joint name (`knee_r`).
    pub name: String,
    /// Element name = joint type (`PinJoint`, `CustomJoint`, `WeldJoint`, …).
    pub kind: String,
    /// Frame on the parent body.
    pub parent: OsimFrame,
    /// Frame on the child body.
    pub child: OsimFrame,
    /// Coordinate names, in order.
    pub coordinates: Vec<String>,
    /// The six transform axes of a `CustomJoint` (empty for other types).
    pub transform: Vec<TransformAxis>,
    /// 1-based line of the joint element (for messages).
    pub line: u32,
}

/// The parts of an OpenSim model that sizing uses.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimModel {
    /// File name (or `<string>`), for messages.
    pub origin: String,
    /// Model name attribute.
    pub name: String,
    /// Gravity vector in ground, m/s².
    pub gravity_mps2: [f64; 3],
    /// Bodies in file order.
    pub bodies: Vec<OsimBody>,
    /// Joints in file order.
    pub joints: Vec<OsimJoint>,
    /// The `CoordinateCouplerConstraint`s of the `<ConstraintSet>`, in file order.
    pub couplers: Vec<Coupler>,
}

impl OsimModel {
    /// Reads and parses an `.osim` file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, SizingError> {
        let text = biped_model::read_text(path).map_err(|source| SizingError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_str(&text, &path.display().to_string())
    }

    /// Parses `.osim` text; `origin` names the source in errors.
    pub fn from_str(text: &str, origin: &str) -> Result<Self, SizingError> {
        let doc = Document::parse(text).map_err(|e| {
            let p = e.pos();
            SizingError::Xml {
                origin: origin.into(),
                line: p.row,
                column: p.col,
                message: e.to_string(),
            }
        })?;
        let cx = Ctx { doc: &doc, origin };
        let model = doc
            .root_element()
            .children()
            .find(|n| n.has_tag_name("Model"))
            .ok_or_else(|| {
                cx.err(
                    doc.root_element(),
                    "no <Model> element: not an OpenSim model",
                )
            })?;
        let body_set = child(model, "BodySet")
            .ok_or_else(|| cx.err(model, "no <BodySet>: the model has no bodies"))?;
        let joint_set = child(model, "JointSet").ok_or_else(|| {
            cx.err(
                model,
                "no <JointSet>: OpenSim 3 models (joints inside bodies) are not supported; \
                 open and re-save the model in OpenSim 4",
            )
        })?;
        let gravity_mps2 = match child(model, "gravity") {
            Some(g) => cx.vec3(g)?,
            None => [0.0, -9.80665, 0.0],
        };
        let mut bodies = Vec::new();
        for b in objects(body_set).filter(|n| n.has_tag_name("Body")) {
            bodies.push(cx.body(b)?);
        }
        let mut joints = Vec::new();
        for j in objects(joint_set) {
            joints.push(cx.joint(j)?);
        }
        let couplers = cx.couplers(model)?;
        Ok(OsimModel {
            origin: origin.into(),
            name: model.attribute("name").unwrap_or("").to_string(),
            gravity_mps2,
            bodies,
            joints,
            couplers,
        })
    }

    /// The body named `name`, if any.
    pub fn body(&self, name: &str) -> Option<&OsimBody> {
        self.bodies.iter().find(|b| b.name == name)
    }

    /// The joint named `name`, if any.
    pub fn joint(&self, name: &str) -> Option<&OsimJoint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The joint whose child frame is on body `child`, if any.
    pub fn joint_to(&self, child: &str) -> Option<&OsimJoint> {
        self.joints.iter().find(|j| j.child.body == child)
    }

    /// The enforced coupler whose dependent coordinate is `coordinate`, if any.
    pub fn coupler_of(&self, coordinate: &str) -> Option<&Coupler> {
        self.couplers
            .iter()
            .find(|c| c.enforced && c.dependent == coordinate)
    }

    /// Sum of all body masses, kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass_kg).sum()
    }
}

pub(crate) fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(tag))
}

pub(crate) fn objects<'a, 'i>(set: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    child(set, "objects")
        .into_iter()
        .flat_map(|o| o.children().filter(|c| c.is_element()))
}

/// The document being read and its name, for messages.
pub(crate) struct Ctx<'d, 'i> {
    pub(crate) doc: &'d Document<'i>,
    pub(crate) origin: &'d str,
}

impl Ctx<'_, '_> {
    pub(crate) fn err(&self, n: Node, message: impl Into<String>) -> SizingError {
        let line = self.doc.text_pos_at(n.range().start).row;
        let element = match n.attribute("name") {
            Some(name) => format!("{} name=\"{}\"", n.tag_name().name(), name),
            None => n.tag_name().name().to_string(),
        };
        SizingError::Osim {
            origin: self.origin.into(),
            line,
            element,
            message: message.into(),
        }
    }

    fn numbers(&self, n: Node) -> Result<Vec<f64>, SizingError> {
        let text = n.text().unwrap_or("");
        text.split_whitespace()
            .map(|t| {
                t.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| self.err(n, format!("`{t}` is not a finite number")))
            })
            .collect()
    }

    pub(crate) fn fixed<const N: usize>(&self, n: Node) -> Result<[f64; N], SizingError> {
        let v = self.numbers(n)?;
        v.clone()
            .try_into()
            .map_err(|_| self.err(n, format!("expected {N} numbers, found {}", v.len())))
    }

    fn vec3(&self, n: Node) -> Result<[f64; 3], SizingError> {
        self.fixed::<3>(n)
    }

    pub(crate) fn required<'a, 'i>(
        &self,
        n: Node<'a, 'i>,
        tag: &str,
    ) -> Result<Node<'a, 'i>, SizingError> {
        child(n, tag).ok_or_else(|| self.err(n, format!("missing <{tag}>")))
    }

    fn body(&self, b: Node) -> Result<OsimBody, SizingError> {
        let name = b
            .attribute("name")
            .ok_or_else(|| self.err(b, "a <Body> needs a name attribute"))?
            .to_string();
        let mass = self.fixed::<1>(self.required(b, "mass")?)?[0];
        if mass < 0.0 {
            return Err(self.err(b, format!("mass must be ≥ 0 kg, got {mass}")));
        }
        Ok(OsimBody {
            name,
            mass_kg: mass,
            com_m: self.vec3(self.required(b, "mass_center")?)?,
            inertia_kgm2: self.fixed::<6>(self.required(b, "inertia")?)?,
        })
    }

    fn joint(&self, j: Node) -> Result<OsimJoint, SizingError> {
        let name = j
            .attribute("name")
            .ok_or_else(|| self.err(j, "a joint needs a name attribute"))?
            .to_string();
        let frames: Vec<Node> = child(j, "frames")
            .map(|f| f.children().filter(|c| c.is_element()).collect())
            .unwrap_or_default();
        let frame = |socket: &str| -> Result<OsimFrame, SizingError> {
            let s = self.required(j, socket)?;
            let path = s.text().unwrap_or("").trim();
            if let Some(f) = frames.iter().find(|f| {
                f.attribute("name") == Some(path)
                    || path.ends_with(&format!("/{}", f.attribute("name").unwrap_or("\0")))
            }) {
                let parent = self.required(*f, "socket_parent")?;
                Ok(OsimFrame {
                    body: last_component(parent.text().unwrap_or("")),
                    translation_m: self.vec3(self.required(*f, "translation")?)?,
                    orientation_rad: self.vec3(self.required(*f, "orientation")?)?,
                })
            } else if path.is_empty() {
                Err(self.err(s, "empty frame path"))
            } else {
                // A socket may name a body directly (`/bodyset/femur_r`, `/ground`).
                Ok(OsimFrame {
                    body: last_component(path),
                    translation_m: [0.0; 3],
                    orientation_rad: [0.0; 3],
                })
            }
        };
        let parent = frame("socket_parent_frame")?;
        let child_frame = frame("socket_child_frame")?;
        let coordinates = child(j, "coordinates")
            .map(|c| {
                c.children()
                    .filter(|n| n.has_tag_name("Coordinate"))
                    .filter_map(|n| n.attribute("name").map(String::from))
                    .collect()
            })
            .unwrap_or_default();
        let mut transform = Vec::new();
        if let Some(st) = child(j, "SpatialTransform") {
            for ax in st.children().filter(|n| n.has_tag_name("TransformAxis")) {
                transform.push(self.axis(ax, &name)?);
            }
        }
        Ok(OsimJoint {
            name,
            kind: j.tag_name().name().to_string(),
            parent,
            child: child_frame,
            coordinates,
            transform,
            line: self.doc.text_pos_at(j.range().start).row,
        })
    }

    fn axis(&self, ax: Node, joint: &str) -> Result<TransformAxis, SizingError> {
        let coordinates: Vec<String> = child(ax, "coordinates")
            .and_then(|c| c.text())
            .map(|t| t.split_whitespace().map(String::from).collect())
            .unwrap_or_default();
        let f = ax
            .children()
            .find(|c| c.is_element() && c.attribute("name") == Some("function"))
            .ok_or_else(|| self.err(ax, "missing its function"))?;
        let name = ax.attribute("name").unwrap_or("").to_string();
        let owner = format!(
            "function of joint `{joint}`, {name} (coordinate {})",
            if coordinates.is_empty() {
                "none".to_string()
            } else {
                coordinates.join(", ")
            }
        );
        let function = self.function(f, &owner)?;
        let unit_linear = f.has_tag_name("LinearFunction")
            && matches!(function, AxisFunction::Linear { a, .. } if a == 1.0 || a == -1.0);
        Ok(TransformAxis {
            name,
            coordinates,
            axis: self.vec3(self.required(ax, "axis")?)?,
            function,
            unit_linear,
        })
    }
}

fn last_component(path: &str) -> String {
    path.trim().rsplit('/').next().unwrap_or("").to_string()
}
