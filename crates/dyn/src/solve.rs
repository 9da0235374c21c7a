//! The one place that factors the mass matrix (report eq. 3.26 solved for q̈). Default:
//! faer's in-place, allocation-free Cholesky (LLᵀ) of the 9×9 D(q) and the two triangular
//! solves (the design card's choice). Alternative ([`Solver::TreeLtl`]): Featherstone's
//! LTL factorisation D = LᵀL exploiting the branch-induced sparsity of D (Featherstone,
//! "Efficient factorization of the joint-space inertia matrix for branched kinematic trees",
//! IJRR 24(6), 2005): the coordinates form the tree x → y → q_UB → {right leg, left leg}, the
//! two legs never couple, so the factor has no fill-in and costs a fraction of a dense one. Scratch comes from a [`MemBuffer`] allocated once in
//! [`crate::Data::new`]; `Par::Seq`, because parallelism lives one level up (one `Data` per
//! worker). Kept behind this small module so that its cost stays visible in the benches
//! (`benches/dynamics.rs` compares it with nalgebra's fixed-size Cholesky).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::{MatMut, MatRef, Par};

use crate::model::NQ;

/// Which factorisation [`crate::solve_accelerations`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Solver {
    /// faer's dense in-place LLᵀ (the design card's choice).
    #[default]
    Faer,
    /// Featherstone's sparse LTL on the coordinate tree (no fill-in).
    TreeLtl,
}

/// Parent of each coordinate in the coordinate tree (usize::MAX = none): x → y → q_UB, then
/// q_UB → hip → knee → ankle for each leg. D(q)[i][k] ≠ 0 only if one is an ancestor of the
/// other.
pub const COORD_PARENT: [usize; NQ] = [usize::MAX, 0, 1, 2, 3, 4, 2, 6, 7];

/// Ancestors of each coordinate in the coordinate tree, nearest first (from
/// [`COORD_PARENT`]).
const ANCESTORS: [&[usize]; NQ] = [
    &[],
    &[0],
    &[1, 0],
    &[2, 1, 0],
    &[3, 2, 1, 0],
    &[4, 3, 2, 1, 0],
    &[2, 1, 0],
    &[6, 2, 1, 0],
    &[7, 6, 2, 1, 0],
];

/// Solves `a x = b` with Featherstone's LTL (a = LᵀL), the factor in `l` (column-major,
/// entries (k, i) with i an ancestor of k, and the diagonal). Returns the index of the first
/// non-positive pivot on failure. Allocates nothing.
pub fn tree_ltl_solve_in_place(
    a: &[f64; NQ * NQ],
    l: &mut [f64; NQ * NQ],
    b: &mut [f64; NQ],
) -> Result<(), usize> {
    *l = *a;
    // Factor, leaves first: row k of L holds k's ancestors; H = LᵀL.
    for k in (0..NQ).rev() {
        let d = l[k + NQ * k];
        if d.is_nan() || d <= 0.0 {
            return Err(k);
        }
        let d = d.sqrt();
        l[k + NQ * k] = d;
        let anc = ANCESTORS[k];
        for &i in anc {
            l[k + NQ * i] /= d;
        }
        for (n, &i) in anc.iter().enumerate() {
            let lki = l[k + NQ * i];
            for &j in &anc[n..] {
                l[i + NQ * j] -= lki * l[k + NQ * j];
            }
        }
    }
    // Lᵀ y = b (leaves first), then L x = y (root first).
    for i in (0..NQ).rev() {
        b[i] /= l[i + NQ * i];
        let yi = b[i];
        for &j in ANCESTORS[i] {
            b[j] -= l[i + NQ * j] * yi;
        }
    }
    for i in 0..NQ {
        let mut v = b[i];
        for &j in ANCESTORS[i] {
            v -= l[i + NQ * j] * b[j];
        }
        b[i] = v / l[i + NQ * i];
    }
    Ok(())
}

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
