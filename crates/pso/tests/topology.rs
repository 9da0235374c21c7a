//! Neighbourhood topologies (ring k, Von Neumann grid, SPSO-2011 adaptive random), the
//! attractor each particle follows, the restart rule, and their bad input.

use biped_pso::topology::{draw_random, grid, informants};
use biped_pso::{Bounds, Config, PsoError, Restart, Swarm, Topology, Variant};

fn sorted(mut v: Vec<usize>) -> Vec<usize> {
    v.sort_unstable();
    v
}

#[test]
fn ring_neighbours_alternate_sides() {
    // Kennedy & Mendes (2002) lbest ring: k = 2 → i ± 1; odd k adds the next on the + side.
    let n = Topology::Ring { k: 2 }.static_neighbours(6);
    assert_eq!(n[0], vec![1, 5]);
    assert_eq!(n[3], vec![4, 2]);
    let n = Topology::Ring { k: 3 }.static_neighbours(6);
    assert_eq!(n[0], vec![1, 5, 2]);
    assert_eq!(n[5], vec![0, 4, 1]);
    // k = m − 1: everyone else, each once.
    let n = Topology::Ring { k: 5 }.static_neighbours(6);
    for (i, ni) in n.iter().enumerate() {
        assert_eq!(
            sorted(ni.clone()),
            (0..6).filter(|&j| j != i).collect::<Vec<_>>()
        );
    }
}

#[test]
fn von_neumann_is_a_torus_grid() {
    // 40 particles → 5 × 8 (largest divisor ≤ √40 is 5). Particle 0 at (0, 0): north
    // (4, 0) = 32, south (1, 0) = 8, east 1, west 7. Particle 9 at (1, 1): 1, 17, 10, 8.
    assert_eq!(grid(40), (5, 8));
    let n = Topology::VonNeumann.static_neighbours(40);
    assert_eq!(n[0], vec![32, 8, 1, 7]);
    assert_eq!(n[9], vec![1, 17, 10, 8]);
    assert!(n.iter().all(|ni| ni.len() == 4));
    // 2 × 2: north = south and east = west, each listed once.
    assert_eq!(Topology::VonNeumann.static_neighbours(4)[0], vec![2, 1]);
    // A prime swarm is a 1 × m ring.
    assert_eq!(grid(7), (1, 7));
    assert_eq!(Topology::VonNeumann.static_neighbours(7)[0], vec![1, 6]);
}

#[test]
fn random_links_follow_spso2011() {
    // Informer i picks j = ⌊u·m⌋ and becomes j's neighbour: u = 0.9, 0.1, 0.5 with m = 3,
    // k = 1 → 0 informs 2, 1 informs 0, 2 informs 1.
    let mut t = Vec::new();
    let mut u = [0.9, 0.1, 0.5].into_iter();
    draw_random(3, 1, &mut t, &mut || u.next().unwrap_or(0.0));
    assert_eq!(t, vec![2, 0, 1]);
    assert_eq!(informants(3, 1, &t), vec![vec![1], vec![2], vec![0]]);
    // Self-links and repeats are dropped: 0 → 0, 1 → 2, 2 → 2; k = 2: 0 → 1 twice.
    let mut u = [0.0, 0.9, 0.9].into_iter();
    draw_random(3, 1, &mut t, &mut || u.next().unwrap_or(0.0));
    assert_eq!(informants(3, 1, &t), vec![vec![], vec![], vec![1]]);
    assert_eq!(informants(2, 2, &[1, 1, 0, 1]), vec![vec![1], vec![0]]);
}

fn swarm(topology: Topology, m: usize) -> Swarm {
    let cfg = Config {
        topology,
        ..Variant::Constriction
            .config()
            .with_particles(m)
            .with_seed(5)
    };
    Swarm::new(Bounds::uniform(2, -1.0, 1.0).expect("box"), cfg).expect("valid")
}

#[test]
fn each_particle_follows_its_neighbourhood_best() {
    // Costs 5, 4, 3, 2, 1, 0 on a ring:2 of 6: particle 0 sees {5, 1} → 5 (cost 0);
    // particle 2 sees {3, 1} → 3; particle 5 is its own best.
    let mut s = swarm(Topology::Ring { k: 2 }, 6);
    s.tell(&[5.0, 4.0, 3.0, 2.0, 1.0, 0.0]).expect("tell");
    let att: Vec<usize> = (0..6).map(|i| s.attractor(i).expect("particle")).collect();
    assert_eq!(att, vec![5, 2, 3, 4, 5, 5]);
    // Star: everyone follows the global best.
    let mut s = swarm(Topology::Star, 6);
    s.tell(&[5.0, 4.0, 3.0, 2.0, 1.0, 0.0]).expect("tell");
    assert!((0..6).all(|i| s.attractor(i) == Some(5)));
    assert_eq!(s.attractor(6), None);
}

