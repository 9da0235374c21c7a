//! The design sweep (issue 13): a spec (spec.rs, check.rs) describes the variants (design.rs,
//! variant.rs) — a pure function of the spec — each analysed by the same code as the single
//! commands (eval.rs), appended as one JSON line per variant, merged across shards into one
//! table byte-identical to an unsharded run (table.rs), and summarised as a sorted table, a
//! Pareto front and a sensitivity table (analysis.rs). File handling, progress and figures are
//! `xtask sweep`'s.

pub mod analysis;
pub mod check;
pub mod design;
pub mod eval;
pub mod spec;
pub mod table;
pub mod variant;

pub use analysis::{Sensitivity, pareto_front, sensitivity};
pub use eval::{Row, evaluate, metric_columns};
pub use spec::{Sweep, SweepSpec};
pub use table::{
    csv_text, jsonl_text, manifest, merge_rows, parse_lines, row_line, sorted_by_objective,
    through_text,
};
pub use variant::{Shard, Variant, variant_robot, variants};
