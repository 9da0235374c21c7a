//! Kinematics and loads prepared for inverse dynamics, the way OpenSim's
//! InverseDynamicsTool prepares them (`shared/reference/opensim-id-notes.md`).
//!
//! Coordinates: each OpenSim coordinate of the IK file is padded by half the record at each
//! end (reflected and negated), low-passed by the zero-lag 3rd-order Butterworth at 6 Hz and
//! differentiated — all by `biped_gait::derivatives` (4th-order central differences on the
//! filtered, padded record where OpenSim fits a quintic GCV spline). Then they are mapped to
//! our q (`HumanModel::q_from_opensim`); the hip centre `h = p + R(φ)h_p` has
//! `ḣ = ṗ + φ̇ ẑ×R h_p`, `ḧ = p̈ + φ̈ ẑ×R h_p − φ̇² R h_p`.
//!
//! Loads: each foot's force, CoP and free moment (z) from `biped_gait::Grf`, linearly
//! interpolated at the motion's times (the 60 Hz IK instants are samples of the 600 Hz force
//! record here, so nothing is interpolated); the motion is cut to the force record's span.

use biped_dyn::NQ;
use biped_gait::{Derivatives, Grf, Table, derivatives, interpolate_linear};

use crate::error::SizingError;
use crate::human::HumanModel;
use crate::inverse::{FootLoad2, Loads, Motion};

/// The OpenSim coordinates after filtering (rad, m), kept for output and comparison.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OpensimCoordinates {
    /// Column names in our q's order (pelvis tilt, tx, ty, hip r, knee r, ankle r, hip l, …).
    pub names: Vec<String>,
    /// Filtered value, rate, acceleration of each named coordinate.
    pub series: Vec<Derivatives>,
}

fn column<'a>(t: &'a Table, name: &str, what: &str) -> Result<&'a [f64], SizingError> {
    if !t.has(name) {
        let names = t.names();
        let mut present = names
            .iter()
            .take(12)
            .copied()
            .collect::<Vec<_>>()
            .join(", ");
        if names.len() > 12 {
            present.push_str(", …");
        }
        return Err(SizingError::MissingColumn {
            what: what.into(),
            column: name.into(),
            present,
        });
    }
    Ok(t.column(name)?)
}

/// Filters and differentiates the IK coordinates (`cutoff_hz`, OpenSim: 6 Hz) and maps them
/// to our q. The table must hold radians/metres (gait's reader converts `inDegrees=yes`).
pub fn motion_from_ik(
    human: &HumanModel,
    ik: &Table,
    cutoff_hz: f64,
) -> Result<(Motion, OpensimCoordinates), SizingError> {
    let n = &human.names;
    let names: Vec<String> = n
        .pelvis
        .iter()
        .chain(n.right.iter())
        .chain(n.left.iter())
        .cloned()
        .collect();
    let dt = ik.mean_dt()?;
    let mut series = Vec::with_capacity(NQ);
    for name in &names {
        series.push(derivatives(column(ik, name, &ik.origin)?, dt, cutoff_hz)?);
    }
    let len = ik.time.len();
    let mut m = Motion {
        time: ik.time.clone(),
        q: Vec::with_capacity(len),
        qd: Vec::with_capacity(len),
        qdd: Vec::with_capacity(len),
    };
    let hp = human.hip_in_pelvis_m;
    let d = human.thigh_offset_rad;
    for i in 0..len {
        let g = |k: usize| (series[k].q[i], series[k].qd[i], series[k].qdd[i]);
        let (phi, w, a) = g(0);
        let (s, c) = phi.sin_cos();
        let rh = [c * hp[0] - s * hp[1], s * hp[0] + c * hp[1]];
        let (tx, vx, ax) = g(1);
        let (ty, vy, ay) = g(2);
        let mut q = [0.0; NQ];
        let mut qd = [0.0; NQ];
        let mut qdd = [0.0; NQ];
        q[0] = tx + rh[0];
        q[1] = ty + rh[1];
        qd[0] = vx - w * rh[1];
        qd[1] = vy + w * rh[0];
        qdd[0] = ax - a * rh[1] - w * w * rh[0];
        qdd[1] = ay + a * rh[0] - w * w * rh[1];
        q[2] = phi;
        qd[2] = w;
        qdd[2] = a;
        for k in 3..NQ {
            let (v, r, acc) = g(k);
            q[k] = v;
            qd[k] = r;
            qdd[k] = acc;
        }
        // Thigh-axis offset of the hinge knee (module header of `human`).
        q[3] += d;
        q[4] -= d;
        q[6] += d;
        q[7] -= d;
        m.q.push(q);
        m.qd.push(qd);
        m.qdd.push(qdd);
    }
    Ok((m, OpensimCoordinates { names, series }))
}

