//! Push recovery (issue 10's robustness test, after SIMBICON's protocol in
//! `simbicon-anchor.md` §2): a horizontal force on the trunk's COM for 0.1 s, starting at
//! mid-stance — the first moment after `after_s` in a right stance when the COM passes over
//! the stance ankle (from behind it to over it: a stance already past its middle at
//! `after_s` is skipped; before 2026-12-21 a state already past the ankle counted, and the
//! default set was pushed at 5.00 s in its late stance, docs/walking-notebook.md item 20).
//! "Survived" = no fall nor divergence for `hold_s` after the push. The largest survived
//! force is found by bisection (to `tol_n`) from one snapshot, so every
//! trial starts from the same state; survival need not be monotone in the force, so the
//! result is the bisection's answer for this protocol, not a proof.
//!
//! One moment is one sample of a quantity that varies from stride to stride (the state at
//! mid-stance differs a little each stride, and survival is not smooth in it): the QP set
//! survives 24.6–30.9 N·s forward and 26.6–50.0 N·s backward over eight successive moments.
//! [`push_scan`] repeats the test at `n` successive right mid-stances (each bisected from
//! its own snapshot, in parallel; every moment's result is independent of the thread
//! count) and reports the smallest and the median survived push each way.

use rayon::prelude::*;

use crate::balance::control::{Walker, WalkerState};
use crate::balance::params::BalanceParams;
use crate::balance::run::{Push, Quiet, RunOptions, StepObserver};
use crate::balance::walk::run_balanced_with;
use crate::plant::Workspace;

/// Push-test settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushProtocol {
    /// Earliest push time, s.
    pub after_s: f64,
    /// Push duration, s.
    pub duration_s: f64,
    /// Walking time required after the push, s.
    pub hold_s: f64,
    /// Largest force tried, N.
    pub max_n: f64,
    /// Bisection tolerance, N.
    pub tol_n: f64,
}

impl Default for PushProtocol {
    fn default() -> Self {
        PushProtocol {
            after_s: 5.0,
            duration_s: 0.1,
            hold_s: 5.0,
            max_n: 2000.0,
            tol_n: 5.0,
        }
    }
}

/// Result: largest survived impulse each way, N·s (force × duration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushResult {
    /// Forward.
    pub forward_ns: f64,
    /// Backward.
    pub backward_ns: f64,
    /// Time the pushes start, s.
    pub push_time_s: f64,
}

/// Records the push moments: in each right stance after `after_s`, the state at which the
/// COM passes over the right ankle (behind it at the previous step, over or ahead of it
/// now), up to `n` of them. A right stance already past its middle at `after_s` does not
/// count: its push would land in the late stance.
struct Finder {
    after_s: f64,
    n: usize,
    /// Heel-strike count of the right stance in which the COM was last seen behind the
    /// ankle (after `after_s`), not yet recorded.
    armed: Option<u32>,
    found: Vec<WalkerState>,
}

impl StepObserver for Finder {
    fn on_step(
        &mut self,
        w: &Walker,
        s: &WalkerState,
        _: &crate::balance::control::BalanceStep,
        ws: &Workspace,
    ) {
        if self.found.len() >= self.n || s.dyn_state.t < self.after_s || s.stance != 0 {
            return;
        }
        // Kinematics in ws.data are those of the step's start: close enough (0.1 ms).
        let com = biped_dyn::center_of_mass(&w.plant.model, &ws.data);
        if com[0] < ws.data.joint_pos_m[2][0] {
            self.armed = Some(s.strikes);
        } else if self.armed == Some(s.strikes) {
            self.found.push(*s);
            self.armed = None;
        }
    }
}

/// Whether `params` survive a push of `force_n` from `snap`.
fn survives(
    walker: &Walker,
    params: &BalanceParams,
    ws: &mut Workspace,
    snap: &WalkerState,
    force_n: f64,
    p: &PushProtocol,
) -> bool {
    let mut opts = RunOptions::plain(p.duration_s + p.hold_s);
    opts.settle_s = 0.0;
    opts.push = Some(Push {
        start_s: snap.dyn_state.t,
        duration_s: p.duration_s,
        force_n,
    });
    run_balanced_with(walker, params, ws, snap, &opts, &mut Quiet).survived()
}

