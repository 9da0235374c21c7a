//! An in-process campaign: input i (seed `seed`, ChaCha8 stream i) picks a seed file, mutates
//! it and runs its target on a worker thread under `catch_unwind`; the caller waits at most
//! `time_limit` for it. A panic or an over-time input is a finding, written with its bytes.
//! After a hang the worker cannot be stopped from outside, so the campaign ends there.
//!
//! With `threads` > 1 the index range is split into contiguous slices, one worker each;
//! every input is still the same function of (seed, i), so findings do not depend on it.

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use rand_core::RngCore;

use crate::error::FuzzError;
use crate::mutate::{input_rng, mutate};
use crate::targets::{Context, Problem, Seed, Target, Verdict, run};

/// Settings of a campaign.
#[derive(Debug, Clone)]
pub struct Config {
    /// Inputs to run.
    pub runs: u64,
    /// Campaign seed.
    pub seed: u64,
    /// First input index (to reproduce one input: `first = i`, `runs = 1`).
    pub first: u64,
    /// Time limit per input.
    pub time_limit: Duration,
    /// Worker threads.
    pub threads: usize,
}

/// One violated check with its reproducer.
#[derive(Debug, Clone)]
pub struct Finding {
    /// Input index (reproduce with the same seed and `first = index`).
    pub index: u64,
    /// Target.
    pub target: Target,
    /// Seed file mutated.
    pub seed_name: String,
    /// What went wrong.
    pub problem: Problem,
    /// The input.
    pub input: Vec<u8>,
}

/// Counts per target.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Inputs run.
    pub runs: u64,
    /// Accepted with finite outputs.
    pub accepted: u64,
    /// Rejected with a one-line error.
    pub rejected: u64,
    /// Findings.
    pub findings: u64,
}

/// The result of a campaign.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    /// Per target.
    pub per_target: BTreeMap<Target, Counts>,
    /// Every finding (at most one hang: the campaign stops at it).
    pub findings: Vec<Finding>,
    /// Slowest input (s) and its index.
    pub slowest: (f64, u64),
    /// Wall time (s).
    pub seconds: f64,
}

impl Summary {
    /// Total inputs run.
    pub fn runs(&self) -> u64 {
        self.per_target.values().map(|c| c.runs).sum()
    }
}

/// Input `index`: which seed, and the mutated bytes.
pub fn input(seeds: &[Seed], seed: u64, index: u64) -> (usize, Vec<u8>) {
    let mut rng = input_rng(seed, index);
    let k = (rng.next_u64() % seeds.len() as u64) as usize;
    (k, mutate(&mut rng, &seeds[k].bytes))
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "non-string panic payload".into())
}

type Outcome = Result<Verdict, Problem>;

/// Runs `cfg.runs` inputs from `cfg.first` on `cfg.threads` workers.
pub fn run_campaign(seeds: &[Seed], ctx: &Context, cfg: &Config) -> Result<Summary, FuzzError> {
    if seeds.is_empty() {
        return Err(FuzzError::Config {
            name: "seeds".into(),
            message: "no seed files".into(),
        });
    }
    let threads = cfg.threads.max(1) as u64;
    let start = Instant::now();
    let prev_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let total = Arc::new(Mutex::new(Summary::default()));
    let per = cfg.runs.div_ceil(threads);
    std::thread::scope(|s| {
        for t in 0..threads {
            let lo = cfg.first + t * per;
            let hi = (lo + per).min(cfg.first + cfg.runs);
            let total = Arc::clone(&total);
            s.spawn(move || {
                let part = slice(seeds, ctx, cfg, lo, hi);
                let mut g = total.lock().unwrap_or_else(|e| e.into_inner());
                for (k, c) in part.per_target {
                    let e = g.per_target.entry(k).or_default();
                    e.runs += c.runs;
                    e.accepted += c.accepted;
                    e.rejected += c.rejected;
                    e.findings += c.findings;
                }
                g.findings.extend(part.findings);
                if part.slowest.0 > g.slowest.0 {
                    g.slowest = part.slowest;
                }
            });
        }
    });
    std::panic::set_hook(prev_hook);
    let mut out = Arc::try_unwrap(total)
        .map_err(|_| FuzzError::Worker("summary still shared".into()))?
        .into_inner()
        .unwrap_or_else(|e| e.into_inner());
    out.findings.sort_by_key(|f| f.index);
    out.seconds = start.elapsed().as_secs_f64();
    Ok(out)
}

/// Inputs `lo..hi` on one worker thread, each waited for at most the time limit.
fn slice(seeds: &[Seed], ctx: &Context, cfg: &Config, lo: u64, hi: u64) -> Summary {
    let mut sum = Summary::default();
    let (tx_in, rx_in) = mpsc::channel::<(Target, Vec<u8>)>();
    let (tx_out, rx_out) = mpsc::channel::<Outcome>();
    let ctx = ctx.clone();
    // Detached on purpose: after a hang it is still running and cannot be joined.
    let spawned = std::thread::Builder::new()
        .name("fuzz-worker".into())
        .spawn(move || {
            for (target, bytes) in rx_in {
                let r = catch_unwind(AssertUnwindSafe(|| run(target, &bytes, &ctx)));
                let r = r.unwrap_or_else(|p| {
                    Err(Problem {
                        kind: "panic",
                        detail: panic_text(p.as_ref()),
                    })
                });
                if tx_out.send(r).is_err() {
                    break;
                }
            }
        });
    if spawned.is_err() {
        return sum;
    }
    for index in lo..hi {
        let (k, bytes) = input(seeds, cfg.seed, index);
        let target = seeds[k].target;
        let t0 = Instant::now();
        if tx_in.send((target, bytes.clone())).is_err() {
            break;
        }
        let outcome = match rx_out.recv_timeout(cfg.time_limit) {
            Ok(o) => o,
            Err(_) => Err(Problem {
                kind: "hang",
                detail: format!("no answer within {:?}", cfg.time_limit),
            }),
        };
        let dt = t0.elapsed().as_secs_f64();
        if dt > sum.slowest.0 {
            sum.slowest = (dt, index);
        }
        let c = sum.per_target.entry(target).or_default();
        c.runs += 1;
        let hung = matches!(&outcome, Err(p) if p.kind == "hang");
        match outcome {
            Ok(Verdict::Accepted) => c.accepted += 1,
            Ok(Verdict::Rejected) => c.rejected += 1,
            Err(problem) => {
                c.findings += 1;
                sum.findings.push(Finding {
                    index,
                    target,
                    seed_name: seeds[k].name.clone(),
                    problem,
                    input: bytes,
                });
            }
        }
        if hung {
            break;
        }
    }
    sum
}
