//! OpenSim's function types of one variable, read from `.osim` XML and evaluated with their
//! first and second derivatives as OpenSim 4.6 evaluates them (`OpenSim/Common/*.cpp`,
//! Simbody `Function.h`):
//! - `Constant` (`<value>`); `LinearFunction` (`<coefficients>` slope, intercept: a·x + b);
//! - `PolynomialFunction` (`<coefficients>` from the highest power down, Horner's rule, as
//!   `SimTK::Function::Polynomial`);
//! - `SimmSpline` ([`SimmSpline`]); `NaturalCubicSpline` and `natCubicSpline` are read as a
//!   `SimmSpline`, because OpenSim itself renames them so (`RegisterTypes_osimCommon.cpp`:
//!   "the old NaturalCubicSpline … wasn't a natural cubic spline"), so a model says the same
//!   thing to both programs;
//! - `PiecewiseLinearFunction` (`<x>`, `<y>`: straight segments, extended beyond the ends with
//!   the end segments' slopes, second derivative 0);
//! - `GCVSpline` ([`GcvSpline`]: `<half_order>` m, the interpolating natural spline of degree
//!   2m − 1; a smoothing one, `error_variance` ≠ 0, is kept as unsupported);
//! - `MultiplierFunction` (`<scale>` × the `<function>` it wraps, derivatives scaled alike).
//!
//! Malformed coefficients (a wrong count, a number that is not finite, x not strictly
//! increasing, fewer knots than the type needs) are [`SizingError::Osim`] naming the file, the
//! line, the function element and its owner (the joint and axis, or the constraint). Any other
//! element is kept as [`AxisFunction::Unsupported`] with its name, so the model builder can say
//! which function it cannot use. Checked against OpenSim's own values in
//! `tests/osim_functions.rs` (`fixtures/opensim/rajagopal/opensim_functions.json`).

use roxmltree::Node;

use crate::error::SizingError;
use crate::gcv_spline::GcvSpline;
use crate::osim::{Ctx, child};
use crate::spline::SimmSpline;

/// A function of one coordinate (a `TransformAxis`'s or a coupler's).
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
    /// A `PolynomialFunction`: coefficients from the highest power down.
    Polynomial(Vec<f64>),
    /// A `PiecewiseLinearFunction` through its points.
    PiecewiseLinear {
        /// Abscissae, strictly increasing.
        x: Vec<f64>,
        /// Ordinates.
        y: Vec<f64>,
    },
    /// An interpolating `GCVSpline`.
    Gcv(GcvSpline),
    /// `scale ·` another function (a `MultiplierFunction` the reader does not fold).
    Multiplier {
        /// The scale.
        scale: f64,
        /// The wrapped function.
        function: Box<AxisFunction>,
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
            other => other.derivatives(q).map(|d| d.0),
        }
    }

    /// Value, first and second derivative at `q`, as OpenSim's `calcValue` and
    /// `calcDerivative` (None for unsupported functions).
    pub fn derivatives(&self, q: f64) -> Option<(f64, f64, f64)> {
        Some(match self {
            AxisFunction::Constant(v) => (*v, 0.0, 0.0),
            AxisFunction::Linear { a, b } => (a * q + b, *a, 0.0),
            AxisFunction::Spline { spline, scale } => (
                scale * spline.value(q),
                scale * spline.slope(q),
                scale * spline.second_derivative(q),
            ),
            AxisFunction::Polynomial(c) => polynomial(c, q),
            AxisFunction::PiecewiseLinear { x, y } => piecewise_linear(x, y, q),
            AxisFunction::Gcv(s) => (s.value(q), s.derivative(1, q), s.derivative(2, q)),
            AxisFunction::Multiplier { scale, function } => {
                let (v, d1, d2) = function.derivatives(q)?;
                (scale * v, scale * d1, scale * d2)
            }
            AxisFunction::Unsupported(_) => return None,
        })
    }
}

/// Horner's rule for the value and the first two derivatives (coefficients highest first).
fn polynomial(c: &[f64], q: f64) -> (f64, f64, f64) {
    let (mut v, mut d1, mut d2) = (0.0, 0.0, 0.0);
    for &a in c {
        d2 = d2 * q + 2.0 * d1;
        d1 = d1 * q + v;
        v = v * q + a;
    }
    (v, d1, d2)
}

/// OpenSim's `PiecewiseLinearFunction::calcValue`/`calcDerivative` (one point: a constant).
fn piecewise_linear(x: &[f64], y: &[f64], q: f64) -> (f64, f64, f64) {
    let n = x.len();
    if n < 2 {
        return (y[0], 0.0, 0.0);
    }
    let k = x.partition_point(|&v| v <= q).clamp(1, n - 1) - 1;
    let b = (y[k + 1] - y[k]) / (x[k + 1] - x[k]);
    (y[k] + (q - x[k]) * b, b, 0.0)
}

