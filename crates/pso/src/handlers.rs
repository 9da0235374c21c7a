//! What happens when a move takes a particle out of the box `lo ≤ x ≤ hi`: the position
//! rule ([`Boundary`]) and the velocity rule ([`VelocityHandler`]).
//!
//! Position rules, for a coordinate with previous position `x₀` (inside) that moved to `x`
//! outside `[lo, hi]` (range `r = hi − lo`); the definitions are pyswarms 1.3.0's,
//! `pyswarms/backend/handlers.py`, class `BoundaryHandler`:
//! - `nearest` ([`Boundary::Clip`]): `x ← clamp(x, lo, hi)` (also the report's rule, §4.1).
//! - `reflective` ([`Boundary::Reflect`]): `x ← 2·hi − x` (or `2·lo − x`) repeated until
//!   inside, i.e. a triangle wave of period `2r`.
//! - `periodic`: `x > hi → lo + (x − hi) mod r`, `x < lo → hi − (lo − x) mod r` (a torus).
//! - `intermediate`: `x ← (x₀ + hi)/2` (or `(x₀ + lo)/2`): half-way from where it came.
//! - `shrink` (per particle): the whole move `δ = x − x₀` is shortened to `x₀ + σ·δ` with
//!   `σ = min_j (bound_j − x₀_j)/δ_j` over the coordinates that left, so the particle
//!   stops on the box face it crossed first.
//! - `random` (per particle): every coordinate of a particle that left is re-drawn
//!   uniformly in the box. (pyswarms draws *one* vector for all particles that left on
//!   the same side in an iteration; here each particle gets its own draw.)
//! - `clip-reset-velocity` ([`Boundary::ClipResetVelocity`]): `nearest` with `v ← −0.5·v`,
//!   SPSO-2011's confinement (Clerc 2012, hal-00764996).
//!
//! Velocity rules, applied after the position rule to each coordinate that left (every
//! coordinate of the particle for `shrink` and `random`, which move it as a whole); names
//! and `z = 0.5` from pyswarms' `VelocityHandler`, definitions as in Helwig, Branke &
//! Mostaghim, "Experimental analysis of bound handling techniques in particle swarm
//! optimization", IEEE TEC 17(2), 2013, doi:10.1109/TEVC.2012.2189404:
//! `unmodified` (v kept), `zero` (v ← 0), `invert` (v ← −z·v), `adjust` (v ← x − x₀, the
//! move actually made). pyswarms tests "left the box" on the position *before* the move,
//! which its own position rules always keep inside, so there `zero` and `invert` never
//! fire; here they act on the move that left.
//!
//! A non-finite position (only from an exploding, unlimited velocity) is put on the nearer
//! bound (`lo` for NaN) with its velocity zeroed, whatever the rule.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::PsoError;

/// Position rule at the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Boundary {
    /// Clamp to the nearer bound (pyswarms `nearest`; the report's rule).
    #[serde(rename = "nearest", alias = "clip")]
    Clip,
    /// Mirror back into the box (pyswarms `reflective`); by default the velocity reverses.
    #[serde(rename = "reflective", alias = "reflect")]
    Reflect,
    /// Clamp and `v ← −0.5·v` (SPSO-2011).
    ClipResetVelocity,
    /// Wrap around (pyswarms' default, `periodic`).
    Periodic,
    /// Shorten the particle's whole move to the first face crossed (pyswarms `shrink`).
    Shrink,
    /// Re-draw the particle uniformly in the box (pyswarms `random`).
    Random,
    /// Half-way between the previous position and the bound crossed (pyswarms `intermediate`).
    Intermediate,
}

impl Boundary {
    /// Every rule.
    pub const ALL: [Boundary; 7] = [
        Boundary::Clip,
        Boundary::Reflect,
        Boundary::ClipResetVelocity,
        Boundary::Periodic,
        Boundary::Shrink,
        Boundary::Random,
        Boundary::Intermediate,
    ];

    /// Name on the command line and in JSON (pyswarms' names where pyswarms has the rule).
    pub fn name(self) -> &'static str {
        match self {
            Boundary::Clip => "nearest",
            Boundary::Reflect => "reflective",
            Boundary::ClipResetVelocity => "clip-reset-velocity",
            Boundary::Periodic => "periodic",
            Boundary::Shrink => "shrink",
            Boundary::Random => "random",
            Boundary::Intermediate => "intermediate",
        }
    }

    /// The velocity rule this position rule implies when none is chosen: `invert` with
    /// z = 1 for `reflective` (an elastic wall), z = 0.5 for `clip-reset-velocity`,
    /// `unmodified` otherwise (pyswarms' default).
    pub fn default_velocity_handler(self) -> VelocityHandler {
        match self {
            Boundary::Reflect => VelocityHandler::Invert { z: 1.0 },
            Boundary::ClipResetVelocity => VelocityHandler::Invert { z: 0.5 },
            _ => VelocityHandler::Unmodified,
        }
    }

    /// Whether the rule moves the whole particle (`shrink`, `random`) rather than only the
    /// coordinates that left.
    pub fn per_particle(self) -> bool {
        matches!(self, Boundary::Shrink | Boundary::Random)
    }
}

