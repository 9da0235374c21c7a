//! Regression (found by the sizing work): the mean stride does not close exactly, and moving
//! only the first spline node put the whole mismatch into one 1 % interval — knee q̈ spikes of
//! ≈ 160 rad/s² at every heel strike. With the drift spread over the cycle, the seam's
//! accelerations are no larger than anywhere else in the stride (3–97 %).

use biped_gait::ReferenceTrajectory;

#[test]
fn seam_accelerations_are_no_larger_than_mid_stride() {
    let r = ReferenceTrajectory::default_robot().expect("embedded reference");
    let t_s = r.stride_time_s();
    let max_qdd = |from: f64, to: f64, j: usize| {
        let mut m: f64 = 0.0;
        let n = 400;
        for k in 0..=n {
            let t = t_s * (from + (to - from) * k as f64 / n as f64);
            m = m.max(r.eval(t).2[j].abs());
        }
        m
    };
    // Right joints have their seam at t = 0 (the right heel strike).
    for j in 0..3 {
        let seam = max_qdd(-0.02, 0.02, j);
        let middle = max_qdd(0.03, 0.97, j);
        assert!(
            seam <= middle,
            "joint {j}: |q̈| at the seam {seam:.1} rad/s² exceeds the rest of the stride {middle:.1} rad/s²"
        );
    }
}
