//! Same seed, same result: across explicit rayon pools of 1 and 2 threads, across runs, and
//! between the parallel `minimize` driver and a sequential ask–tell loop (the report's
//! online scheme). Compared bit for bit (`to_bits`), the whole history included.

use biped_pso::{Outcome, Swarm, TestFunction, Variant, minimize};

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