/// The first `n` push moments reached from `start` with `params` (fewer if the robot falls
/// first or walks 3 s without one).
fn push_moments(
    walker: &Walker,
    params: &BalanceParams,
    start: &WalkerState,
    p: &PushProtocol,
    n: usize,
) -> Vec<WalkerState> {
    let mut ws = Workspace::new(&walker.plant);
    let mut f = Finder {
        after_s: p.after_s,
        n,
        armed: None,
        found: Vec::with_capacity(n),
    };
    // Each stride has one right stance; 3 s more than n − 1 reference strides is ample.
    let horizon = p.after_s + 3.0 + n.saturating_sub(1) as f64 * walker.stride_time_s();
    let mut opts = RunOptions::plain(horizon);
    opts.settle_s = 0.0;
    let _ = run_balanced_with(walker, params, &mut ws, start, &opts, &mut f);
    f.found
}

/// The push moment reached from `start` with `params`, or `None` if the robot falls first.
pub fn push_moment(
    walker: &Walker,
    params: &BalanceParams,
    start: &WalkerState,
    p: &PushProtocol,
) -> Option<WalkerState> {
    push_moments(walker, params, start, p, 1).into_iter().next()
}

/// Largest survived push each way (bisection; see the module header). `None` if the robot
/// does not reach the push moment.
pub fn push_test(
    walker: &Walker,
    params: &BalanceParams,
    start: &WalkerState,
    p: &PushProtocol,
) -> Option<PushResult> {
    let snap = push_moment(walker, params, start, p)?;
    Some(push_test_at(walker, params, &snap, p))
}

/// The bisection of [`push_test`] from the push moment `snap`.
fn push_test_at(
    walker: &Walker,
    params: &BalanceParams,
    snap: &WalkerState,
    p: &PushProtocol,
) -> PushResult {
    let snap = *snap;
    let mut ws = Workspace::new(&walker.plant);
    let mut best = [0.0f64; 2];
    for (k, sign) in [1.0f64, -1.0].into_iter().enumerate() {
        let (mut lo, mut hi) = (0.0, p.max_n);
        if !survives(walker, params, &mut ws, &snap, 0.0, p) {
            return PushResult {
                forward_ns: 0.0,
                backward_ns: 0.0,
                push_time_s: snap.dyn_state.t,
            };
        }
        if survives(walker, params, &mut ws, &snap, sign * hi, p) {
            lo = hi;
        } else {
            let mut guard = 0;
            while hi - lo > p.tol_n && guard < 64 {
                guard += 1;
                let mid = 0.5 * (lo + hi);
                if survives(walker, params, &mut ws, &snap, sign * mid, p) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
        }
        best[k] = lo * p.duration_s;
    }
    PushResult {
        forward_ns: best[0],
        backward_ns: best[1],
        push_time_s: snap.dyn_state.t,
    }
}

/// The push test at successive moments and its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct PushScan {
    /// One result per moment, in time order.
    pub moments: Vec<PushResult>,
    /// Smallest survived push, forward and backward, N·s.
    pub min_ns: [f64; 2],
    /// Median survived push (mean of the middle two for an even count), N·s.
    pub median_ns: [f64; 2],
}

/// Median of a non-empty slice.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// [`push_test`] at the first `n` right mid-stances after `p.after_s` (see the module
/// header), bisected in parallel. `None` if the robot falls before the first; fewer moments
/// than `n` if it falls (or stops stepping) before the last.
pub fn push_scan(
    walker: &Walker,
    params: &BalanceParams,
    start: &WalkerState,
    p: &PushProtocol,
    n: usize,
) -> Option<PushScan> {
    let snaps = push_moments(walker, params, start, p, n.max(1));
    if snaps.is_empty() {
        return None;
    }
    let moments: Vec<PushResult> = snaps
        .par_iter()
        .map(|s| push_test_at(walker, params, s, p))
        .collect();
    let mut fwd: Vec<f64> = moments.iter().map(|r| r.forward_ns).collect();
    let mut bwd: Vec<f64> = moments.iter().map(|r| r.backward_ns).collect();
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    Some(PushScan {
        min_ns: [min(&fwd), min(&bwd)],
        median_ns: [median(&mut fwd), median(&mut bwd)],
        moments,
    })
}