impl fmt::Display for Boundary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Boundary {
    type Err = PsoError;
    fn from_str(s: &str) -> Result<Self, PsoError> {
        match s {
            "clip" => Ok(Boundary::Clip),
            "reflect" => Ok(Boundary::Reflect),
            _ => Boundary::ALL
                .into_iter()
                .find(|b| b.name() == s)
                .ok_or_else(|| PsoError::UnknownName {
                    what: "boundary handler",
                    name: s.to_string(),
                    expected: "nearest (or clip), reflective (or reflect), periodic, shrink, \
                               random, intermediate, clip-reset-velocity",
                }),
        }
    }
}

/// Velocity rule for the coordinates that left the box.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VelocityHandler {
    /// Keep the velocity (pyswarms' default).
    Unmodified,
    /// `v ← 0`.
    Zero,
    /// `v ← −z·v` (pyswarms: z = 0.5).
    Invert {
        /// Damping factor, 0 ≤ z ≤ 1.
        z: f64,
    },
    /// `v ← x − x₀`: the move actually made.
    Adjust,
}

impl VelocityHandler {
    /// Name on the command line and in JSON (`invert:Z` when z ≠ 0.5).
    pub fn name(self) -> String {
        match self {
            VelocityHandler::Unmodified => "unmodified".into(),
            VelocityHandler::Zero => "zero".into(),
            VelocityHandler::Invert { z: 0.5 } => "invert".into(),
            VelocityHandler::Invert { z } => format!("invert:{z}"),
            VelocityHandler::Adjust => "adjust".into(),
        }
    }

    fn apply(self, v: &mut f64, x: f64, x0: f64) {
        match self {
            VelocityHandler::Unmodified => {}
            VelocityHandler::Zero => *v = 0.0,
            VelocityHandler::Invert { z } => *v *= -z,
            VelocityHandler::Adjust => *v = x - x0,
        }
    }
}

