//! Computed-torque allocation within the motor limits: the joint torques that give the
//! desired accelerations of the tracked coordinates, with the feet's measured ground forces,
//! for the free-floating robot of report eq. 3.26 (D q̈ + C q̇ + G = Q).
//!
//! Every coordinate i has either a *known* acceleration a_i (a tracked joint, the trunk
//! pitch) or an unknown one (x_UB, y_UB, the stance hip — or, with `stance_hip: None`, the
//! trunk pitch instead: the unloaded stance of [`crate::balance::flight`] — a saturated
//! joint); every joint has
//! either an unknown torque (tracked) or a known one (saturated at its limit). The three
//! base rows have no actuator (Q_b = contact only). The rows with a known generalised force
//! (base, saturated joints) form a square system in the unknown accelerations,
//!
//! Σ_{c∈U} D_rc a_c = Q^c_r + τ_r − (C q̇ + G)_r − Σ_{c∈K} D_rc a_c,  r ∈ R,
//!
//! solved by Gaussian elimination with partial pivoting; the remaining rows then give the
//! torques τ_r = (D a + C q̇ + G − Q^c)_r. If a torque exceeds its limit, the joint with the
//! largest excess is saturated (its torque fixed at ±limit, its acceleration set free) and
//! the system solved again — an active-set solution of the box-constrained problem, at most
//! six rounds. When the stance hip saturates, the trunk pitch is set free as well (the
//! trunk then lags its target). With the contact force fixed over a step (it depends on
//! the state only), the known accelerations are met exactly by the forward dynamics.
//!
//! So the commanded torque never exceeds the limit *by construction* (a planned bound,
//! not an actuator clip); the unconstrained demand is reported beside it.
//!
//! **Torque-rate band** (issue 22: "each joint torque changes by at most r N·m in any
//! 1 ms — a bound, not a filter after it"): with `AllocInput::band` each torque's box is
//! [lo_j, hi_j] = [max(−L_j, τ_prev,j − r dt), min(L_j, τ_prev,j + r dt)] instead of ±L_j.
//! The active set is the same: the joint whose torque leaves its box by the most (relative
//! to L_j) is fixed at the nearer edge and its acceleration set free. Without a band the
//! rounds are the ±L_j ones above, bit for bit.

use biped_dyn::NQ;

/// Input of one allocation.
#[derive(Debug, Clone, Copy)]
pub struct AllocInput<'a> {
    /// Mass matrix, column-major 9×9 (`d[r + 9 c]`).
    pub d: &'a [f64; NQ * NQ],
    /// C q̇ + G.
    pub h: [f64; NQ],
    /// Generalised contact force J_GRFᵀ F_GRF (measured).
    pub q_contact: [f64; NQ],
    /// Desired acceleration of each coordinate (NaN = free).
    pub acc: [f64; NQ],
    /// Torque limit per joint, N·m.
    pub limit: [f64; 6],
    /// Joint index (0…5) of the stance hip, whose acceleration is always free; `None`: every
    /// joint's acceleration is as given (the trunk pitch then free instead).
    pub stance_hip: Option<usize>,
    /// The torque-rate band (lo, hi) per joint, N·m, within ±`limit` (module header);
    /// `None`: the box is ±`limit`.
    pub band: Option<([f64; 6], [f64; 6])>,
}

/// The torque-rate band around `prev`: each torque within `step_nm` of its previous value
/// and within ±`limit` (a previous torque outside the limit — the limit fell with the
/// speed — gives the band's edge nearest to it inside the limit).
pub fn rate_band(prev: &[f64; 6], step_nm: f64, limit: &[f64; 6]) -> ([f64; 6], [f64; 6]) {
    let mut lo = [0.0; 6];
    let mut hi = [0.0; 6];
    for j in 0..6 {
        let l = limit[j];
        lo[j] = (prev[j] - step_nm).clamp(-l, l);
        hi[j] = (prev[j] + step_nm).clamp(-l, l);
    }
    (lo, hi)
}

/// Result of one allocation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AllocOutput {
    /// Commanded joint torques, N·m (within the limits).
    pub tau: [f64; 6],
    /// The unconstrained torques (first round), N·m.
    pub demand: [f64; 6],
    /// Bit j set: joint j was held at its limit.
    pub saturated: u8,
    /// Bit j set: joint j was held at its torque-rate bound (whole-body QP with
    /// `torque_rate_nm_per_ms`), within its limit.
    pub rate_limited: u8,
    /// Whether the trunk pitch had to be freed (stance hip saturated).
    pub pitch_freed: bool,
    /// Whether the linear system was singular (torques then zero).
    pub singular: bool,
}

