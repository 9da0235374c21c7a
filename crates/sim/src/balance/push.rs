//! Push recovery (issue 10's robustness test, after SIMBICON's protocol in
//! `simbicon-anchor.md` §2): a horizontal force on the trunk's COM for 0.1 s, starting at
//! mid-stance — the first moment after `after_s` in a right stance when the COM passes over
//! the stance ankle. "Survived" = no fall nor divergence for `hold_s` after the push. The
//! largest survived force is found by bisection (to `tol_n`) from one snapshot, so every
//! trial starts from the same state; survival need not be monotone in the force, so the
//! result is the bisection's answer for this protocol, not a proof.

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

/// Stops at the push moment (right stance, COM over the right ankle, after `after_s`).
struct Finder {
    after_s: f64,
    found: Option<WalkerState>,
}

impl StepObserver for Finder {
    fn on_step(
        &mut self,
        w: &Walker,
        s: &WalkerState,
        _: &crate::balance::control::BalanceStep,
        ws: &Workspace,
    ) {
        if self.found.is_some() || s.dyn_state.t < self.after_s || s.stance != 0 {
            return;
        }
        // Kinematics in ws.data are those of the step's start: close enough (0.1 ms).
        let com = biped_dyn::center_of_mass(&w.plant.model, &ws.data);
        if com[0] >= ws.data.joint_pos_m[2][0] {
            self.found = Some(*s);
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

/// The push moment reached from `start` with `params`, or `None` if the robot falls first.
pub fn push_moment(
    walker: &Walker,
    params: &BalanceParams,
    start: &WalkerState,
    p: &PushProtocol,
) -> Option<WalkerState> {
    let mut ws = Workspace::new(&walker.plant);
    let mut f = Finder {
        after_s: p.after_s,
        found: None,
    };
    let mut opts = RunOptions::plain(p.after_s + 3.0);
    opts.settle_s = 0.0;
    let _ = run_balanced_with(walker, params, &mut ws, start, &opts, &mut f);
    f.found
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
    let mut ws = Workspace::new(&walker.plant);
    let mut best = [0.0f64; 2];
    for (k, sign) in [1.0f64, -1.0].into_iter().enumerate() {
        let (mut lo, mut hi) = (0.0, p.max_n);
        if !survives(walker, params, &mut ws, &snap, 0.0, p) {
            return Some(PushResult {
                forward_ns: 0.0,
                backward_ns: 0.0,
                push_time_s: snap.dyn_state.t,
            });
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
    Some(PushResult {
        forward_ns: best[0],
        backward_ns: best[1],
        push_time_s: snap.dyn_state.t,
    })
}
