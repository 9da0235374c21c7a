//! Cross-module checks of the walking simulation: the online schedule (order, 20 steps per
//! particle, bests updated after the whole swarm), determinism (same seed → same walk; the
//! snapshot scheme identical on 1 and 2 threads), divergence handling, and the supported
//! mode's tracking of a slow reference.

use biped_pso::{Bounds, Swarm};
use biped_sim::{
    Derivative, Gains, Mode, NoObserver, Observer, Plant, PlantConfig, Rollout, Scheme, SimState,
    Slot, StepInfo, Target, WalkConfig, Workspace, rollout, walk,
};

/// Logs the slot and gains of every live step.
#[derive(Default)]
struct SlotLog {
    slots: Vec<Slot>,
    gains: Vec<[f64; 12]>,
    times: Vec<f64>,
}

impl Observer for SlotLog {
    fn on_step(&mut self, s: &SimState, _: &StepInfo, _: &Workspace, g: &Gains, slot: Slot) {
        self.slots.push(slot);
        self.gains.push(g.to_array());
        self.times.push(s.dyn_state.t);
    }
}

fn small_config(seconds: f64) -> WalkConfig {
    WalkConfig {
        particles: 8,
        iterations: 4,
        ..WalkConfig::report(seconds, 11)
    }
}

#[test]
fn online_scheme_applies_particles_in_order_for_exactly_20_steps() {
    let plant = Plant::default_robot(Mode::Supported).expect("plant");
    // 8 particles × 4 iterations × 2 ms = 64 ms of swarm, then the global best.
    let cfg = small_config(0.08);
    let mut log = SlotLog::default();
    let out = walk(&plant, &cfg, &mut log).expect("walk");
    assert_eq!(out.steps, 800);
    assert_eq!(out.iterations.len(), 4);
    // The report's schedule: iteration k, particle i drives steps 20·(8k + i) … + 19.
    for (n, slot) in log.slots.iter().enumerate() {
        let block = n / 20;
        let expected = if block < 32 {
            Slot::Particle {
                iteration: block / 8,
                particle: block % 8,
            }
        } else {
            Slot::Fixed
        };
        assert_eq!(*slot, expected, "step {n}");
    }
    // Bests updated only after all particles: replaying the logged costs into an
    // independent swarm with the same seed gives exactly the gains the walk applied in
    // each iteration (so nothing moved mid-iteration).
    let mut swarm = Swarm::new(
        Bounds::uniform(12, 0.0, 120.0).expect("bounds"),
        cfg.swarm_config(),
    )
    .expect("swarm");
    for (k, it) in out.iterations.iter().enumerate() {
        let asked = swarm.ask().as_flat().to_vec();
        assert_eq!(asked, it.positions, "iteration {k} positions");
        for i in 0..8 {
            let applied = &log.gains[20 * (8 * k + i)..20 * (8 * k + i + 1)];
            for g in applied {
                assert_eq!(
                    &g[..],
                    &asked[12 * i..12 * (i + 1)],
                    "iteration {k} particle {i}"
                );
            }
        }
        swarm.tell(&it.costs).expect("tell");
        assert_eq!(swarm.best_position(), &it.best_x[..]);
    }
    // After the budget the global best drives the robot.
    assert_eq!(&log.gains[log.gains.len() - 1][..], swarm.best_position());
    // Time advanced by exactly one step each step.
    for w in log.times.windows(2) {
        approx::assert_relative_eq!(w[1] - w[0], 1e-4, epsilon = 1e-12);
    }
}

#[test]
fn same_seed_same_walk_and_snapshot_identical_on_1_and_2_threads() {
    let plant = Plant::default_robot(Mode::Report).expect("plant");
    let cfg = small_config(0.1);
    let a = walk(&plant, &cfg, &mut NoObserver).expect("walk a");
    let b = walk(&plant, &cfg, &mut NoObserver).expect("walk b");
    assert_eq!(a.final_state, b.final_state);
    assert_eq!(a.final_gains, b.final_gains);
    let other = walk(
        &plant,
        &WalkConfig {
            seed: 12,
            ..cfg.clone()
        },
        &mut NoObserver,
    )
    .expect("c");
    assert_ne!(
        a.final_gains, other.final_gains,
        "another seed gives another swarm"
    );

    let snap = WalkConfig {
        scheme: Scheme::Snapshot,
        window_s: 0.005,
        advance_s: 0.02,
        ..cfg
    };
    let run_on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| walk(&plant, &snap, &mut NoObserver).expect("snapshot walk"))
    };
    let one = run_on(1);
    let two = run_on(2);
    assert_eq!(one.final_state, two.final_state);
    assert_eq!(one.final_gains, two.final_gains);
    assert_eq!(one.iterations, two.iterations);
    assert_eq!(one.iterations.len(), 4);
}