impl fmt::Display for VelocityHandler {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

impl FromStr for VelocityHandler {
    type Err = PsoError;
    /// `unmodified`, `zero`, `invert` (z = 0.5), `invert:Z` (0 ≤ Z ≤ 1), `adjust`.
    fn from_str(s: &str) -> Result<Self, PsoError> {
        let unknown = || PsoError::UnknownName {
            what: "velocity handler",
            name: s.to_string(),
            expected: "unmodified, zero, invert, invert:Z (0 <= Z <= 1), adjust",
        };
        match s {
            "unmodified" => Ok(VelocityHandler::Unmodified),
            "zero" => Ok(VelocityHandler::Zero),
            "invert" => Ok(VelocityHandler::Invert { z: 0.5 }),
            "adjust" => Ok(VelocityHandler::Adjust),
            _ => {
                let z: f64 = s
                    .strip_prefix("invert:")
                    .and_then(|t| t.parse().ok())
                    .ok_or_else(unknown)?;
                let h = VelocityHandler::Invert { z };
                h.validate()?;
                Ok(h)
            }
        }
    }
}

impl VelocityHandler {
    /// Checks `z` of `invert` (finite, 0 ≤ z ≤ 1).
    pub fn validate(self) -> Result<(), PsoError> {
        match self {
            VelocityHandler::Invert { z } if !(z.is_finite() && (0.0..=1.0).contains(&z)) => {
                Err(PsoError::InvalidParameter {
                    name: "velocity_handler.invert.z",
                    value: z,
                    expected: "a damping factor 0 <= z <= 1",
                })
            }
            _ => Ok(()),
        }
    }
}

/// Confines one coordinate `x` (velocity `v`) to `[lo, hi]` by `rule` with the rule's own
/// velocity handling ([`Boundary::default_velocity_handler`]); returns `true` when `x` was
/// outside. For the rules that need the previous position or random numbers (`shrink`,
/// `intermediate`, `random`) this one-coordinate form has neither and clamps like
/// `nearest`; the swarm uses [`confine_particle`].
pub fn confine(rule: Boundary, x: &mut f64, v: &mut f64, lo: f64, hi: f64) -> bool {
    let x0 = x.clamp(lo, hi);
    let rule = match rule {
        Boundary::Shrink | Boundary::Intermediate | Boundary::Random => Boundary::Clip,
        r => r,
    };
    let hits = confine_particle(
        rule,
        rule.default_velocity_handler(),
        &[x0],
        std::slice::from_mut(x),
        std::slice::from_mut(v),
        &[lo],
        &[hi],
        &mut || 0.5,
    );
    hits > 0
}

/// Confines one particle: `x` (moved from `x0`, which lies in the box) and its velocity
/// `v`, by the position rule `rule` and the velocity rule `vh`. `uniform` supplies U[0, 1)
/// numbers, drawn only by `random` (d numbers per particle that left). Returns the number
/// of coordinates that were outside; the result always lies in `[lo, hi]`.
#[allow(clippy::too_many_arguments)]
pub fn confine_particle(
    rule: Boundary,
    vh: VelocityHandler,
    x0: &[f64],
    x: &mut [f64],
    v: &mut [f64],
    lo: &[f64],
    hi: &[f64],
    uniform: &mut impl FnMut() -> f64,
) -> usize {
    if !rule.per_particle() {
        return (0..x.len())
            .filter(|&j| confine_coordinate(rule, vh, x0[j], &mut x[j], &mut v[j], lo[j], hi[j]))
            .count();
    }
    let out = x
        .iter()
        .zip(lo.iter().zip(hi))
        .filter(|&(&xj, (&l, &h))| !(xj >= l && xj <= h))
        .count();
    if out == 0 {
        return 0;
    }
    // Non-finite coordinates: nearer bound, zero velocity; excluded from what follows.
    let mut finite_out = 0;
    for j in 0..x.len() {
        if !x[j].is_finite() {
            x[j] = if x[j] == f64::INFINITY { hi[j] } else { lo[j] };
            v[j] = 0.0;
        } else if x[j] < lo[j] || x[j] > hi[j] {
            finite_out += 1;
        }
    }
    if finite_out == 0 {
        return out;
    }
    let outside = |xj: f64, j: usize| xj < lo[j] || xj > hi[j];
    match rule {
        Boundary::Shrink => {
            let mut sigma = 1.0f64;
            for j in 0..x.len() {
                if outside(x[j], j) {
                    let b = if x[j] > hi[j] { hi[j] } else { lo[j] };
                    sigma = sigma.min((b - x0[j]) / (x[j] - x0[j]));
                }
            }
            let sigma = sigma.max(0.0);
            for j in 0..x.len() {
                x[j] = (x0[j] + sigma * (x[j] - x0[j])).clamp(lo[j], hi[j]);
            }
        }
        _ => {
            for j in 0..x.len() {
                x[j] = (lo[j] + uniform() * (hi[j] - lo[j])).clamp(lo[j], hi[j]);
            }
        }
    }
    for j in 0..x.len() {
        vh.apply(&mut v[j], x[j], x0[j]);
    }
    out
}

/// One coordinate by a per-coordinate rule (not `shrink` or `random`, which are treated as
/// `nearest` here): returns `true` when `x` was outside `[lo, hi]`. The swarm's inner loop.
#[inline]
pub(crate) fn confine_coordinate(
    rule: Boundary,
    vh: VelocityHandler,
    x0: f64,
    x: &mut f64,
    v: &mut f64,
    lo: f64,
    hi: f64,
) -> bool {
    let xj = *x;
    if xj >= lo && xj <= hi {
        return false;
    }
    if !xj.is_finite() {
        *x = if xj == f64::INFINITY { hi } else { lo };
        *v = 0.0;
        return true;
    }
    let r = hi - lo;
    *x = match rule {
        Boundary::Reflect => {
            // Distance travelled from lo, folded onto a period of 2·range (triangle wave).
            let t = (xj - lo).rem_euclid(2.0 * r);
            if t <= r { lo + t } else { hi - (t - r) }
        }
        Boundary::Periodic => {
            // lo + (x − lo) mod r, which equals pyswarms' lo + (x − hi) mod r above the box
            // and hi − (lo − x) mod r below it, except that pyswarms maps x = lo − k·r to
            // hi (kept). No branch on the side or on the overshoot: one division.
            let y = xj - lo;
            let z = y - r * floor_fast(y / r);
            let z = if z >= r { z - r } else { z.max(0.0) };
            if z == 0.0 && xj < lo { hi } else { lo + z }
        }
        Boundary::Intermediate => 0.5 * (x0 + if xj > hi { hi } else { lo }),
        _ => xj,
    }
    .clamp(lo, hi);
    vh.apply(v, *x, x0);
    true
}

/// `t.floor()` without the libm call (x86-64's baseline has no rounding instruction):
/// truncation through `i64`, one down for negative non-integers; `floor` itself beyond
/// ±1e15, where every f64 is an integer anyway.
#[inline]
fn floor_fast(t: f64) -> f64 {
    if t.abs() < 1e15 {
        let q = t as i64 as f64;
        q - f64::from(u8::from(q > t))
    } else {
        t.floor()
    }
}
