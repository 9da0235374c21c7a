//! Convergence of the standard presets on benchmark functions with known optima
//! (optima: `biped_pso::functions`, published values), and pyswarms' own acceptance test.
//!
//! Budgets and tolerances were set from runs over 20 seeds (docs/pso.md, "Convergence"):
//! each assertion holds for every seed it names, with at least an order of magnitude of
//! margin unless stated otherwise.

use approx::assert_abs_diff_eq;
use biped_pso::{
    Boundary, Config, Inertia, Outcome, TestFunction, UpdateForm, Variant, VelocityInit, minimize,
};

fn solve(v: Variant, f: TestFunction, dim: usize, m: usize, n: usize, seed: u64) -> Outcome {
    let cfg = v
        .config()
        .with_particles(m)
        .with_max_iters(n)
        .with_seed(seed);
    minimize(|x| f.eval(x), f.bounds(dim).expect("valid dim"), cfg).expect("valid run")
}

const STANDARD: [Variant; 2] = [Variant::Constriction, Variant::Spso2011];

#[test]
fn sphere_10d() {
    // 20-seed runs: worst 2.8e-14 (constriction), 5.8e-23 (SPSO-2011) with m = 40, n = 300.
    for v in STANDARD {
        for seed in 0..5 {
            let out = solve(v, TestFunction::Sphere, 10, 40, 300, seed);
            assert!(out.best_cost < 1e-10, "{v} seed {seed}: {}", out.best_cost);
            for &x in &out.best_x {
                assert_abs_diff_eq!(x, 0.0, epsilon = 1e-5);
            }
        }
    }
}

#[test]
fn rosenbrock_2d() {
    // 20-seed runs: worst 1.9e-9 (constriction), 1.7e-16 (SPSO-2011) with m = 40, n = 300.
    for v in STANDARD {
        for seed in 0..5 {
            let out = solve(v, TestFunction::Rosenbrock, 2, 40, 300, seed);
            assert!(out.best_cost < 1e-7, "{v} seed {seed}: {}", out.best_cost);
            for &x in &out.best_x {
                assert_abs_diff_eq!(x, 1.0, epsilon = 1e-3);
            }
        }
    }
}

#[test]
fn rosenbrock_10d_most_seeds() {
    // A global-best swarm may settle in Rosenbrock's second, non-global minimum (f ≈ 3.99
    // near x₁ = −1 for d ≥ 4; Shang & Qiu 2006, doi:10.1162/evco.2006.14.1.119), so the
    // claim is over seeds: with m = 100, n = 3000, 16 of 20 seeds ended below 0.05 for both
    // presets (constriction: best 7.5e-5; SPSO-2011: best 1.3e-6). Here 10 seeds.
    for v in STANDARD {
        let costs: Vec<f64> = (0..10)
            .map(|s| solve(v, TestFunction::Rosenbrock, 10, 100, 3000, s).best_cost)
            .collect();
        let good = costs.iter().filter(|&&c| c < 0.05).count();
        let best = costs.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(good >= 6, "{v}: only {good}/10 below 0.05: {costs:?}");
        assert!(best < 1e-3, "{v}: best {best}");
    }
}

#[test]
fn ackley_10d() {
    // 20-seed runs with m = 100, n = 300: worst 1.6e-7 (constriction), 1.3e-12 (SPSO-2011).
    // With 40 particles SPSO-2011 got trapped in 3/20 seeds (f ≈ 1.2–2.0), hence m = 100.
    for v in STANDARD {
        for seed in 0..5 {
            let out = solve(v, TestFunction::Ackley, 10, 100, 300, seed);
            assert!(out.best_cost < 1e-5, "{v} seed {seed}: {}", out.best_cost);
        }
    }
}