#[test]
fn random_topology_is_redrawn_only_without_improvement() {
    let mut s = swarm(Topology::Random { k: 3 }, 20);
    let before = s.neighbours();
    assert!(before.iter().any(|n| !n.is_empty()));
    s.tell(&[1.0; 20]).expect("tell"); // improves on +∞: links kept
    assert_eq!(s.neighbours(), before);
    s.tell(&[2.0; 20]).expect("tell"); // no improvement: re-drawn
    let redrawn = s.neighbours();
    assert_ne!(redrawn, before);
    s.tell(&[0.5; 20]).expect("tell"); // improved: kept
    assert_eq!(s.neighbours(), redrawn);
    // The attractor is the best of the particle and its informants.
    let costs: Vec<f64> = (0..20).map(|i| (i * 7 % 20) as f64).collect();
    s.tell(&costs).expect("tell");
    let pb = s.personal_best_costs().to_vec();
    for (j, n) in s.neighbours().iter().enumerate() {
        let want = std::iter::once(j)
            .chain(n.iter().copied())
            .min_by(|&a, &b| pb[a].total_cmp(&pb[b]))
            .expect("non-empty");
        assert_eq!(
            pb[s.attractor(j).expect("particle")],
            pb[want],
            "particle {j}"
        );
    }
}

#[test]
fn restart_redraws_the_worst_half_after_stagnation() {
    let cfg = Config {
        restart: Some(Restart::after(3)),
        ..Variant::Constriction
            .config()
            .with_particles(10)
            .with_seed(2)
    };
    let bounds = Bounds::uniform(3, -1.0, 1.0).expect("box");
    let mut s = Swarm::new(bounds.clone(), cfg).expect("valid");
    // Particle 4 is the best (cost 0); particles 5..9 the worst (costs 1 + i).
    let costs: Vec<f64> = (0..10)
        .map(|i| if i == 4 { 0.0 } else { 1.0 + i as f64 })
        .collect();
    s.tell(&costs).expect("tell"); // improved (from +∞)
    for k in 0..2 {
        s.tell(&costs).expect("tell");
        assert_eq!(s.restarts(), 0, "stagnant iteration {}", k + 1);
    }
    s.tell(&costs).expect("tell"); // 3rd stagnant iteration: restart
    assert_eq!(s.restarts(), 1);
    let pb = s.personal_best_costs();
    // ⌈0.5·10⌉ = 5 worst personal bests (particles 5..9) forgotten, the rest kept.
    for (i, &c) in pb.iter().enumerate() {
        assert_eq!(c.is_infinite(), i >= 5, "particle {i}: {c}");
    }
    assert_eq!(s.best_cost(), 0.0);
    assert!(s.ask().iter().all(|x| bounds.contains(x)));
}

#[test]
fn bad_topologies_and_restarts_are_typed_errors() {
    let b = Bounds::uniform(2, -1.0, 1.0).expect("box");
    let cfg = |t: Topology| Config {
        topology: t,
        ..Variant::Constriction.config().with_particles(10)
    };
    for t in [
        Topology::Ring { k: 10 },
        Topology::Ring { k: 0 },
        Topology::Random { k: 0 },
    ] {
        let e = Swarm::new(b.clone(), cfg(t)).expect_err("rejected");
        assert!(
            matches!(e, PsoError::TopologySize { particles: 10, .. }),
            "{e}"
        );
    }
    let e = Swarm::new(b.clone(), cfg(Topology::Ring { k: 10 })).expect_err("k = m");
    assert!(e.to_string().contains("ring:10") && e.to_string().contains("1 <= k < number"));
    // k = m − 1, the largest ring, is accepted.
    if let Err(e) = Swarm::new(b.clone(), cfg(Topology::Ring { k: 9 })) {
        panic!("ring:9 of 10 particles refused: {e}");
    }
    for (text, want) in [
        ("star", Topology::Star),
        ("ring", Topology::Ring { k: 2 }),
        ("ring:5", Topology::Ring { k: 5 }),
        ("von-neumann", Topology::VonNeumann),
        ("random", Topology::Random { k: 3 }),
    ] {
        assert_eq!(text.parse::<Topology>(), Ok(want));
        assert_eq!(want.name().parse::<Topology>(), Ok(want));
    }
    for bad in ["ring:x", "mesh", "star:3", "ring:-1"] {
        assert!(
            matches!(bad.parse::<Topology>(), Err(PsoError::UnknownName { .. })),
            "{bad}"
        );
    }
    for r in [
        Restart {
            after: 0,
            fraction: 0.5,
        },
        Restart {
            after: 5,
            fraction: 0.0,
        },
        Restart {
            after: 5,
            fraction: f64::NAN,
        },
        Restart {
            after: 5,
            fraction: 1.5,
        },
    ] {
        let c = Config {
            restart: Some(r),
            ..Variant::Constriction.config()
        };
        assert!(
            matches!(c.validate(), Err(PsoError::InvalidParameter { .. })),
            "{r:?}"
        );
    }
}