impl Ctx<'_, '_> {
    /// An error at `at` (a function element or one of its children) of function `f`.
    fn function_err(&self, f: Node, at: Node, owner: &str, msg: impl Into<String>) -> SizingError {
        let element = match f.attribute("name") {
            Some(n) => format!("{} name=\"{n}\"", f.tag_name().name()),
            None => f.tag_name().name().to_string(),
        };
        SizingError::Osim {
            origin: self.origin.into(),
            line: self.doc.text_pos_at(at.range().start).row,
            element,
            message: format!("{owner}: {}", msg.into()),
        }
    }

    /// The finite numbers of `f`'s child `<tag>`, at least `min` of them.
    fn values(&self, f: Node, tag: &str, owner: &str, min: usize) -> Result<Vec<f64>, SizingError> {
        let c = child(f, tag)
            .ok_or_else(|| self.function_err(f, f, owner, format!("missing <{tag}>")))?;
        let mut out = Vec::new();
        for t in c.text().unwrap_or("").split_whitespace() {
            match t.parse::<f64>() {
                Ok(v) if v.is_finite() => out.push(v),
                _ => {
                    return Err(self.function_err(
                        f,
                        c,
                        owner,
                        format!("<{tag}>: `{t}` is not a finite number"),
                    ));
                }
            }
        }
        if out.len() < min {
            return Err(self.function_err(
                f,
                c,
                owner,
                format!(
                    "<{tag}> needs at least {min} number(s), found {}",
                    out.len()
                ),
            ));
        }
        Ok(out)
    }

    /// Exactly `count` numbers in `<tag>`.
    fn exactly(
        &self,
        f: Node,
        tag: &str,
        owner: &str,
        count: usize,
    ) -> Result<Vec<f64>, SizingError> {
        let v = self.values(f, tag, owner, 0)?;
        if v.len() != count {
            let at = child(f, tag).unwrap_or(f);
            return Err(self.function_err(
                f,
                at,
                owner,
                format!("<{tag}> needs {count} number(s), found {}", v.len()),
            ));
        }
        Ok(v)
    }

    /// `<x>` and `<y>` of equal length ≥ `min`, x strictly increasing.
    fn knots(&self, f: Node, owner: &str, min: usize) -> Result<(Vec<f64>, Vec<f64>), SizingError> {
        let x = self.values(f, "x", owner, 0)?;
        let y = self.values(f, "y", owner, 0)?;
        if x.len() != y.len() || x.len() < min {
            return Err(self.function_err(
                f,
                f,
                owner,
                format!("needs at least {min} knots with as many <y> as <x> values, found {} x and {} y", x.len(), y.len()),
            ));
        }
        if let Some(i) = (1..x.len()).find(|&i| x[i] <= x[i - 1]) {
            let at = child(f, "x").unwrap_or(f);
            return Err(self.function_err(
                f,
                at,
                owner,
                format!(
                    "<x> must be strictly increasing: x[{i}] = {} does not exceed x[{}] = {}",
                    x[i],
                    i - 1,
                    x[i - 1]
                ),
            ));
        }
        Ok((x, y))
    }

