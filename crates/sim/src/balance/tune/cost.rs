//! The tuning's cost of one rollout (the formula of module [`crate::balance::tune`]'s
//! header) and a lower bound on it from a rollout still under way, so that the swarm can
//! stop a particle's rollouts once its cost provably cannot beat its personal best (issue
//! 26, "tuning twice as fast"): such a particle's cost changes nothing the swarm keeps
//! (its personal best, the global best, their positions, the restart ranking all see only
//! costs below the personal best), so the tuned parameters stay bit for bit. (The swarm's
//! own per-iteration record, its iteration-best and mean cost, sees the bound; `tune` does
//! not return that record.)
//!
//! The bound, term by term, for a window of N steps of which the first k are walked
//! (settling 0, so every step counts; n ≤ N steps in the end):
//! - mean loss Σ_n ℓ / n ≥ Σ_k ℓ / N (ℓ ≥ 0 adds, n ≤ N);
//! - effort from the torque peaks so far (peaks only grow);
//! - share of steps at a limit ≥ (count so far) / N; RMS pitch and worst-joint RMS errors
//!   ≥ √(Σ_k e² / N);
//! - fall, speed, stride time and stride length ≥ 0.
//!
//! It is exact in floating point, not only in real numbers: every term is computed by the
//! same operations as in the cost, on a numerator no larger and a denominator no smaller,
//! and IEEE-754 rounding is monotone (a ≤ a', b ≤ b' ⇒ fl(a + b) ≤ fl(a' + b'), likewise
//! for ×, ÷ by a positive number and √), so that the bound's left-to-right sum of the terms
//! is never above the cost's. It needs non-negative weights and a positive reference speed
//! ([`bound_applies`]); otherwise the swarm evaluates every rollout to its end.
//!
//! [`Evaluator`] runs one scenario, or a particle's scenarios in turn with the bound looked
//! at every [`CHECK_EVERY`] steps.

use crate::balance::control::{Walker, WalkerState};
use crate::balance::params::BalanceParams;
use crate::balance::run::{BalanceMetrics, BalanceRun, Quiet, RunOptions};
use crate::balance::tune::TuneConfig;
use crate::balance::walk::run_balanced_until;
use crate::pd::NJOINT;
use crate::plant::Workspace;

/// The cost of a finished rollout `r` from `start` over `window_s` (module
/// [`crate::balance::tune`]'s header): `weights` (fall, speed, effort, limit, stride time,
/// trunk pitch), `extra` (worst joint, stride length). Non-finite costs read `+∞`.
pub(crate) fn cost_of_run(
    walker: &Walker,
    r: &BalanceRun,
    start: &WalkerState,
    window_s: f64,
    weights: &[f64; 6],
    extra: &[f64; 2],
) -> f64 {
    let m = &r.metrics;
    let t_run = r.last.dyn_state.t - start.dyn_state.t;
    let fall = if r.survived() {
        0.0
    } else {
        1.0 - (t_run / window_s).clamp(0.0, 1.0)
    };
    let v_ref = walker.plant.target.reference().speed_mps();
    let v = if t_run > 0.0 {
        (r.last.dyn_state.q[0] - start.dyn_state.q[0]) / t_run
    } else {
        0.0
    };
    let effort = effort(walker, &m.torque_peak_nm);
    let at_limit = m.at_limit_fraction().iter().sum::<f64>() / 6.0;
    let loss = if m.n > 0 { m.mean_loss() } else { 10.0 };
    let t_ref = walker.stride_time_s();
    let l_ref = v_ref * t_ref;
    let (stride_err, length_err) = match m.stride(start.dyn_state.t + 1.0) {
        Some((t, l)) => (((t - t_ref) / t_ref).abs(), ((l - l_ref) / l_ref).abs()),
        None => (1.0, 1.0),
    };
    let worst_joint = if m.n > 0 {
        m.rms_error_rad().iter().fold(0.0f64, |a, b| a.max(*b))
    } else {
        1.0
    };
    let j = loss
        + weights[0] * fall
        + weights[1] * ((v - v_ref).abs() / v_ref)
        + weights[2] * effort
        + weights[3] * at_limit
        + weights[4] * stride_err
        + weights[5] * m.rms_pitch_error_rad()
        + extra[0] * worst_joint
        + extra[1] * length_err;
    if j.is_finite() { j } else { f64::INFINITY }
}

