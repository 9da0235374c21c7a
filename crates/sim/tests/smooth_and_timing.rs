//! Issue 22's torque-rate band in the computed-torque allocation and the step-timing
//! adaptation: the band holds every step of a free walk (and binds: the same walk without it
//! steps further), with a zero gain the step timing is bit for bit the walk without it, and the
//! unloaded-stance rule holds the hip in flight (module `unloaded_stance`).

use biped_sim::Workspace;
use biped_sim::balance::params::StepTiming;
use biped_sim::balance::{
    BalanceParams, BalanceSettings, External, GroundChoice, Walker, WalkerState, balanced_walker,
};

/// The stage-8 set (tuned without the bound and the step timing: what they change shows).
fn committed() -> BalanceParams {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/walk/balanced_stage8.json"
    );
    let text = std::fs::read_to_string(path).expect("fixtures/walk/balanced_stage8.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    serde_json::from_value(v["params"].clone()).expect("params")
}

fn walker(settings: BalanceSettings) -> Walker {
    let robot = biped_model::Robot::default_robot().expect("robot");
    balanced_walker(&robot, GroundChoice::RubberSole, 0.0, committed(), settings).expect("walker")
}

/// Walks `seconds` (a push of `push_n` N on the trunk over [1.5, 1.6) s); returns the
/// largest torque change between two steps, N·m, the clock rates seen and the strike times.
fn walk(w: &Walker, seconds: f64, push_n: f64) -> (f64, Vec<f64>, Vec<f64>) {
    walk_from(w, w.initial_state(0.2), seconds, push_n).0
}

type Walked = ((f64, Vec<f64>, Vec<f64>), WalkerState);

/// [`walk`] from the state `s` until the time `until`; also returns the last state.
fn walk_from(w: &Walker, mut s: WalkerState, until: f64, push_n: f64) -> Walked {
    let mut ws = Workspace::new(&w.plant);
    let mut prev: Option<[f64; 6]> = None;
    let mut worst: f64 = 0.0;
    let mut rates = Vec::new();
    let mut strikes = Vec::new();
    let steps = ((until - s.dyn_state.t) / w.plant.dt()).round() as usize;
    for _ in 0..steps {
        let t = s.dyn_state.t;
        let ext = External {
            push_n: if (1.5..1.6).contains(&t) {
                [push_n, 0.0]
            } else {
                [0.0, 0.0]
            },
            ..External::default()
        };
        let info = w.step(&mut ws, &mut s, &ext).expect("no divergence");
        if let Some(p) = prev {
            for (t, p) in info.alloc.tau.iter().zip(p) {
                worst = worst.max((t - p).abs());
            }
        }
        prev = Some(info.alloc.tau);
        rates.push(info.clock_rate);
        if info.strike.is_some() {
            strikes.push(t);
        }
    }
    ((worst, rates, strikes), s)
}

#[test]
fn the_torque_rate_band_holds_at_every_step_and_binds() {
    // 20 N·m per ms over the 0.1 ms step: at most 2 N·m between two steps (issue 22's bound),
    // to round-off (1e-9). Without the band the same walk steps by more (the band binds).
    let free = walker(BalanceSettings::default());
    let (unbounded, _, _) = walk(&free, 2.0, 0.0);
    assert!(unbounded > 2.5, "the walk must need the band: {unbounded}");
    let banded = walker(BalanceSettings {
        torque_rate_nm_per_ms: Some(20.0),
        ..BalanceSettings::default()
    });
    let (worst, _, strikes) = walk(&banded, 2.0, 0.0);
    assert!(worst <= 2.0 + 1e-9, "largest step {worst} N·m");
    assert!(strikes.len() >= 3, "it walks: strikes {strikes:?}");
}

#[test]
fn a_zero_step_timing_gain_is_the_walk_without_it() {
    // The clock rate 1 + 0·… = 1 exactly, so the walk is bit for bit the same.
    let plain = walker(BalanceSettings::default());
    let zero = walker(BalanceSettings {
        step_timing: Some(StepTiming {
            gain_per_m: 0.0,
            max_rate: 2.0,
            deadband_m: 0.0,
        }),
        ..BalanceSettings::default()
    });
    let a = walk(&plain, 1.5, 0.0);
    let b = walk(&zero, 1.5, 0.0);
    assert_eq!(a.0.to_bits(), b.0.to_bits());
    assert_eq!(a.2, b.2);
    assert!(b.1.iter().all(|&r| r == 1.0));
}

#[test]
fn a_push_speeds_the_clock_and_the_step_lands_sooner() {
    // From the same state at 1.4 s, a 300 N forward push for 0.1 s (30 N·s) at 1.5 s: with
    // the adaptation the clock runs faster than real time on some steps (never beyond
    // ρ_max = 2, never slower than 1), and the first heel strike after the push comes sooner
    // than with the clock at real time.
    let st = StepTiming {
        gain_per_m: 8.0,
        max_rate: 2.0,
        deadband_m: 0.1,
    };
    let adapted = walker(BalanceSettings {
        step_timing: Some(st),
        ..BalanceSettings::default()
    });
    let plain = walker(BalanceSettings::default());
    let (_, at) = walk_from(&plain, plain.initial_state(0.2), 1.4, 0.0);
    let ((_, rates, with), _) = walk_from(&adapted, at, 2.5, 300.0);
    let ((_, _, without), _) = walk_from(&plain, at, 2.5, 300.0);
    assert!(
        rates.iter().all(|&r| (1.0..=2.0).contains(&r)),
        "rates out of [1, 2]"
    );
    assert!(
        rates.iter().any(|&r| r > 1.05),
        "the push must speed the clock"
    );
    let first_after = |v: &[f64]| v.iter().copied().find(|&t| t > 1.5).expect("a strike");
    assert!(
        first_after(&with) < first_after(&without),
        "with {with:?}, without {without:?}"
    );
}

#[test]
fn pushes_spread_over_the_stride_add_a_scenario_per_moment_and_push() {
    // Tuning with n push moments judges each particle on 2 snapshots + n × |pushes| pushed
    // rollouts (TuneConfig::push_moments): 2 + 3 × 2 = 8 scenarios per particle per
    // iteration, against 2 + 2 with one moment; the spread changes what the swarm sees.
    let w = walker(BalanceSettings::default());
    let mut cfg = biped_sim::balance::TuneConfig::standard(3);
    cfg.particles = 3;
    cfg.iterations = 1;
    cfg.window_s = 0.5;
    cfg.start = committed();
    let one = biped_sim::balance::tune(&w, &cfg, |_, _| {}).expect("tune");
    cfg.push_moments = 3;
    let spread = biped_sim::balance::tune(&w, &cfg, |_, _| {}).expect("tune");
    assert_eq!(one.evaluations, 3 * (2 + 2));
    assert_eq!(spread.evaluations, 3 * (2 + 3 * 2));
    assert_ne!(one.cost.to_bits(), spread.cost.to_bits());
}

/// The unloaded-stance rule, in this binary (one test binary less to link).
#[path = "smooth/unloaded_stance.rs"]
mod unloaded_stance;