#[test]
fn a_diverging_particle_is_caught_scored_worst_and_the_walk_goes_on() {
    // No torque limit and K_D = 120 with the finite-difference derivative: the ankle loop
    // (foot ≈ 0.0061 kg·m² about the ankle) has h·K_D/I ≈ 1.97 > 1, past the limit
    // dt < I/K_D (contact-control-pso.md §2), so it diverges within the window.
    let mut pc = PlantConfig::report(Mode::Supported);
    pc.pd.torque_limit_nm = [1e9; 6];
    let plant = Plant::with_config(pc).expect("plant");
    let bad = Gains::uniform(120.0, 120.0);
    let mut ws = Workspace::new(&plant);
    let s0 = plant.initial_state(0.0);
    assert_eq!(rollout(&plant, &mut ws, &s0, &bad, 200), Rollout::Diverged);
    assert!(Rollout::Diverged.cost().is_infinite());
    // The same in the online scheme: particle 0 warm-started at the diverging gains.
    let cfg = WalkConfig {
        particles: 4,
        iterations: 2,
        window_s: 0.02,
        warm_start: vec![bad],
        ..WalkConfig::report(0.16, 3)
    };
    let mut log = SlotLog::default();
    let out = walk(&plant, &cfg, &mut log).expect("walk");
    assert!(out.iterations[0].costs[0].is_infinite(), "scored worst");
    assert!(out.diverged_particles >= 1);
    assert!(!out.divergence_notes.is_empty());
    // The next particle starts from the last good state (the diverged window's start) at
    // the scheduled time 0.02 s.
    let first_of_p1 = log
        .slots
        .iter()
        .position(|s| {
            *s == Slot::Particle {
                iteration: 0,
                particle: 1,
            }
        })
        .expect("particle 1 ran");
    approx::assert_relative_eq!(log.times[first_of_p1], 0.0201, epsilon = 1e-9);
    assert!(out.final_state.dyn_state.q.iter().all(|v| v.is_finite()));
    approx::assert_relative_eq!(out.final_state.dyn_state.t, 0.16, epsilon = 1e-9);
    eprintln!(
        "diverged particles: {}, notes: {:?}",
        out.diverged_particles, out.divergence_notes
    );
}

#[test]
fn supported_mode_tracks_a_slow_reference_closely() {
    // The reference played 4× slower (stride ≈ 4.9 s), measured derivative, fixed stiff
    // gains K_P = 1000, K_D = 10 on every joint (outside the swarm's box: the error of a
    // slow reference is set by gravity, ≈ 8 N·m at the hip / K_P). Bound from a run:
    // RMS ≤ 0.5° on every joint (measured 0.02–0.43°, right hip the largest); a fall or a divergence
    // would fail it too.
    let mut pc = PlantConfig::report(Mode::Supported);
    pc.pd.derivative = Derivative::Measured;
    let base = Plant::with_config(pc).expect("plant");
    let target: Target = base.target.clone().slowed(4.0).expect("slow");
    let plant = Plant::new(base.model.clone(), base.contact, target, pc).expect("slow plant");
    let cfg = WalkConfig {
        fixed_gains: Some(Gains::uniform(1000.0, 10.0)),
        ..WalkConfig::report(2.0, 0)
    };
    let out = walk(&plant, &cfg, &mut NoObserver).expect("walk");
    assert!(out.fall.is_none() && !out.aborted);
    let rms = out.stats.rms_error_rad();
    eprintln!("slow supported RMS deg: {:?}", rms.map(f64::to_degrees));
    for (j, r) in rms.iter().enumerate() {
        assert!(
            r.to_degrees() <= 0.5,
            "joint {j}: RMS {} deg",
            r.to_degrees()
        );
    }
}

#[test]
fn no_nan_reaches_the_recorded_series_even_through_a_fall() {
    // Report mode falls at ≈ 0.85 s (trunk pitch past 60°); the series up to the fall, the
    // CoP of unloaded feet (0, as OpenSim) and every column must be finite.
    let plant = Plant::default_robot(Mode::Report).expect("plant");
    let cfg = WalkConfig {
        particles: 10,
        ..WalkConfig::report(2.0, 5)
    };
    let mut rec = biped_sim::Recorder::new(&plant.target, 7);
    let out = walk(&plant, &cfg, &mut rec).expect("walk");
    let (t_fall, _) = out
        .fall
        .expect("the free trunk falls (a finding, docs/walking.md)");
    assert!(t_fall < 2.0);
    let table = rec.to_table("test").expect("table");
    assert_eq!(table.len(), rec.len());
    assert!(table.columns.len() == 65 && !rec.is_empty());
    for c in &table.columns {
        assert!(
            c.values.iter().all(|v| v.is_finite()),
            "column {} has a non-finite value",
            c.name
        );
    }
    let csv = biped_gait::csv_string(&table);
    assert!(!csv.to_ascii_lowercase().contains("nan"));
}
