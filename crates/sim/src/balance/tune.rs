//! Tuning the balanced walk with the project's swarm (report §4.1, in a form that works):
//! every particle is rolled out from the *same* snapshot over the same window, in parallel
//! (one [`Workspace`] per rollout), costs collected in particle order, so a seed gives the
//! same parameters for any number of threads.
//!
//! Cost of one rollout of length W from a snapshot (lower is better):
//! J = mean_t [ α‖e‖ + β‖ė‖ ] (eq. 4.4, α = 1, β = 0.1, rad)
//!   + w_fall · (1 − t_fall / W)            (falls and divergences; 0 if it survives)
//!   + w_speed · |v̄ − v_ref| / v_ref        (mean hip speed over the window)
//!   + w_effort · mean_t Σ_j (τ_j / τ_max,j)² / 6
//!   + w_limit · share of steps with a joint held at its limit
//!   + w_stride · |T̄_stride − T_ref| / T_ref    (robot strides after the first second)
//!   + w_pitch · RMS(pitch − pitch_ref)          (rad)
//!   + w_joint · max_j RMS(e_j)                  (rad; the per-joint target)
//!   + w_length · |L̄_stride − L_ref| / L_ref     (L_ref = v_ref T_ref).
//!
//! The errors e are against the *pure* human reference (module [`crate::balance::run`]),
//! whatever reshaping of the targets the particle carries.
//!
//! The snapshots: the start state, and the state the warm start reaches after one window
//! (so a particle is judged on starting and on walking on); optionally the second snapshot
//! again with each of `pushes_n` applied for 0.1 s (recovery) — or, with
//! `pushes_at_mid_stance`, the push test's moment after one window (the COM passing over the
//! right ankle, [`crate::balance::push`]), so that the swarm judges the recovery the push
//! test measures. A particle's cost is the mean over these scenarios.
//!
//! A particle that has a personal best is evaluated scenario by scenario and stopped once
//! its cost provably cannot beat that best (module [`cost`]; issue 26): the outcome is bit
//! for bit that of running every rollout to its end ([`tune_on_every_rollout`]), with
//! fewer steps.

pub mod cost;
pub mod spread;

use rayon::prelude::*;

use crate::balance::control::{Walker, WalkerState};
use crate::balance::params::{BalanceParams, NPARAM, PARAM_BOUNDS};
use crate::balance::run::{Quiet, RunOptions};
use crate::balance::walk::run_balanced_with;
use crate::error::SimError;
use crate::plant::Workspace;
use cost::{Evaluator, Scenario, bound_applies, cost_of_run, mean_bound};

/// Settings of a tuning run.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneConfig {
    /// Swarm size.
    pub particles: usize,
    /// Iterations.
    pub iterations: usize,
    /// Seed of the swarm.
    pub seed: u64,
    /// Rollout window, s.
    pub window_s: f64,
    /// Weights (fall, speed, effort, limit, stride time, trunk pitch).
    pub weights: [f64; 6],
    /// Weights of the worst joint's RMS error and of the stride-length error.
    pub extra_weights: [f64; 2],
    /// Parameters of the first particle (warm start).
    pub start: BalanceParams,
    /// Start phase of the walk.
    pub phase0: f64,
    /// Horizontal pushes (N, 0.1 s at the window start) also rolled out from the second
    /// snapshot, so that the swarm also judges recovery (empty: none).
    pub pushes_n: Vec<f64>,
    /// Push at the push test's moment (the first right mid-stance after one window, reached
    /// by the warm start) instead of at the second snapshot.
    pub pushes_at_mid_stance: bool,
    /// Push moments spread over one stride (issue 22: "pushes at any moment"): with n > 0
    /// each push is applied at the n moments t_k = t₁ + (k + ½)·T/n, k = 0…n−1, after the
    /// second snapshot t₁ (T the reference stride time), from the states the warm start
    /// reaches there, instead of at one moment. 0: one moment (the fields above).
    pub push_moments: usize,
    /// The swarm's preset (default: Clerc–Kennedy constriction; see docs/pso.md).
    pub variant: biped_pso::Variant,
    /// Which parameters the swarm moves (in [`crate::balance::PARAM_NAMES`] order; the
    /// others stay at `start`). Empty: all.
    pub free: Vec<bool>,
    /// Joint-angle sensor noise of the noise scenarios, rad RMS (the walk's band-limited
    /// noise, `RunOptions::noise_rad`); used only with `noise_seeds`.
    pub noise_rad: f64,
    /// One more scenario per seed (issue 22): the start snapshot walked with `noise_rad` of
    /// joint-angle noise of that seed, so that the swarm judges noise tolerance. Empty: none.
    pub noise_seeds: Vec<u64>,
    /// Where the other particles start (issue 26, "tuning twice as fast"): `None`, uniformly
    /// over the parameter bounds (the swarm's own draw); `Some(r)`, uniformly within ±r of
    /// each bound's range around the warm start (clipped to the bounds; module
    /// [`crate::balance::tune::spread`]), so that a warm-started stage searches near the set
    /// it refines instead of spending rollouts on sets that fall at once.
    pub init_spread: Option<f64>,
}

