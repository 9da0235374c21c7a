//! The search box `lo ≤ x ≤ hi`: one finite interval with `lo < hi` per dimension.
//! What happens when a particle leaves it is [`crate::Boundary`] (module `handlers`).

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

#[cfg(test)]
mod tests {
    use super::*;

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
