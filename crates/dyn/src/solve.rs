//! The one place that factors the mass matrix: faer's in-place, allocation-free Cholesky
//! (LLᵀ) of the 9×9 D(q) and the two triangular solves (the design card's choice; report
//! eq. 3.26 solved for q̈). Scratch comes from a [`MemBuffer`] allocated once in
//! [`crate::Data::new`]; `Par::Seq`, because parallelism lives one level up (one `Data` per
//! worker). Kept behind this small module so that its cost stays visible in the benches
//! (`benches/dynamics.rs` compares it with nalgebra's fixed-size Cholesky).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::{MatMut, MatRef, Par};

use crate::model::NQ;

/// faer's scratch memory for the factorisation of an NQ×NQ matrix, allocated once.
pub struct Scratch(MemBuffer);

impl Scratch {
    /// Allocates the scratch (once per [`crate::Data`]).
    pub fn new() -> Self {
        Scratch(MemBuffer::new(
            llt::factor::cholesky_in_place_scratch::<f64>(NQ, Par::Seq, Default::default()),
        ))
    }
}

impl Default for Scratch {
    fn default() -> Self {
        Self::new()
    }
}

impl Clone for Scratch {
    /// A fresh scratch (its contents are never read before being written).
    fn clone(&self) -> Self {
        Self::new()
    }
}

impl std::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Scratch(faer MemBuffer)")
    }
}

/// Solves `a x = b` for symmetric positive definite `a` (9×9 column-major, full), with the
/// factor written into `l` and `x` overwriting `b`. Returns the index of the first
/// non-positive pivot on failure. Allocates nothing.
pub fn cholesky_solve_in_place(
    a: &[f64; NQ * NQ],
    l: &mut [f64; NQ * NQ],
    b: &mut [f64; NQ],
    stack: &mut Scratch,
) -> Result<(), usize> {
    *l = *a;
    let lm = MatMut::from_column_major_slice_mut(&mut l[..], NQ, NQ);
    let stack = MemStack::new(&mut stack.0);
    llt::factor::cholesky_in_place(lm, Default::default(), Par::Seq, stack, Default::default())
        .map_err(|e| match e {
            llt::factor::LltError::NonPositivePivot { index } => index,
        })?;
    let lr = MatRef::from_column_major_slice(&l[..], NQ, NQ);
    let rhs = MatMut::from_column_major_slice_mut(&mut b[..], NQ, 1);
    llt::solve::solve_in_place(lr, rhs, Par::Seq, stack);
    Ok(())
}