/// Solves `a x = b` in place for an n×n row-major system (n ≤ 9); false if singular.
fn gauss_solve(a: &mut [[f64; NQ]; NQ], b: &mut [f64; NQ], n: usize) -> bool {
    for col in 0..n {
        let mut piv = col;
        let mut best = a[col][col].abs();
        for r in col + 1..n {
            if a[r][col].abs() > best {
                best = a[r][col].abs();
                piv = r;
            }
        }
        if best.is_nan() || best <= 1e-12 {
            return false;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        let inv = 1.0 / a[col][col];
        for r in col + 1..n {
            let f = a[r][col] * inv;
            if f != 0.0 {
                for c in col..n {
                    a[r][c] -= f * a[col][c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for c in col + 1..n {
            s -= a[col][c] * b[c];
        }
        b[col] = s / a[col][col];
    }
    true
}

/// One solve for a given partition; returns the full accelerations and torques.
fn solve_partition(
    inp: &AllocInput,
    acc_known: &[bool; NQ],
    acc: &[f64; NQ],
    tau_known: &[bool; 6],
    tau_fixed: &[f64; 6],
) -> Option<([f64; NQ], [f64; 6])> {
    let d = |r: usize, c: usize| inp.d[r + NQ * c];
    let mut rows = [0usize; NQ];
    let mut nr = 0;
    for r in 0..NQ {
        if r < 3 || tau_known[r - 3] {
            rows[nr] = r;
            nr += 1;
        }
    }
    let mut cols = [0usize; NQ];
    let mut nc = 0;
    for (c, k) in acc_known.iter().enumerate() {
        if !k {
            cols[nc] = c;
            nc += 1;
        }
    }
    if nr != nc {
        return None;
    }
    let mut a = [[0.0; NQ]; NQ];
    let mut b = [0.0; NQ];
    for (i, &r) in rows[..nr].iter().enumerate() {
        let tau_r = if r < 3 { 0.0 } else { tau_fixed[r - 3] };
        let mut rhs = inp.q_contact[r] + tau_r - inp.h[r];
        for c in 0..NQ {
            if acc_known[c] {
                rhs -= d(r, c) * acc[c];
            }
        }
        b[i] = rhs;
        for (k, &c) in cols[..nc].iter().enumerate() {
            a[i][k] = d(r, c);
        }
    }
    if !gauss_solve(&mut a, &mut b, nr) {
        return None;
    }
    let mut full = *acc;
    for (k, &c) in cols[..nc].iter().enumerate() {
        full[c] = b[k];
    }
    let mut tau = *tau_fixed;
    for j in 0..6 {
        if !tau_known[j] {
            let r = 3 + j;
            let mut s = inp.h[r] - inp.q_contact[r];
            for (c, a) in full.iter().enumerate() {
                s += d(r, c) * a;
            }
            tau[j] = s;
        }
    }
    Some((full, tau))
}

/// The free joint whose torque exceeds ±L by the largest ratio, and its edge.
fn worst_outside_limit(
    inp: &AllocInput,
    tau: &[f64; 6],
    tau_known: &[bool; 6],
) -> Option<(usize, f64)> {
    let mut worst = None;
    let mut worst_ratio = 1.0;
    for j in 0..6 {
        if tau_known[j] {
            continue;
        }
        let ratio = tau[j].abs() / inp.limit[j];
        if ratio > worst_ratio {
            worst_ratio = ratio;
            worst = Some((j, inp.limit[j].copysign(tau[j])));
        }
    }
    worst
}

/// The free joint whose torque leaves its band by the most (relative to L), and the
/// band's edge it left by.
fn worst_outside_band(
    inp: &AllocInput,
    (lo, hi): &([f64; 6], [f64; 6]),
    tau: &[f64; 6],
    tau_known: &[bool; 6],
) -> Option<(usize, f64)> {
    let mut worst = None;
    let mut worst_excess = 0.0;
    for j in 0..6 {
        if tau_known[j] {
            continue;
        }
        let (excess, edge) = if tau[j] > hi[j] {
            (tau[j] - hi[j], hi[j])
        } else if tau[j] < lo[j] {
            (lo[j] - tau[j], lo[j])
        } else {
            continue;
        };
        let rel = excess / inp.limit[j];
        if rel > worst_excess {
            worst_excess = rel;
            worst = Some((j, edge));
        }
    }
    worst
}

/// The torques of the computed-torque law within the limits (see the module header).
pub fn allocate_torques(inp: &AllocInput) -> AllocOutput {
    let mut acc_known = [false; NQ];
    for (k, a) in acc_known.iter_mut().zip(&inp.acc) {
        *k = a.is_finite();
    }
    acc_known[0] = false;
    acc_known[1] = false;
    if let Some(h) = inp.stance_hip {
        acc_known[3 + h] = false;
    }
    let mut tau_known = [false; 6];
    let mut tau_fixed = [0.0; 6];
    let mut out = AllocOutput::default();
    for round in 0..7 {
        let Some((_, tau)) = solve_partition(inp, &acc_known, &inp.acc, &tau_known, &tau_fixed)
        else {
            out.singular = true;
            out.tau = [0.0; 6];
            return out;
        };
        if round == 0 {
            out.demand = tau;
        }
        let worst = match &inp.band {
            None => worst_outside_limit(inp, &tau, &tau_known),
            Some(band) => worst_outside_band(inp, band, &tau, &tau_known),
        };
        match worst {
            None => {
                out.tau = tau;
                return out;
            }
            Some((j, edge)) => {
                tau_known[j] = true;
                tau_fixed[j] = edge;
                if edge.abs() >= inp.limit[j] {
                    out.saturated |= 1 << j;
                } else {
                    out.rate_limited |= 1 << j;
                }
                if Some(j) == inp.stance_hip {
                    acc_known[2] = false;
                    out.pitch_freed = true;
                } else {
                    acc_known[3 + j] = false;
                }
            }
        }
    }
    // Every joint saturated: all torques at their limits (already within bounds).
    out.tau = tau_fixed;
    out
}

#[cfg(test)]
#[path = "alloc_tests.rs"]
mod tests;
