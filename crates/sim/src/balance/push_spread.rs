//! Pushes at any moment of the stride (issue 22's protocol): 0.1 s horizontal pushes on the
//! trunk COM of impulse J, starting at t_k = `start_s` + (k + ½)·T/n, k = 0…n−1, T the
//! walk's own stride time (its same-foot heel strikes after the settling time, measured on
//! an unpushed walk first); forward and backward at each moment; survived = no fall nor
//! divergence within `hold_s` after the push ends. Every trial walks from the start with
//! its push (the controller's whole memory, estimator included, is the walk's own), the
//! trials in parallel, each independent of the thread count.
//!
//! One moment is one sample: the share survived over the stride is the measure, not the
//! largest push at one moment ([`crate::balance::push`]).

use rayon::prelude::*;

use crate::balance::control::{Walker, WalkerState};
use crate::balance::params::BalanceParams;
use crate::balance::run::{Push, Quiet, RunOptions};
use crate::balance::walk::run_balanced_with;
use crate::plant::Workspace;

/// The protocol (module header).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpreadProtocol {
    /// Moments over one stride.
    pub n: usize,
    /// Impulse of each push, N·s.
    pub impulse_ns: f64,
    /// First stride's start, s.
    pub start_s: f64,
    /// Push duration, s.
    pub duration_s: f64,
    /// Walking required after the push ends, s.
    pub hold_s: f64,
}

impl SpreadProtocol {
    /// Issue 22's: `n` moments from 4 s, 0.1 s pushes, 4 s after.
    pub fn issue22(n: usize, impulse_ns: f64) -> Self {
        SpreadProtocol {
            n,
            impulse_ns,
            start_s: 4.0,
            duration_s: 0.1,
            hold_s: 4.0,
        }
    }
}

/// One moment's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpreadMoment {
    /// Push start, s.
    pub push_time_s: f64,
    /// Its phase in the stride, (k + ½)/n.
    pub phase: f64,
    /// Survived the forward push.
    pub forward: bool,
    /// Survived the backward push.
    pub backward: bool,
}

/// The outcome of the protocol.
#[derive(Debug, Clone, PartialEq)]
pub struct PushSpread {
    /// The walk's own stride time T, s.
    pub stride_time_s: f64,
    /// Every moment.
    pub moments: Vec<SpreadMoment>,
    /// Share of moments survived, forward and backward.
    pub share: [f64; 2],
}

/// Runs the protocol from `start` with `params` and the run options `base` (noise,
/// estimator; their push and schedule are replaced). `None` if the unpushed walk falls
/// before the last push would end, or shows no stride.
pub fn push_spread(
    walker: &Walker,
    params: &BalanceParams,
    start: &WalkerState,
    base: &RunOptions,
    proto: &SpreadProtocol,
) -> Option<PushSpread> {
    if proto.n == 0 {
        return None;
    }
    let t0 = start.dyn_state.t;
    let t_ref = walker.stride_time_s();
    let mut opts = *base;
    opts.push = None;
    opts.schedule = [None; crate::balance::run::MAX_SCHEDULED_PUSHES];
    // The walk's own stride time: an unpushed walk through the last moment and its hold.
    let span = proto.start_s + 1.5 * t_ref + proto.duration_s + proto.hold_s;
    opts.seconds = span;
    let mut ws = Workspace::new(&walker.plant);
    let plain = run_balanced_with(walker, params, &mut ws, start, &opts, &mut Quiet);
    if !plain.survived() {
        return None;
    }
    let (period, _) = plain.metrics.stride(plain.settle_s)?;
    let times: Vec<f64> = (0..proto.n)
        .map(|k| t0 + proto.start_s + (k as f64 + 0.5) * period / proto.n as f64)
        .collect();
    let force = proto.impulse_ns / proto.duration_s;
    let trials: Vec<(usize, f64)> = (0..proto.n)
        .flat_map(|k| [(k, force), (k, -force)])
        .collect();
    let survived: Vec<bool> = trials
        .par_iter()
        .map_init(
            || Workspace::new(&walker.plant),
            |ws, &(k, f)| {
                let mut o = opts;
                o.seconds = times[k] - t0 + proto.duration_s + proto.hold_s;
                o.push = Some(Push {
                    start_s: times[k],
                    duration_s: proto.duration_s,
                    force_n: f,
                });
                run_balanced_with(walker, params, ws, start, &o, &mut Quiet).survived()
            },
        )
        .collect();
    let moments: Vec<SpreadMoment> = (0..proto.n)
        .map(|k| SpreadMoment {
            push_time_s: times[k],
            phase: (k as f64 + 0.5) / proto.n as f64,
            forward: survived[2 * k],
            backward: survived[2 * k + 1],
        })
        .collect();
    let n = proto.n as f64;
    let share = [
        moments.iter().filter(|m| m.forward).count() as f64 / n,
        moments.iter().filter(|m| m.backward).count() as f64 / n,
    ];
    Some(PushSpread {
        stride_time_s: period,
        moments,
        share,
    })
}
