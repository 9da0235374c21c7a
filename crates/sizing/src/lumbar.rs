//! Lumbar correction of the base residuals, and the lumbar moment.
//!
//! The 9-DOF model (report eq. 3.1) has one rigid trunk; OpenSim's model bends at the lumbar
//! joint (λ = `lumbar_extension`, which swings by ≈ 12° in this walk). The joint torques of
//! the legs do not depend on the trunk at all (each is a moment balance of the bodies below
//! that joint), but the base residuals do. With the measured λ(t) they are corrected exactly:
//! the generalised forces of the trunk coordinates are sums over bodies
//! `Q_x,y = Σ m_j (a_j − g)`, `Q_UB = Σ [I_j θ̈_j + (x_j − H) × m_j (a_j − g)]` (about the
//! hip centre H; report eq. 3.26 written body by body), so the rigid trunk's term is
//! replaced by the pelvis's and the torso's:
//! `a = Ḧ + θ̈ ẑ×r − θ̇² r` for each rigid offset r. The torso's own generalised force is
//! OpenSim's `lumbar_extension_moment`: `I_t θ̈_t + (x_t − B) × m_t (a_t − g)` about the back
//! joint B (no external load acts on the torso).

use biped_dyn::NQ;

use crate::human::HumanModel;

fn rot(a: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// Acceleration of a point at world offset `r` on a body turning at (ω, α), relative to its
/// reference point: `α ẑ×r − ω² r`.
fn rel_acc(r: [f64; 2], w: f64, a: f64) -> [f64; 2] {
    [-a * r[1] - w * w * r[0], a * r[0] - w * w * r[1]]
}

/// (force x, force y, moment about the hip) of one body: `m(a − g)` and `Iθ̈ + r × m(a − g)`.
fn wrench(m: f64, i: f64, r: [f64; 2], acc: [f64; 2], theta_dd: f64, g: f64) -> [f64; 3] {
    let f = [m * acc[0], m * (acc[1] + g)];
    [f[0], f[1], i * theta_dd + r[0] * f[1] - r[1] * f[0]]
}

/// Corrects `forces[0..3]` (residuals of the rigid-trunk model) for the lumbar motion
/// (λ, λ̇, λ̈) and returns the lumbar moment. `q`, `qd`, `qdd` are our coordinates.
pub fn lumbar_correction(
    human: &HumanModel,
    q: &[f64; NQ],
    qd: &[f64; NQ],
    qdd: &[f64; NQ],
    lumbar: [f64; 3],
    forces: &mut [f64; NQ],
) -> f64 {
    let p = &human.trunk_parts;
    let seg = &human.robot.segments.trunk;
    let g = human.robot.gravity_mps2;
    let (phi, w, a) = (q[2], qd[2], qdd[2]);
    let hdd = [qdd[0], qdd[1]];
    let add = |x: [f64; 2], y: [f64; 2]| [x[0] + y[0], x[1] + y[1]];
    // Rigid trunk as the model has it.
    let r_t = rot(phi, seg.com_m);
    let rigid = wrench(
        seg.mass_kg,
        seg.inertia_kgm2,
        r_t,
        add(hdd, rel_acc(r_t, w, a)),
        a,
        g,
    );
    // Pelvis.
    let r_p = rot(phi, p.pelvis_com_m);
    let pel = wrench(
        p.pelvis_mass_kg,
        p.pelvis_inertia_kgm2,
        r_p,
        add(hdd, rel_acc(r_p, w, a)),
        a,
        g,
    );
    // Torso at the measured lumbar angle.
    let (lam, lw, la) = (lumbar[0], lumbar[1], lumbar[2]);
    let r_b = rot(phi, p.back_m);
    let r_c = rot(phi + lam, p.torso_com_m);
    let acc_b = add(hdd, rel_acc(r_b, w, a));
    let acc_t = add(acc_b, rel_acc(r_c, w + lw, a + la));
    let r_tor = add(r_b, r_c);
    let tor = wrench(
        p.torso_mass_kg,
        p.torso_inertia_kgm2,
        r_tor,
        acc_t,
        a + la,
        g,
    );
    for k in 0..3 {
        forces[k] += pel[k] + tor[k] - rigid[k];
    }
    // Lumbar moment about the back joint: the torso's own balance.
    let f = [tor[0], tor[1]];
    p.torso_inertia_kgm2 * (a + la) + r_c[0] * f[1] - r_c[1] * f[0]
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn no_correction_at_the_merge_angle_when_lumbar_is_still() {
        // With λ ≡ λ₀ (the merge angle) pelvis + torso move as the rigid trunk: Δ = 0
        // (parallel-axis theorem, closed form).
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/subject01/planar/subject01.osim"
        );
        let Ok(m) = crate::OsimModel::from_file(std::path::Path::new(path)) else {
            eprintln!("skipping: {path} not found");
            return;
        };
        let h = HumanModel::from_osim(
            &m,
            crate::HumanOptions {
                lumbar_rad: -0.3,
                ..Default::default()
            },
        )
        .unwrap();
        let q = [0.5, 0.9, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let qd = [0.3, -0.1, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let qdd = [2.0, -1.0, 7.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let mut forces = [0.0; NQ];
        lumbar_correction(&h, &q, &qd, &qdd, [-0.3, 0.0, 0.0], &mut forces);
        for v in &forces[..3] {
            assert_relative_eq!(*v, 0.0, epsilon = 1e-9);
        }
    }
}