#[test]
fn himmelblau_reaches_one_of_its_four_minima() {
    // 20-seed runs with m = 40, n = 100: worst 2.0e-9 (constriction), 6.3e-10 (SPSO-2011).
    let opt = TestFunction::Himmelblau.optimum(2).expect("2-D");
    for v in STANDARD {
        for seed in 0..5 {
            let out = solve(v, TestFunction::Himmelblau, 2, 40, 100, seed);
            assert!(out.best_cost < 1e-7, "{v} seed {seed}: {}", out.best_cost);
            let near = opt.minimizers.iter().any(|m| {
                (m[0] - out.best_x[0]).abs() < 1e-3 && (m[1] - out.best_x[1]).abs() < 1e-3
            });
            assert!(
                near,
                "{v} seed {seed}: {:?} is at none of the minima",
                out.best_x
            );
        }
    }
}

#[test]
fn rastrigin_10d_level_over_20_seeds() {
    // Rastrigin's local minima sit near integer points, f ≈ 0.995·k. Measured with m = 100,
    // n = 1000 over seeds 0..20: constriction median 3.5, worst 9.9, 19/20 ≤ 8.0;
    // SPSO-2011 median 5.0, worst 8.0. Stated level: 95 % of seeds reach f ≤ 9.0.
    for v in STANDARD {
        let costs: Vec<f64> = (0..20)
            .map(|s| solve(v, TestFunction::Rastrigin, 10, 100, 1000, s).best_cost)
            .collect();
        let reached = costs.iter().filter(|&&c| c <= 9.0).count();
        assert!(reached >= 19, "{v}: {reached}/20 reached 9.0: {costs:?}");
    }
}

#[test]
fn styblinski_tang_5d() {
    // Published minimum −39.16617·d at xᵢ = −2.903534. The second-best basin (one
    // coordinate at +2.7468) is 14.13 higher; with m = 100, n = 300 SPSO-2011 avoided it in
    // 20/20 seeds, constriction in 18/20 (m = 40: 18/20 and 14/20).
    let f = TestFunction::StyblinskiTang;
    let opt = f.optimum(5).expect("any dim");
    for seed in 0..5 {
        let out = solve(Variant::Spso2011, f, 5, 100, 300, seed);
        assert_abs_diff_eq!(out.best_cost, opt.cost, epsilon = 1e-4);
        for &x in &out.best_x {
            assert_abs_diff_eq!(x, -2.903534, epsilon = 1e-4);
        }
    }
}

#[test]
fn pyswarms_acceptance_rosenbrock() {
    // pyswarms tests/optimizers/abc_test_optimizer.py::test_obj_with_kwargs: GlobalBestPSO,
    // 100 particles, 2-D, bounds ±10, options {c1: 0.3, c2: 0.7, w: 0.9}, 1000 iterations,
    // rosenbrock(a = 1, b = 100); asserts np.isclose(cost, 0) (atol 1e-8) and
    // np.isclose(pos, 1, rtol = 1e-3). pyswarms draws v0 in [0, 1); ours ±0.05·range = ±1.
    let f = TestFunction::Rosenbrock;
    let cfg = Config {
        particles: 100,
        inertia: Inertia::Constant(0.9),
        c1: 0.3,
        c2: 0.7,
        update: UpdateForm::Standard,
        boundary: Boundary::Clip,
        velocity_handler: None,
        topology: biped_pso::Topology::Star,
        restart: None,
        velocity_limit: None,
        velocity_init: VelocityInit::Uniform(0.05),
        seed: 0,
        max_iters: 1000,
        target_cost: None,
        stall: None,
        record_positions: false,
    };
    let bounds = biped_pso::Bounds::uniform(2, -10.0, 10.0).expect("valid");
    for seed in 0..5 {
        let out =
            minimize(|x| f.eval(x), bounds.clone(), cfg.clone().with_seed(seed)).expect("run");
        assert!(out.best_cost <= 1e-8, "seed {seed}: cost {}", out.best_cost);
        for &x in &out.best_x {
            assert_abs_diff_eq!(x, 1.0, epsilon = 1e-8 + 1e-3);
        }
    }
}
