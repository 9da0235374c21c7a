//! Per-iteration record of a run, for convergence plots and for the report's Fig. 4.4
//! (every particle's gains over time): best-so-far and mean cost, the global-best position
//! and, optionally, the positions of all particles that were evaluated in the iteration.
//! Also [`Rows`], a read-only view of particle-major `m × d` data.

use std::fmt;

/// A read-only view of `m` rows of `d` numbers stored row after row (one row per particle).
#[derive(Clone, Copy, PartialEq)]
pub struct Rows<'a> {
    data: &'a [f64],
    dim: usize,
}

impl<'a> Rows<'a> {
    /// Wraps `data` (length a multiple of `dim`, `dim ≥ 1`).
    pub(crate) fn new(data: &'a [f64], dim: usize) -> Self {
        debug_assert!(dim > 0 && data.len().is_multiple_of(dim));
        Rows { data, dim }
    }

    /// Number of rows (particles).
    pub fn len(&self) -> usize {
        self.data.len() / self.dim
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Length of each row (problem dimension).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Row `i`, or `None` past the end.
    pub fn get(&self, i: usize) -> Option<&'a [f64]> {
        self.data.get(i * self.dim..(i + 1) * self.dim)
    }

    /// The rows in particle order.
    pub fn iter(&self) -> std::slice::ChunksExact<'a, f64> {
        self.data.chunks_exact(self.dim)
    }

    /// All numbers, row after row.
    pub fn as_flat(&self) -> &'a [f64] {
        self.data
    }

    /// A copy as one `Vec` per row.
    pub fn to_vecs(&self) -> Vec<Vec<f64>> {
        self.iter().map(<[f64]>::to_vec).collect()
    }
}

impl fmt::Debug for Rows<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

/// What happened in one iteration (one `tell`).
#[derive(Debug, Clone, PartialEq)]
pub struct IterationRecord {
    /// 0-based iteration index.
    pub iteration: usize,
    /// Global-best cost after this iteration (best so far).
    pub best_cost: f64,
    /// Lowest cost evaluated in this iteration (`+∞` if none was finite).
    pub iteration_best_cost: f64,
    /// Mean of this iteration's finite costs (NaN if none was finite).
    pub mean_cost: f64,
    /// Number of NaN or infinite costs in this iteration.
    pub nonfinite: usize,
    /// Global-best position after this iteration.
    pub best_x: Vec<f64>,
    /// Positions evaluated in this iteration, particle after particle (`m·d` numbers), when
    /// [`crate::Config::record_positions`] is on.
    pub positions: Option<Vec<f64>>,
}

impl IterationRecord {
    /// The recorded positions as rows, when recorded.
    pub fn position_rows(&self) -> Option<Rows<'_>> {
        let dim = self.best_x.len();
        self.positions.as_deref().map(|p| Rows::new(p, dim))
    }
}

/// The history of a run: one record per iteration.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    /// The records, in iteration order.
    pub records: Vec<IterationRecord>,
}

impl History {
    /// Best-so-far cost per iteration.
    pub fn best_costs(&self) -> Vec<f64> {
        self.records.iter().map(|r| r.best_cost).collect()
    }

    /// Mean cost per iteration.
    pub fn mean_costs(&self) -> Vec<f64> {
        self.records.iter().map(|r| r.mean_cost).collect()
    }

    /// Coordinate `dim` of every particle per iteration (`None` if positions were not
    /// recorded or `dim` is out of range): `out[k][i]` is particle i at iteration k.
    pub fn coordinate(&self, dim: usize) -> Option<Vec<Vec<f64>>> {
        self.records
            .iter()
            .map(|r| {
                let rows = r.position_rows()?;
                (dim < rows.dim()).then(|| rows.iter().map(|x| x[dim]).collect())
            })
            .collect()
    }
}