    /// Reads function element `f`; `owner` names who uses it, for messages.
    pub(crate) fn function(&self, f: Node, owner: &str) -> Result<AxisFunction, SizingError> {
        Ok(match f.tag_name().name() {
            "Constant" => AxisFunction::Constant(self.exactly(f, "value", owner, 1)?[0]),
            "LinearFunction" => {
                let c = self.exactly(f, "coefficients", owner, 2)?;
                AxisFunction::Linear { a: c[0], b: c[1] }
            }
            "PolynomialFunction" => {
                AxisFunction::Polynomial(self.values(f, "coefficients", owner, 1)?)
            }
            "SimmSpline" | "NaturalCubicSpline" | "natCubicSpline" => {
                let (x, y) = self.knots(f, owner, 2)?;
                let spline = SimmSpline::new(x, y)
                    .map_err(|e| self.function_err(f, f, owner, e.to_string()))?;
                AxisFunction::Spline { spline, scale: 1.0 }
            }
            "PiecewiseLinearFunction" => {
                let (x, y) = self.knots(f, owner, 1)?;
                AxisFunction::PiecewiseLinear { x, y }
            }
            "GCVSpline" => {
                let m = self.exactly(f, "half_order", owner, 1)?[0];
                if !(m.fract() == 0.0 && (1.0..=4.0).contains(&m)) {
                    let at = child(f, "half_order").unwrap_or(f);
                    return Err(self.function_err(
                        f,
                        at,
                        owner,
                        format!("<half_order> must be 1, 2, 3 or 4 (degree 1, 3, 5, 7), got {m}"),
                    ));
                }
                let var = match child(f, "error_variance") {
                    Some(_) => self.exactly(f, "error_variance", owner, 1)?[0],
                    None => 0.0,
                };
                if var != 0.0 {
                    return Ok(AxisFunction::Unsupported(format!(
                        "GCVSpline with error_variance {var} (a smoothing spline; only the interpolating one, error_variance 0, is)"
                    )));
                }
                let (x, y) = self.knots(f, owner, 2 * m as usize)?;
                let s = GcvSpline::new(m as usize, &x, &y)
                    .map_err(|e| self.function_err(f, f, owner, e.to_string()))?;
                AxisFunction::Gcv(s)
            }
            "MultiplierFunction" => {
                let scale = self.exactly(f, "scale", owner, 1)?[0];
                let holder = child(f, "function")
                    .ok_or_else(|| self.function_err(f, f, owner, "missing <function>"))?;
                let inner = holder.children().find(|c| c.is_element()).ok_or_else(|| {
                    self.function_err(f, holder, owner, "<function> holds no function")
                })?;
                match self.function(inner, owner)? {
                    AxisFunction::Constant(v) => AxisFunction::Constant(scale * v),
                    AxisFunction::Linear { a, b } => AxisFunction::Linear {
                        a: scale * a,
                        b: scale * b,
                    },
                    AxisFunction::Spline { spline, scale: s } => AxisFunction::Spline {
                        spline,
                        scale: s * scale,
                    },
                    AxisFunction::Multiplier { scale: s, function } => AxisFunction::Multiplier {
                        scale: s * scale,
                        function,
                    },
                    u @ AxisFunction::Unsupported(_) => u,
                    other => AxisFunction::Multiplier {
                        scale,
                        function: Box::new(other),
                    },
                }
            }
            other => AxisFunction::Unsupported(other.to_string()),
        })
    }
}

/// Reads one function element on its own (the text's root element, or the first element
/// inside an `<OpenSimDocument>`); `origin` names the text in errors.
pub fn function_from_xml(text: &str, origin: &str) -> Result<AxisFunction, SizingError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| SizingError::Xml {
        origin: origin.into(),
        line: e.pos().row,
        column: e.pos().col,
        message: e.to_string(),
    })?;
    let cx = Ctx { doc: &doc, origin };
    let root = doc.root_element();
    let f = if root.has_tag_name("OpenSimDocument") {
        root.children()
            .find(|c| c.is_element())
            .ok_or_else(|| cx.err(root, "holds no function"))?
    } else {
        root
    };
    cx.function(f, "function")
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn polynomial_value_and_derivatives_are_the_closed_form() {
        // p = 0.5 x⁴ − 2x³ + 0.25x − 3: p′ = 2x³ − 6x² + 0.25, p″ = 6x² − 12x.
        let c = [0.5, -2.0, 0.0, 0.25, -3.0];
        for x in [-1.7, -0.3, 0.0, 0.8, 2.4] {
            let (v, d1, d2) = polynomial(&c, x);
            assert_relative_eq!(
                v,
                0.5 * x.powi(4) - 2.0 * x.powi(3) + 0.25 * x - 3.0,
                epsilon = 1e-13
            );
            assert_relative_eq!(d1, 2.0 * x.powi(3) - 6.0 * x * x + 0.25, epsilon = 1e-13);
            assert_relative_eq!(d2, 6.0 * x * x - 12.0 * x, epsilon = 1e-13);
        }
        assert_eq!(polynomial(&[2.5], 7.0), (2.5, 0.0, 0.0));
    }

    #[test]
    fn piecewise_linear_interpolates_and_extends_with_the_end_slopes() {
        let (x, y) = ([0.0, 1.0, 3.0], [1.0, 3.0, 2.0]);
        assert_eq!(piecewise_linear(&x, &y, 0.5), (2.0, 2.0, 0.0));
        assert_eq!(piecewise_linear(&x, &y, 2.0), (2.5, -0.5, 0.0));
        assert_eq!(piecewise_linear(&x, &y, -1.0), (-1.0, 2.0, 0.0));
        assert_eq!(piecewise_linear(&x, &y, 5.0), (1.0, -0.5, 0.0));
        assert_eq!(piecewise_linear(&[1.0], &[4.0], -3.0), (4.0, 0.0, 0.0));
    }
}