/// Σ_j (τ_peak,j / τ_max,j)² / 6.
fn effort(walker: &Walker, peak: &[f64; NJOINT]) -> f64 {
    let limit = walker.settings.torque_limit_nm;
    peak.iter()
        .zip(&limit)
        .map(|(t, l)| (t / l).powi(2))
        .sum::<f64>()
        / 6.0
}

/// Whether [`cost_lower_bound`] bounds [`cost_of_run`]: every weight ≥ 0, a positive
/// reference speed and positive torque limits.
pub(crate) fn bound_applies(walker: &Walker, weights: &[f64; 6], extra: &[f64; 2]) -> bool {
    weights.iter().chain(extra).all(|w| *w >= 0.0)
        && walker.plant.target.reference().speed_mps() > 0.0
        && walker.settings.torque_limit_nm.iter().all(|l| *l > 0.0)
}

/// A lower bound on the [`cost_of_run`] of a rollout of `n_max` steps (settling 0) whose
/// metrics so far are `m` (module header).
pub(crate) fn cost_lower_bound(
    walker: &Walker,
    m: &BalanceMetrics,
    n_max: u64,
    weights: &[f64; 6],
    extra: &[f64; 2],
) -> f64 {
    let n = n_max as f64;
    let at_limit = m.at_limit.map(|v| v as f64 / n).iter().sum::<f64>() / 6.0;
    let loss = m.sum_loss / n;
    let pitch = (m.sum_pitch_e2 / n).sqrt();
    let worst_joint = m
        .sum_e2
        .map(|s| (s / n).sqrt())
        .iter()
        .fold(0.0f64, |a, b| a.max(*b));
    loss + weights[0] * 0.0
        + weights[1] * 0.0
        + weights[2] * effort(walker, &m.torque_peak_nm)
        + weights[3] * at_limit
        + weights[4] * 0.0
        + weights[5] * pitch
        + extra[0] * worst_joint
        + extra[1] * 0.0
}

/// A lower bound on a particle's cost, the mean of its `parts` (one per scenario, in
/// scenario order): the same sum as the cost's, over the parts known or bounded so far and
/// zeros for the others.
pub(crate) fn mean_bound(parts: &[f64]) -> f64 {
    parts.iter().sum::<f64>() / parts.len() as f64
}

/// One scenario of a particle: the walker (index), the start state, a push (N, 0.1 s at
/// the start) and a joint-angle noise seed (with `TuneConfig::noise_rad`).
pub(crate) type Scenario = (usize, WalkerState, Option<f64>, Option<u64>);

/// The rollouts of one iteration: every walker, scenario and the settings.
pub(crate) struct Evaluator<'a> {
    pub(crate) walkers: &'a [&'a Walker],
    pub(crate) scen: &'a [Scenario],
    pub(crate) cfg: &'a TuneConfig,
}

/// Steps between two looks at a rollout's cost bound (5 ms at the 0.1 ms step).
pub(crate) const CHECK_EVERY: u64 = 50;