impl TuneConfig {
    /// The default budget: 32 particles × 30 iterations, 6 s windows from two snapshots and
    /// the second one pushed ±200 N for 0.1 s (four scenarios per particle), every parameter
    /// free, with the cost weights of the committed set's last stage (so `walk --tune`
    /// continues the recipe that produced `fixtures/walk/balanced.json`).
    pub fn standard(seed: u64) -> Self {
        TuneConfig {
            particles: 32,
            iterations: 30,
            seed,
            window_s: 6.0,
            // Stage 8 of the committed set (fixtures/walk/balanced.json): speed and stride time
            // weighted 1.5 and 2, the worst joint's RMS 6, the stride length 1.
            weights: [10.0, 1.5, 0.2, 1.0, 2.0, 2.0],
            extra_weights: [6.0, 1.0],
            start: BalanceParams::default(),
            phase0: 0.2,
            pushes_n: vec![200.0, -200.0],
            pushes_at_mid_stance: false,
            push_moments: 0,
            variant: biped_pso::Variant::Constriction,
            free: Vec::new(),
            noise_rad: 0.0,
            noise_seeds: Vec::new(),
            init_spread: None,
        }
    }
}

/// Result of a tuning run.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneOutcome {
    /// The best parameters.
    pub params: BalanceParams,
    /// Their cost.
    pub cost: f64,
    /// Best cost after each iteration.
    pub best_history: Vec<f64>,
    /// Rollouts judged: particles × scenarios × iterations (a rollout cut short because its
    /// particle's cost could no longer beat its personal best counts too).
    pub evaluations: usize,
    /// Integration steps the rollouts walked.
    pub steps: u64,
}

/// The cost of `params` rolled out from `start` for `window_s` (see the module header),
/// without the worst-joint and stride-length terms and without a push.
pub fn rollout_cost(
    walker: &Walker,
    params: &BalanceParams,
    ws: &mut Workspace,
    start: &WalkerState,
    window_s: f64,
    weights: &[f64; 6],
) -> f64 {
    rollout_cost_full(
        walker,
        params,
        ws,
        start,
        window_s,
        weights,
        &[0.0, 0.0],
        None,
    )
}

/// [`rollout_cost`] with the worst-joint and stride-length terms weighted by `extra` (see the
/// module header) and an optional push at the window start (force, N, for 0.1 s).
#[allow(clippy::too_many_arguments)]
pub fn rollout_cost_full(
    walker: &Walker,
    params: &BalanceParams,
    ws: &mut Workspace,
    start: &WalkerState,
    window_s: f64,
    weights: &[f64; 6],
    extra: &[f64; 2],
    push_n: Option<f64>,
) -> f64 {
    let mut opts = RunOptions::plain(window_s);
    opts.settle_s = 0.0;
    opts.push = push_n.map(|f| crate::balance::run::Push {
        start_s: start.dyn_state.t,
        duration_s: 0.1,
        force_n: f,
    });
    let r = run_balanced_with(walker, params, ws, start, &opts, &mut Quiet);
    cost_of_run(walker, &r, start, window_s, weights, extra)
}

/// Tunes the walker's parameters from its start state with the swarm.
pub fn tune<F: FnMut(usize, f64)>(
    walker: &Walker,
    cfg: &TuneConfig,
    progress: F,
) -> Result<TuneOutcome, SimError> {
    tune_on(walker, &[], cfg, progress)
}

/// [`tune`] with more plants judged too (e.g. a slope, another trunk mass): each adds the
/// rollout from its own start state to every particle's scenarios, so the parameters are
/// tuned for the set (robustness by design, not by luck).
pub fn tune_on<F: FnMut(usize, f64)>(
    walker: &Walker,
    others: &[Walker],
    cfg: &TuneConfig,
    progress: F,
) -> Result<TuneOutcome, SimError> {
    tune_on_with(walker, others, cfg, true, progress)
}

