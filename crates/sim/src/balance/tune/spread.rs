//! Local starts of a warm-started swarm (issue 26, "tuning twice as fast at equal quality").
//!
//! The swarm's own draw puts every particle but the warm start uniformly over the whole
//! parameter box, x_ij ~ U(lo_j, hi_j). A stage that refines a set which already walks spends
//! most of its first iterations on such particles, which fall within a second. With a spread
//! r ∈ (0, 1], particle i ≥ 1 starts at
//!
//!   x_ij = clip(x0_j + (2 u_ij − 1) · r · (hi_j − lo_j), lo_j, hi_j),  u_ij ~ U[0, 1),
//!
//! around the warm start x0 (particle 0 is x0 itself), the u drawn row by row from one
//! ChaCha8 stream seeded from the swarm's seed, so the starts depend on the seed alone (not on
//! the thread count). The swarm's velocities, bests and updates are unchanged (Clerc–Kennedy
//! constriction, zero initial velocities for the default preset): a local start narrows where
//! the search begins, not where it may go (the bounds are the same).

use biped_pso::{Bounds, uniform};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;

/// Mixed into the swarm's seed so the starts' stream differs from the swarm's own.
const STREAM: u64 = 0x5EED_57A2_75A1_0CA1;

/// `particles` start positions: `x0` first, then the local draws of the module header.
/// `r` must be in (0, 1] (checked by the caller's validation).
pub fn local_starts(
    x0: &[f64],
    bounds: &Bounds,
    r: f64,
    particles: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ STREAM);
    let (lo, hi) = (bounds.lo(), bounds.hi());
    let mut out = Vec::with_capacity(particles);
    out.push(x0.to_vec());
    for _ in 1..particles {
        let row = (0..x0.len())
            .map(|j| {
                let u = uniform(&mut rng);
                (x0[j] + (2.0 * u - 1.0) * r * bounds.range(j)).clamp(lo[j], hi[j])
            })
            .collect();
        out.push(row);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> Bounds {
        Bounds::new(vec![0.0, -1.0, 10.0], vec![1.0, 1.0, 20.0]).expect("valid bounds")
    }

    #[test]
    fn the_starts_lie_within_the_spread_and_the_bounds() {
        // |x_ij − x0_j| ≤ r (hi_j − lo_j) and lo_j ≤ x_ij ≤ hi_j, by construction (header).
        let b = bounds();
        let x0 = [0.95, 0.0, 12.0];
        let r = 0.1;
        let s = local_starts(&x0, &b, r, 50, 7);
        assert_eq!(s.len(), 50);
        assert_eq!(s[0], x0.to_vec());
        for row in &s[1..] {
            for j in 0..3 {
                assert!(row[j] >= b.lo()[j] && row[j] <= b.hi()[j], "{row:?}");
                assert!((row[j] - x0[j]).abs() <= r * b.range(j) + 1e-12, "{row:?}");
            }
        }
        // The first coordinate's upper side is clipped at 1.0 (0.95 + 0.1): some rows sit on
        // the bound, none beyond it.
        assert!(s[1..].iter().any(|row| row[0] == 1.0));
    }

    #[test]
    fn the_starts_depend_on_the_seed_alone_and_fill_the_spread() {
        let b = bounds();
        let x0 = [0.5, 0.0, 15.0];
        assert_eq!(
            local_starts(&x0, &b, 0.2, 20, 3),
            local_starts(&x0, &b, 0.2, 20, 3)
        );
        assert_ne!(
            local_starts(&x0, &b, 0.2, 20, 3),
            local_starts(&x0, &b, 0.2, 20, 4)
        );
        // Uniform on [x0 − r·range, x0 + r·range]: the mean of 2000 draws of the second
        // coordinate is within 4 standard errors of x0 (σ = r·range/√3 = 0.231, SE 0.0052).
        let s = local_starts(&x0, &b, 0.2, 2001, 11);
        let mean = s[1..].iter().map(|row| row[1]).sum::<f64>() / 2000.0;
        assert!(mean.abs() < 4.0 * 0.0052, "mean {mean}");
        let max = s[1..].iter().map(|row| row[1]).fold(f64::MIN, f64::max);
        assert!(max > 0.39 && max <= 0.4, "max {max}");
    }
}
