//! Same seed, same result: across explicit rayon pools of 1 and 2 threads, across runs, and
//! between the parallel `minimize` driver and a sequential ask–tell loop (the report's
//! online scheme). Compared bit for bit (`to_bits`), the whole history included.

use biped_pso::{
    Boundary, Config, Inertia, Outcome, Restart, Swarm, TestFunction, Topology, Variant,
    VelocityHandler, minimize,
};

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

fn bits(o: &Outcome) -> Vec<u64> {
    let mut b: Vec<u64> = o.best_x.iter().map(|x| x.to_bits()).collect();
    b.push(o.best_cost.to_bits());
    for r in &o.history.records {
        b.push(r.best_cost.to_bits());
        b.push(r.mean_cost.to_bits());
        b.extend(r.positions.iter().flatten().map(|x| x.to_bits()));
    }
    b
}

fn run(v: Variant, seed: u64) -> Outcome {
    let f = TestFunction::Rastrigin;
    let mut cfg = v
        .config()
        .with_particles(30)
        .with_max_iters(60)
        .with_seed(seed);
    cfg.record_positions = true;
    minimize(|x| f.eval(x), f.bounds(6).expect("6-D"), cfg).expect("run")
}

#[test]
fn identical_with_one_and_two_threads() {
    for v in Variant::ALL {
        let one = pool(1).install(|| run(v, 11));
        let two = pool(2).install(|| run(v, 11));
        assert_eq!(bits(&one), bits(&two), "{v}");
        assert_eq!(one.evaluations, 30 * 60);
    }
}

#[test]
fn identical_across_runs_and_different_across_seeds() {
    let a = pool(2).install(|| run(Variant::Spso2011, 3));
    let b = pool(2).install(|| run(Variant::Spso2011, 3));
    let c = pool(2).install(|| run(Variant::Spso2011, 4));
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&c));
}

#[test]
fn sequential_ask_tell_equals_parallel_driver() {
    // The online scheme: particles evaluated one after another, in order.
    let f = TestFunction::Rastrigin;
    let mut cfg = Variant::Constriction
        .config()
        .with_particles(30)
        .with_max_iters(60)
        .with_seed(11);
    cfg.record_positions = true;
    let mut s = Swarm::new(f.bounds(6).expect("6-D"), cfg).expect("valid");
    loop {
        let costs: Vec<f64> = s.ask().iter().map(|x| f.eval(x)).collect();
        if s.tell(&costs).expect("tell").is_some() {
            break;
        }
    }
    let par = pool(2).install(|| run(Variant::Constriction, 11));
    assert_eq!(s.best_position(), par.best_x.as_slice());
    assert_eq!(s.history(), &par.history);
}

fn run_cfg(cfg: &Config) -> Outcome {
    let f = TestFunction::Rastrigin;
    let mut cfg = cfg
        .clone()
        .with_particles(30)
        .with_max_iters(60)
        .with_seed(11);
    cfg.record_positions = true;
    minimize(|x| f.eval(x), f.bounds(6).expect("6-D"), cfg).expect("run")
}

#[test]
fn every_rule_is_identical_with_one_and_two_threads() {
    // Each boundary rule (random draws inside `tell`), topology (random links), velocity
    // rule, the linear inertia and the restart rule: bit-identical on 1 and 2 threads.
    let base = Variant::Pyswarms.config();
    let mut cfgs: Vec<Config> = Boundary::ALL
        .into_iter()
        .map(|b| Config {
            boundary: b,
            ..base.clone()
        })
        .collect();
    for t in [
        Topology::Ring { k: 2 },
        Topology::VonNeumann,
        Topology::Random { k: 3 },
    ] {
        cfgs.push(Config {
            topology: t,
            ..base.clone()
        });
    }
    for h in [
        VelocityHandler::Zero,
        VelocityHandler::Invert { z: 0.5 },
        VelocityHandler::Adjust,
    ] {
        cfgs.push(Config {
            boundary: Boundary::Clip,
            velocity_handler: Some(h),
            ..base.clone()
        });
    }
    cfgs.push(Config {
        inertia: Inertia::Linear {
            start: 0.9,
            end: 0.4,
        },
        restart: Some(Restart::after(5)),
        topology: Topology::Random { k: 3 },
        boundary: Boundary::Random,
        ..base.clone()
    });
    for cfg in &cfgs {
        let one = pool(1).install(|| run_cfg(cfg));
        let two = pool(2).install(|| run_cfg(cfg));
        assert_eq!(bits(&one), bits(&two), "{cfg:?}");
        assert_eq!(one.restarts, two.restarts);
    }
    // The last one really restarted and really hit the bounds.
    let last = run_cfg(&cfgs[cfgs.len() - 1]);
    assert!(last.restarts > 0 && last.boundary_hits > 0);
}
