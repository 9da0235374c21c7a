//! Reader of OpenSim 4 model files (`.osim`, XML): bodies and joints, as far as the planar
//! sizing model needs them.
//!
//! Read: every `<Body>` of the `<BodySet>` (`mass`, `mass_center` x y z, `inertia`
//! Ixx Iyy Izz Ixy Ixz Iyz about the COM in the body frame); every joint of the `<JointSet>`
//! (its element name is its type: `PinJoint`, `WeldJoint`, `CustomJoint`, …), its
//! `socket_parent_frame`/`socket_child_frame` resolved through the joint's own
//! `PhysicalOffsetFrame`s (`socket_parent` body path, `translation`, `orientation`), its
//! coordinates, and for a `CustomJoint` the six `TransformAxis` functions (`Constant`,
//! `LinearFunction`, `SimmSpline`, `MultiplierFunction` of those). Anything else is kept as
//! [`AxisFunction::Unsupported`] with its element name, so the model builder can say which
//! function it cannot use. The OpenSim 3 format (`<joint>` inside `<Body>`) is reported as
//! unsupported. Errors carry the file, the line and the element.

use roxmltree::{Document, Node};

use crate::error::SizingError;
use crate::spline::SimmSpline;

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

/// A function of one coordinate along one `TransformAxis` of a `CustomJoint`.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisFunction {
    /// A constant value.
    Constant(f64),
    /// `a·q + b`.
    Linear {
        /// Slope.
        a: f64,
        /// Intercept.
        b: f64,
    },
    /// `scale · spline(q)` (a bare `SimmSpline` has scale 1).
    Spline {
        /// The spline.
        spline: SimmSpline,
        /// The `MultiplierFunction` scale.
        scale: f64,
    },
    /// A function type this reader does not evaluate (element name kept for the message).
    Unsupported(String),
}

impl AxisFunction {
    /// Value at `q` (None for unsupported functions).
    pub fn value(&self, q: f64) -> Option<f64> {
        match self {
            AxisFunction::Constant(v) => Some(*v),
            AxisFunction::Linear { a, b } => Some(a * q + b),
            AxisFunction::Spline { spline, scale } => Some(scale * spline.value(q)),
            AxisFunction::Unsupported(_) => None,
        }
    }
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
        Ok(OsimModel {
            origin: origin.into(),
            name: model.attribute("name").unwrap_or("").to_string(),
            gravity_mps2,
            bodies,
            joints,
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

    /// Sum of all body masses, kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass_kg).sum()
    }
}

fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(tag))
}

fn objects<'a, 'i>(set: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    child(set, "objects")
        .into_iter()
        .flat_map(|o| o.children().filter(|c| c.is_element()))
}

struct Ctx<'d, 'i> {
    doc: &'d Document<'i>,
    origin: &'d str,
}

impl Ctx<'_, '_> {
    fn err(&self, n: Node, message: impl Into<String>) -> SizingError {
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

    fn fixed<const N: usize>(&self, n: Node) -> Result<[f64; N], SizingError> {
        let v = self.numbers(n)?;
        v.clone()
            .try_into()
            .map_err(|_| self.err(n, format!("expected {N} numbers, found {}", v.len())))
    }

    fn vec3(&self, n: Node) -> Result<[f64; 3], SizingError> {
        self.fixed::<3>(n)
    }

    fn required<'a, 'i>(&self, n: Node<'a, 'i>, tag: &str) -> Result<Node<'a, 'i>, SizingError> {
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
                transform.push(self.axis(ax)?);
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

    fn axis(&self, ax: Node) -> Result<TransformAxis, SizingError> {
        let coordinates = child(ax, "coordinates")
            .and_then(|c| c.text())
            .map(|t| t.split_whitespace().map(String::from).collect())
            .unwrap_or_default();
        let f = ax
            .children()
            .find(|c| c.is_element() && c.attribute("name") == Some("function"))
            .ok_or_else(|| self.err(ax, "missing its function"))?;
        Ok(TransformAxis {
            name: ax.attribute("name").unwrap_or("").to_string(),
            coordinates,
            axis: self.vec3(self.required(ax, "axis")?)?,
            function: self.function(f)?,
        })
    }

    fn function(&self, f: Node) -> Result<AxisFunction, SizingError> {
        Ok(match f.tag_name().name() {
            "Constant" => AxisFunction::Constant(self.fixed::<1>(self.required(f, "value")?)?[0]),
            "LinearFunction" => {
                let [a, b] = self.fixed::<2>(self.required(f, "coefficients")?)?;
                AxisFunction::Linear { a, b }
            }
            "SimmSpline" => AxisFunction::Spline {
                spline: self.spline(f)?,
                scale: 1.0,
            },
            "MultiplierFunction" => {
                let scale = self.fixed::<1>(self.required(f, "scale")?)?[0];
                let inner = self
                    .required(f, "function")?
                    .children()
                    .find(|c| c.is_element())
                    .ok_or_else(|| self.err(f, "<function> holds no function"))?;
                match self.function(inner)? {
                    AxisFunction::Constant(v) => AxisFunction::Constant(scale * v),
                    AxisFunction::Linear { a, b } => AxisFunction::Linear {
                        a: scale * a,
                        b: scale * b,
                    },
                    AxisFunction::Spline { spline, scale: s } => AxisFunction::Spline {
                        spline,
                        scale: s * scale,
                    },
                    u @ AxisFunction::Unsupported(_) => u,
                }
            }
            other => AxisFunction::Unsupported(other.to_string()),
        })
    }

    fn spline(&self, f: Node) -> Result<SimmSpline, SizingError> {
        let x = self.numbers(self.required(f, "x")?)?;
        let y = self.numbers(self.required(f, "y")?)?;
        SimmSpline::new(x, y).map_err(|e| self.err(f, e.to_string()))
    }
}

fn last_component(path: &str) -> String {
    path.trim().rsplit('/').next().unwrap_or("").to_string()
}
