//! The report's PSO (Table 4.1: w = 1, c1 = c2 = 2, positions clipped, eq. 4.3 as printed,
//! no velocity limit) does not converge — report errata 6 and 8.
//!
//! Two independent checks: (1) on a 12-D sphere it stalls far from the optimum with most
//! coordinates pinned at the bounds, where constriction converges; (2) the one-particle
//! recurrence with a fixed attractor, whose linear stability is known in closed form,
//! diverges for the report's constants and for the printed update form.

use biped_pso::{Bounds, Config, Swarm, TestFunction, UpdateForm, Variant, VelocityInit, minimize};

#[test]
fn report_preset_stalls_on_12d_sphere_where_constriction_converges() {
    // Measured: report preset best 17.8–21.2 (seeds 0–2), reached by iteration 3 and never
    // improved, 76–81 % of coordinates at a bound at the end; constriction (m = 100) < 2e-24.
    let f = TestFunction::Sphere;
    let bounds = f.bounds(12).expect("12-D");
    for seed in 0..3 {
        let cfg = Variant::Report.config().with_seed(seed).with_max_iters(300);
        let mut swarm = Swarm::new(bounds.clone(), cfg).expect("valid");
        let out = biped_pso::run(&mut swarm, |x| f.eval(x)).expect("run");
        assert!(
            out.best_cost > 1.0,
            "seed {seed}: report preset reached {}",
            out.best_cost
        );
        // Stall: no improvement over the last 250 iterations.
        let h = out.history.best_costs();
        assert_eq!(
            h[49], h[299],
            "seed {seed}: still improving after iteration 50"
        );
        // Pinned: the box clip holds most coordinates on a face.
        let pinned = swarm
            .ask()
            .as_flat()
            .iter()
            .filter(|x| x.abs() == 5.12)
            .count();
        assert!(
            pinned * 2 > 12 * 100,
            "seed {seed}: only {pinned}/1200 at a bound"
        );

        let cfg = Variant::Constriction
            .config()
            .with_particles(100)
            .with_seed(seed)
            .with_max_iters(300);
        let out = minimize(|x| f.eval(x), bounds.clone(), cfg).expect("run");
        assert!(
            out.best_cost < 1e-12,
            "seed {seed}: constriction {}",
            out.best_cost
        );
    }
}

#[test]
fn velocity_limit_alone_does_not_fix_the_report_constants() {
    // Kennedy–Eberhart (w = 1, c = 2, |v| ≤ 0.2·range): no stall at the bounds, but after
    // 300 iterations still far above constriction (measured 0.76–1.24 at 500 iterations).
    let f = TestFunction::Sphere;
    let cfg = Variant::KennedyEberhart
        .config()
        .with_particles(100)
        .with_seed(0)
        .with_max_iters(300);
    let out = minimize(|x| f.eval(x), f.bounds(12).expect("12-D"), cfg).expect("run");
    assert!(
        out.best_cost > 1e-3 && out.best_cost < 20.0,
        "{}",
        out.best_cost
    );
}

/// Runs one particle whose personal and global best stay at the origin (the first cost is
/// 0, every later one NaN, so no later position is ever accepted) and returns max |x|.
fn fixed_attractor(cfg: Config, steps: usize) -> (f64, usize) {
    let bounds = Bounds::uniform(12, -1e200, 1e200).expect("valid");
    let cfg = Config {
        particles: 1,
        max_iters: steps + 1,
        // v0 ~ U(−2e-200·range, …) = U(−4, 4) per coordinate.
        velocity_init: VelocityInit::Uniform(2e-200),
        ..cfg
    };
    let mut s = Swarm::with_warm_start(bounds, cfg, &[vec![0.0; 12]]).expect("valid");
    s.tell(&[0.0]).expect("first");
    for _ in 0..steps {
        s.tell(&[f64::NAN]).expect("step");
    }
    let amp = s.ask().as_flat().iter().fold(0.0f64, |a, x| a.max(x.abs()));
    (amp, s.nonfinite_costs())
}

#[test]
fn fixed_attractor_stability_matches_closed_form() {
    // With p = g = 0 the recurrence is linear: standard form x' = x + v', v' = w v − φ x;
    // printed form x' = x + v, v' = w v − φ x, with φ = c1 r1 + c2 r2 (mean (c1 + c2)/2).
    // Standard: order-1 stable iff |w| < 1 and 0 < φ̄ < 2(1 + w) (Trelea 2003,
    // doi:10.1016/S0020-0190(02)00447-7); w = 1 sits on the edge and is mean-square unstable
    // (Poli 2009, doi:10.1109/TEVC.2008.2011744). Printed: det [[1, 1], [−φ, w]] = w + φ, so
    // |λ|² = w + φ̄ > 1 for every usual parameter set, constriction included.
    let report = Variant::Report.config();
    let report_std = Config {
        update: UpdateForm::Standard,
        ..report.clone()
    };
    let constriction = Variant::Constriction.config();
    let constriction_printed = Config {
        update: UpdateForm::Printed,
        ..constriction.clone()
    };
    // Measured max |x| after 200 steps from |v0| ≤ 4 (seeds 0–2): report 1e48–4e49;
    // w = 1, c = 2 standard 2e9–5e10; constriction printed 1e36–1e37; constriction
    // standard 7e-7–2e-6 (|λ| → √0.7298 per step in the deterministic limit).
    let (a, bad) = fixed_attractor(report, 200);
    assert_eq!(bad, 200, "every NaN counted");
    assert!(a > 1e30, "report (printed): |x| = {a:e}");
    let (a, _) = fixed_attractor(report_std, 200);
    assert!(a > 1e6, "w = 1, c = 2 standard: |x| = {a:e}");
    let (a, _) = fixed_attractor(constriction_printed, 200);
    assert!(a > 1e30, "constriction, printed form: |x| = {a:e}");
    let (a, _) = fixed_attractor(constriction, 200);
    assert!(a < 1e-4, "constriction, standard form: |x| = {a:e}");
}