/// [`tune_on`] with every rollout of every particle run to its end (no cut once a
/// particle's cost cannot beat its personal best, module [`crate::balance::tune::cost`]):
/// the same outcome but for `steps`, slower; the reference the cut is tested against.
pub fn tune_on_every_rollout<F: FnMut(usize, f64)>(
    walker: &Walker,
    others: &[Walker],
    cfg: &TuneConfig,
    progress: F,
) -> Result<TuneOutcome, SimError> {
    tune_on_with(walker, others, cfg, false, progress)
}

fn tune_on_with<F: FnMut(usize, f64)>(
    walker: &Walker,
    others: &[Walker],
    cfg: &TuneConfig,
    cut: bool,
    mut progress: F,
) -> Result<TuneOutcome, SimError> {
    let start_full = cfg.start.to_array();
    if !cfg.free.is_empty() && cfg.free.len() != NPARAM {
        return Err(SimError::WrongLength {
            what: "tuning mask",
            got: cfg.free.len(),
            expected: NPARAM,
        });
    }
    if let Some(r) = cfg.init_spread
        && !(r > 0.0 && r <= 1.0)
    {
        return Err(SimError::BadSetting {
            field: "tune_init_spread".into(),
            message: format!("must be in (0, 1] (a share of each parameter's range), got {r}"),
        });
    }
    let idx: Vec<usize> = (0..NPARAM)
        .filter(|&i| cfg.free.is_empty() || cfg.free[i])
        .collect();
    let full = |x: &[f64]| {
        let mut v = start_full;
        for (k, &i) in idx.iter().enumerate() {
            v[i] = x[k];
        }
        v
    };
    let lo: Vec<f64> = idx.iter().map(|&i| PARAM_BOUNDS[i].0).collect();
    let hi: Vec<f64> = idx.iter().map(|&i| PARAM_BOUNDS[i].1).collect();
    let bounds = biped_pso::Bounds::new(lo, hi)?;
    let swarm_cfg = cfg
        .variant
        .config()
        .with_seed(cfg.seed)
        .with_particles(cfg.particles)
        .with_max_iters(cfg.iterations);
    let start_x: Vec<f64> = idx
        .iter()
        .map(|&i| start_full[i].clamp(PARAM_BOUNDS[i].0, PARAM_BOUNDS[i].1))
        .collect();
    let starts = match cfg.init_spread {
        None => vec![start_x],
        Some(r) => spread::local_starts(&start_x, &bounds, r, cfg.particles, cfg.seed),
    };
    let mut swarm = biped_pso::Swarm::with_warm_start(bounds, swarm_cfg, &starts)?;
    // Snapshots: the start, and the state reached by the warm start after `window_s` (when
    // it gets there upright), so that a particle is judged on starting *and* on walking on.
    let first = walker.initial_state(cfg.phase0);
    let mut snaps = vec![first];
    {
        let mut ws = Workspace::new(&walker.plant);
        let mut opts = RunOptions::plain(cfg.window_s);
        opts.settle_s = 0.0;
        let r = run_balanced_with(walker, &cfg.start, &mut ws, &first, &opts, &mut Quiet);
        if r.survived() {
            snaps.push(r.last);
        }
    }
    // Scenarios (walker, start state, push, noise seed): each snapshot unpushed, the last
    // snapshot with each push, every other walker from its own start, then the start with
    // each noise seed.
    let walkers: Vec<&Walker> = std::iter::once(walker).chain(others.iter()).collect();
    let mut scen: Vec<Scenario> = snaps.iter().map(|s| (0, *s, None, None)).collect();
    let push_snap = if cfg.pushes_at_mid_stance {
        let proto = crate::balance::push::PushProtocol {
            after_s: first.dyn_state.t + cfg.window_s,
            ..Default::default()
        };
        crate::balance::push::push_moment(walker, &cfg.start, &first, &proto)
    } else {
        snaps.last().copied()
    };
    let push_snaps = match (cfg.push_moments, snaps.get(1)) {
        (0, _) => push_snap.into_iter().collect(),
        (n, Some(&second)) => spread_snapshots(walker, &cfg.start, second, n),
        (_, None) => Vec::new(),
    };
    for snap in &push_snaps {
        for &f in &cfg.pushes_n {
            scen.push((0, *snap, Some(f), None));
        }
    }
    for (k, w) in others.iter().enumerate() {
        scen.push((k + 1, w.initial_state(cfg.phase0), None, None));
    }
    if cfg.noise_rad > 0.0 {
        for &seed in &cfg.noise_seeds {
            scen.push((0, first, None, Some(seed)));
        }
    }
    let cut = cut
        && bound_applies(walker, &cfg.weights, &cfg.extra_weights)
        && others
            .iter()
            .all(|w| bound_applies(w, &cfg.weights, &cfg.extra_weights));
    let eval = Evaluator {
        walkers: &walkers,
        scen: &scen,
        cfg,
    };
    let mut best_history = Vec::with_capacity(cfg.iterations);
    let mut evaluations = 0;
    let mut steps = 0;
    // The work of each particle's last evaluation, to hand out the longest jobs first.
    let mut work = vec![0u64; cfg.particles];
    for it in 0..cfg.iterations {
        let rows: Vec<[f64; NPARAM]> = swarm.ask().to_vecs().iter().map(|x| full(x)).collect();
        let pbest = swarm.personal_best_costs();
        // A particle with a finite personal best is one job (its scenarios in turn, cut
        // once its cost cannot beat that best); one without, one job per scenario.
        let mut jobs: Vec<(usize, Option<usize>)> = Vec::new();
        for i in 0..cfg.particles {
            if cut && pbest[i].is_finite() {
                jobs.push((i, None));
            } else {
                jobs.extend((0..scen.len()).map(|k| (i, Some(k))));
            }
        }
        // Without the cut: the flat list in particle order, as before issue 26.
        if cut {
            jobs.sort_by_key(|&(i, _)| std::cmp::Reverse(work[i]));
        }
        let done: Vec<(f64, u64)> = jobs
            .par_iter()
            .with_max_len(if cut { 1 } else { usize::MAX })
            .map_init(
                || Workspace::new(&walker.plant),
                |ws, &(i, k)| match (BalanceParams::from_slice(&rows[i]), k) {
                    (Ok(p), Some(k)) => match eval.scenario(&p, ws, k, None) {
                        (Some(c), n) => (c, n),
                        (None, n) => (f64::INFINITY, n),
                    },
                    (Ok(p), None) => eval.particle(&p, ws, pbest[i]),
                    (Err(_), _) => (f64::INFINITY, 0),
                },
            )
            .collect();
        let mut parts = vec![vec![0.0; scen.len()]; cfg.particles];
        let mut costs: Vec<Option<f64>> = vec![None; cfg.particles];
        work.iter_mut().for_each(|w| *w = 0);
        for (&(i, k), &(c, n)) in jobs.iter().zip(&done) {
            work[i] += n;
            match k {
                Some(k) => parts[i][k] = c,
                None => costs[i] = Some(c),
            }
        }
        let costs: Vec<f64> = (0..cfg.particles)
            .map(|i| costs[i].unwrap_or_else(|| mean_bound(&parts[i])))
            .collect();
        steps += work.iter().sum::<u64>();
        evaluations += cfg.particles * scen.len();
        swarm.tell(&costs)?;
        best_history.push(swarm.best_cost());
        progress(it, swarm.best_cost());
    }
    let params = BalanceParams::from_slice(&full(swarm.best_position()))?;
    Ok(TuneOutcome {
        params,
        cost: swarm.best_cost(),
        best_history,
        evaluations,
        steps,
    })
}

/// The states the warm start `p` reaches from `from` at t₁ + (k + ½)·T/n, k = 0…n−1 (fewer
/// if it falls or diverges on the way).
fn spread_snapshots(
    walker: &Walker,
    p: &BalanceParams,
    from: WalkerState,
    n: usize,
) -> Vec<WalkerState> {
    let mut ws = Workspace::new(&walker.plant);
    let mut s = from;
    let t1 = from.dyn_state.t;
    let period = walker.stride_time_s();
    let ext = crate::balance::control::External::default();
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t_k = t1 + (k as f64 + 0.5) * period / n as f64;
        while s.dyn_state.t < t_k {
            if walker.step_with(p, &mut ws, &mut s, &ext).is_err() {
                return out;
            }
        }
        out.push(s);
    }
    out
}

#[allow(dead_code)]
const _: () = assert!(NPARAM == PARAM_BOUNDS.len());