impl Evaluator<'_> {
    /// Scenario `k`'s cost with `params` and the steps walked; with `stop_if` (the costs of
    /// the particle's earlier scenarios, zeros after, and its personal best), `None` once
    /// the particle's mean cost provably reaches that best (module
    /// header).
    pub(crate) fn scenario(
        &self,
        params: &BalanceParams,
        ws: &mut Workspace,
        k: usize,
        stop_if: Option<(&mut [f64], f64)>,
    ) -> (Option<f64>, u64) {
        let (wi, start, push, noise) = &self.scen[k];
        let walker = self.walkers[*wi];
        let window_s = self.cfg.window_s;
        let (weights, extra) = (&self.cfg.weights, &self.cfg.extra_weights);
        let mut opts = RunOptions::plain(window_s);
        opts.settle_s = 0.0;
        opts.push = push.map(|f| crate::balance::run::Push {
            start_s: start.dyn_state.t,
            duration_s: 0.1,
            force_n: f,
        });
        if let Some(seed) = noise {
            opts.noise_rad = self.cfg.noise_rad;
            opts.seed = *seed;
        }
        let n_max = ((window_s / walker.plant.dt()).round() as u64).max(1);
        let (r, stopped) = match stop_if {
            None => run_balanced_until(walker, params, ws, start, &opts, &mut Quiet, 0, |_| false),
            Some((parts, best)) => run_balanced_until(
                walker,
                params,
                ws,
                start,
                &opts,
                &mut Quiet,
                CHECK_EVERY,
                |m| {
                    parts[k] = cost_lower_bound(walker, m, n_max, weights, extra);
                    mean_bound(parts) >= best
                },
            ),
        };
        let n = r.last.steps - start.steps;
        let cost = (!stopped).then(|| cost_of_run(walker, &r, start, window_s, weights, extra));
        (cost, n)
    }

    /// A particle's cost over its scenarios in turn and the steps walked; cut short once it
    /// provably reaches `best`, then a bound ≥ `best` (what the swarm is told instead: a
    /// cost ≥ the personal best changes nothing it keeps).
    pub(crate) fn particle(
        &self,
        params: &BalanceParams,
        ws: &mut Workspace,
        best: f64,
    ) -> (f64, u64) {
        let mut parts = vec![0.0; self.scen.len()];
        let mut steps = 0;
        for k in 0..self.scen.len() {
            let bound = mean_bound(&parts);
            if bound >= best {
                return (bound, steps);
            }
            let (cost, n) = self.scenario(params, ws, k, Some((&mut parts, best)));
            steps += n;
            match cost {
                Some(c) => parts[k] = c,
                None => return (mean_bound(&parts), steps),
            }
        }
        (mean_bound(&parts), steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::balance::params::BalanceSettings;
    use crate::balance::setup::{GroundChoice, balanced_walker};
    use crate::balance::summary::committed_params;

    #[test]
    fn the_bound_never_exceeds_the_cost_and_rises_towards_it() {
        // The committed set walks 1 s from the start (it survives), and pushed by 3 kN for
        // 0.1 s it falls: along both, the bound at every 100th step is ≤ the final cost
        // (checked on the IEEE values, not with a tolerance) and never falls.
        let robot = biped_model::Robot::default_robot().expect("robot");
        let params = committed_params().expect("committed").0;
        let (weights, extra) = ([10.0, 1.5, 0.2, 1.0, 2.0, 2.0], [6.0, 1.0]);
        let w = balanced_walker(
            &robot,
            GroundChoice::RubberSole,
            0.0,
            params,
            BalanceSettings::default(),
        )
        .expect("walker");
        assert!(bound_applies(&w, &weights, &extra));
        for (push, falls) in [(None, false), (Some(3000.0), true)] {
            let start = w.initial_state(0.2);
            let mut opts = RunOptions::plain(1.0);
            opts.settle_s = 0.0;
            opts.push = push.map(|f| crate::balance::run::Push {
                start_s: start.dyn_state.t,
                duration_s: 0.1,
                force_n: f,
            });
            let n_max = ((1.0 / w.plant.dt()).round() as u64).max(1);
            let mut ws = Workspace::new(&w.plant);
            let mut bounds = Vec::new();
            let (r, stopped) =
                run_balanced_until(&w, &params, &mut ws, &start, &opts, &mut Quiet, 100, |m| {
                    bounds.push(cost_lower_bound(&w, m, n_max, &weights, &extra));
                    false
                });
            assert!(!stopped);
            assert_eq!(r.survived(), !falls, "{:?}", r.fall);
            let cost = cost_of_run(&w, &r, &start, 1.0, &weights, &extra);
            assert!(bounds.len() >= 5, "{}", bounds.len());
            assert!(bounds.windows(2).all(|b| b[0] <= b[1]));
            assert!(bounds.iter().all(|b| *b <= cost), "{bounds:?} > {cost}");
            assert!(bounds[bounds.len() - 1] > 0.0);
        }
    }
}
