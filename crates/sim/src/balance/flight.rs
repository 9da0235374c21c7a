//! The unloaded stance (issue 22, push recovery): when the stance foot's sole load has been
//! below `load_n` for at least `min_s` — the robot bounced off a hard heel strike, or a push
//! threw it into a flight phase — no ground reaction holds the trunk, and the computed
//! torque's free stance hip (module [`crate::balance::accel`]) would hold the trunk pitch by
//! spinning the unloaded leg about the hip (angular momentum about the COM is conserved in
//! flight: a trunk held still costs a leg turned through its whole range, −260° measured in a
//! 30 N·s push before this mode, docs/walking-notebook.md item 23). In that state the stance
//! hip is tracked like every other joint and the trunk pitch is the free coordinate instead:
//! D q̈ + C q̇ + G = [0; τ] with the six joint accelerations given and (x_UB, y_UB, q_UB) free,
//! the square system of the allocator ([`crate::balance::alloc`]) with the base rows.
//!
//! The state reads only the sole force sensors (the controller's `foot_load_n`); the time
//! below the threshold is the controller's memory (`WalkerState::unloaded_s`). The whole-body
//! QP tracks the stance hip already and is not changed.

use crate::error::SimError;

/// The unloaded-stance rule (module header).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flight {
    /// The stance foot counts as unloaded below this normal load, N.
    pub load_n: f64,
    /// ... for at least this long, s.
    pub min_s: f64,
}

impl Flight {
    /// Whether the stance hip is tracked (and the trunk pitch free) with the stance foot's
    /// `load` (N), unloaded for `unloaded_s` (s).
    pub fn active(&self, load: f64, unloaded_s: f64) -> bool {
        load < self.load_n && unloaded_s >= self.min_s
    }

    /// Checks every value; `field` names it in the error.
    pub fn validate(&self, field: &str) -> Result<(), SimError> {
        crate::balance::params::check_closed_ranges(
            field,
            &[
                ("load_n", self.load_n, 0.0, 1000.0),
                ("min_s", self.min_s, 0.0, 1.0),
            ],
        )
    }
}
