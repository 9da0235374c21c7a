//! The search box `lo ≤ x ≤ hi` and what happens when a particle leaves it.
//!
//! Three confinement rules, applied per coordinate after the position update:
//! - [`Boundary::Clip`]: `x ← clamp(x, lo, hi)`, velocity kept. This is the report's rule
//!   (§4.1: "gains clamped to [0, 120]").
//! - [`Boundary::Reflect`]: the excess is mirrored back into the box (`x ← 2·hi − x`, folded
//!   repeatedly for overshoots of more than one range) and the velocity component changes
//!   sign, as for an elastic wall.
//! - [`Boundary::ClipResetVelocity`]: `x ← clamp(x, lo, hi)` and `v ← −0.5·v`, the
//!   confinement of SPSO-2011 (Clerc 2012, "Standard Particle Swarm Optimisation",
//!   hal-00764996, §"confinement").

use crate::PsoError;

/// An axis-aligned box: one finite `(lo, hi)` pair with `lo < hi` per dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Bounds {
    /// Builds a box from lower and upper bound vectors; errors name the offending dimension.
    pub fn new(lo: Vec<f64>, hi: Vec<f64>) -> Result<Self, PsoError> {
        if lo.len() != hi.len() {
            return Err(PsoError::BoundsLengthMismatch {
                lo_len: lo.len(),
                hi_len: hi.len(),
            });
        }
        if lo.is_empty() {
            return Err(PsoError::EmptyBounds);
        }
        for (dim, (&l, &h)) in lo.iter().zip(&hi).enumerate() {
            if !l.is_finite() || !h.is_finite() {
                return Err(PsoError::NonFiniteBound { dim, lo: l, hi: h });
            }
            if l >= h {
                return Err(PsoError::InvertedBounds { dim, lo: l, hi: h });
            }
        }
        Ok(Bounds { lo, hi })
    }

    /// The same interval `[lo, hi]` in each of `dim` dimensions.
    pub fn uniform(dim: usize, lo: f64, hi: f64) -> Result<Self, PsoError> {
        Bounds::new(vec![lo; dim], vec![hi; dim])
    }

    /// Number of dimensions.
    pub fn dim(&self) -> usize {
        self.lo.len()
    }

    /// Lower bounds.
    pub fn lo(&self) -> &[f64] {
        &self.lo
    }

    /// Upper bounds.
    pub fn hi(&self) -> &[f64] {
        &self.hi
    }

    /// Width `hi − lo` of dimension `j`.
    pub fn range(&self, j: usize) -> f64 {
        self.hi[j] - self.lo[j]
    }

    /// Whether `x` lies inside the box (inclusive).
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dim()
            && x.iter()
                .zip(self.lo.iter().zip(&self.hi))
                .all(|(&v, (&l, &h))| v >= l && v <= h)
    }
}

/// What happens to a coordinate that leaves the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// Clamp the position, keep the velocity (the report's rule).
    Clip,
    /// Mirror the position back into the box and reverse the velocity component.
    Reflect,
    /// Clamp the position and set `v ← −0.5·v` (SPSO-2011).
    ClipResetVelocity,
}

impl Boundary {
    /// Short name used in tables and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Boundary::Clip => "clip",
            Boundary::Reflect => "reflect",
            Boundary::ClipResetVelocity => "clip, v <- -0.5 v",
        }
    }
}

/// Confines one coordinate `x` (with velocity component `v`) to `[lo, hi]` by `rule`.
///
/// Returns `true` when the coordinate was outside the box. Never produces a position
/// outside `[lo, hi]`, even for overshoots of many ranges (reflection folds modulo `2·range`);
/// a non-finite `x` is put on the nearer bound (`lo` for NaN) with its velocity zeroed.
pub fn confine(rule: Boundary, x: &mut f64, v: &mut f64, lo: f64, hi: f64) -> bool {
    if *x >= lo && *x <= hi {
        return false;
    }
    if !x.is_finite() {
        *x = if *x == f64::INFINITY { hi } else { lo };
        *v = 0.0;
        return true;
    }
    match rule {
        Boundary::Clip => *x = x.clamp(lo, hi),
        Boundary::ClipResetVelocity => {
            *x = x.clamp(lo, hi);
            *v *= -0.5;
        }
        Boundary::Reflect => {
            let range = hi - lo;
            // Distance travelled from lo, folded onto a period of 2·range (triangle wave).
            let t = (*x - lo).rem_euclid(2.0 * range);
            *x = if t <= range { lo + t } else { hi - (t - range) };
            *x = x.clamp(lo, hi);
            *v = -*v;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn reflect_mirrors_at_each_wall() {
        // Hand-computed images in [0, 10] by bouncing between the walls: 12 → 8; −3 → 3;
        // 27 → 10 − 17 = −7 → 7; 23 → 10 − 13 = −3 → 3; −13 → 13 → 10 − 3 = 7.
        for (x0, want) in [
            (12.0, 8.0),
            (-3.0, 3.0),
            (27.0, 7.0),
            (23.0, 3.0),
            (-13.0, 7.0),
        ] {
            let (mut x, mut v) = (x0, 1.5);
            assert!(confine(Boundary::Reflect, &mut x, &mut v, 0.0, 10.0));
            assert_relative_eq!(x, want, epsilon = 1e-12);
            assert_relative_eq!(v, -1.5);
        }
    }

    #[test]
    fn clip_and_reset() {
        let (mut x, mut v) = (11.0, 4.0);
        confine(Boundary::Clip, &mut x, &mut v, 0.0, 10.0);
        assert_eq!((x, v), (10.0, 4.0));
        let (mut x, mut v) = (-1.0, -4.0);
        confine(Boundary::ClipResetVelocity, &mut x, &mut v, 0.0, 10.0);
        assert_eq!((x, v), (0.0, 2.0));
        let (mut x, mut v) = (5.0, -4.0);
        assert!(!confine(
            Boundary::ClipResetVelocity,
            &mut x,
            &mut v,
            0.0,
            10.0
        ));
        assert_eq!((x, v), (5.0, -4.0));
    }

    #[test]
    fn non_finite_positions_land_on_a_bound() {
        for rule in [
            Boundary::Clip,
            Boundary::Reflect,
            Boundary::ClipResetVelocity,
        ] {
            for (x0, want) in [
                (f64::INFINITY, 10.0),
                (f64::NEG_INFINITY, 0.0),
                (f64::NAN, 0.0),
            ] {
                let (mut x, mut v) = (x0, 1.0);
                confine(rule, &mut x, &mut v, 0.0, 10.0);
                assert_eq!(x, want);
                assert_eq!(v, 0.0);
            }
        }
    }

    #[test]
    fn bad_bounds_are_typed_errors() {
        assert_eq!(Bounds::new(vec![], vec![]), Err(PsoError::EmptyBounds));
        assert_eq!(
            Bounds::new(vec![0.0], vec![1.0, 2.0]),
            Err(PsoError::BoundsLengthMismatch {
                lo_len: 1,
                hi_len: 2
            })
        );
        assert!(matches!(
            Bounds::new(vec![0.0, 3.0], vec![1.0, 2.0]),
            Err(PsoError::InvertedBounds { dim: 1, .. })
        ));
        assert!(matches!(
            Bounds::uniform(2, 1.0, 1.0),
            Err(PsoError::InvertedBounds { dim: 0, .. })
        ));
        assert!(matches!(
            Bounds::new(vec![0.0, f64::NAN], vec![1.0, 2.0]),
            Err(PsoError::NonFiniteBound { dim: 1, .. })
        ));
    }
}