/// Keeps only the motion samples inside the force record's time span (± 1 µs); errors if
/// none is.
pub fn restrict_to(
    motion: &mut Motion,
    start_s: f64,
    end_s: f64,
) -> Result<std::ops::Range<usize>, SizingError> {
    let (ms, me) = (
        motion.time.first().copied().unwrap_or(f64::NAN),
        motion.time.last().copied().unwrap_or(f64::NAN),
    );
    let lo = motion.time.partition_point(|&t| t < start_s - 1e-6);
    let hi = motion.time.partition_point(|&t| t <= end_s + 1e-6);
    if hi <= lo {
        return Err(SizingError::NoOverlap {
            force_start: start_s,
            force_end: end_s,
            motion_start: ms,
            motion_end: me,
        });
    }
    motion.time = motion.time[lo..hi].to_vec();
    motion.q = motion.q[lo..hi].to_vec();
    motion.qd = motion.qd[lo..hi].to_vec();
    motion.qdd = motion.qdd[lo..hi].to_vec();
    Ok(lo..hi)
}

/// Both feet's loads interpolated at `times` (which must lie inside the force record).
/// A foot whose vertical force is below the record's threshold, or whose CoP is masked,
/// carries no load (`None`).
pub fn loads_on_grid(grf: &Grf, times: &[f64]) -> Result<Loads, SizingError> {
    let (Some(&a), Some(&b)) = (grf.time.first(), grf.time.last()) else {
        return Err(SizingError::invalid("force record", "has no samples"));
    };
    let (Some(&ms), Some(&me)) = (times.first(), times.last()) else {
        return Err(SizingError::invalid("motion", "has no samples"));
    };
    if ms < a - 1e-6 || me > b + 1e-6 {
        return Err(SizingError::NoOverlap {
            force_start: a,
            force_end: b,
            motion_start: ms,
            motion_end: me,
        });
    }
    let foot = |f: &biped_gait::FootLoad| -> Vec<Option<FootLoad2>> {
        let col = |g: &dyn Fn(usize) -> f64| -> Vec<f64> { (0..grf.time.len()).map(g).collect() };
        let fx = col(&|i| f.force_n[i][0]);
        let fy = col(&|i| f.force_n[i][1]);
        let px = col(&|i| f.cop_m[i].map_or(f64::NAN, |p| p[0]));
        let py = col(&|i| f.cop_m[i].map_or(f64::NAN, |p| p[1]));
        let mz = col(&|i| f.torque_nm[i][2]);
        times
            .iter()
            .map(|&t| {
                let fyv = interpolate_linear(&grf.time, &fy, t);
                let (cx, cy) = (
                    interpolate_linear(&grf.time, &px, t),
                    interpolate_linear(&grf.time, &py, t),
                );
                (fyv >= grf.threshold_n && fyv > 0.0 && cx.is_finite() && cy.is_finite()).then(
                    || FootLoad2 {
                        force_n: [interpolate_linear(&grf.time, &fx, t), fyv],
                        cop_m: [cx, cy],
                        free_moment_nm: interpolate_linear(&grf.time, &mz, t),
                    },
                )
            })
            .collect()
    };
    Ok(Loads {
        right: foot(&grf.right),
        left: foot(&grf.left),
    })
}
