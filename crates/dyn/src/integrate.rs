//! Fixed-step integrators of D q̈ + C q̇ + G = Q (report eq. 3.26): explicit Euler (the
//! report's, §4.1: q ← q + h q̇, q̇ ← q̇ + h q̈), semi-implicit (symplectic) Euler
//! (q̇ ← q̇ + h q̈, q ← q + h q̇_new) and classical RK4. Every step checks the state and the
//! generalised force and returns a typed error with the time when a value becomes non-finite
//! or the kinetic energy runs away, instead of producing NaN.
//!
//! The generalised force Q(t, q, q̇) = τ_joint + J_GRFᵀ F_GRF (eq. 3.20–3.24) is supplied per
//! evaluation by a [`GeneralisedForce`] (a closure works) that sees the kinematics of the
//! current stage in [`Data`] (point positions and velocities for contact) and adds into a
//! zeroed buffer; RK4 calls it four times per step.

use crate::data::{Data, State, check_finite};
use crate::dynamics::{compute_terms, solve_accelerations};
use crate::energy::kinetic_energy;
use crate::error::DynError;
use crate::model::{Model, NQ};

/// Integration scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Explicit (forward) Euler, the report's scheme (§4.1).
    ExplicitEuler,
    /// Semi-implicit (symplectic) Euler: velocity first, then position with the new velocity.
    SemiImplicitEuler,
    /// Classical fourth-order Runge–Kutta.
    Rk4,
}

/// Default kinetic-energy limit, J: a 60 kg robot would move at ≈ 180 m/s.
pub const DEFAULT_MAX_KINETIC_ENERGY_J: f64 = 1e6;

/// A fixed-step integrator setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integrator {
    /// Scheme.
    pub method: Method,
    /// Step, s (the report's 1e-4 s).
    dt: f64,
    /// Kinetic energy above which a step reports [`DynError::EnergyRunaway`], J.
    max_kinetic_energy_j: f64,
}

impl Integrator {
    /// An integrator with step `dt` (s, finite and > 0) and the default energy limit.
    pub fn new(method: Method, dt: f64) -> Result<Self, DynError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(DynError::BadStep { dt });
        }
        Ok(Integrator {
            method,
            dt,
            max_kinetic_energy_j: DEFAULT_MAX_KINETIC_ENERGY_J,
        })
    }

    /// Sets the kinetic-energy limit (J, finite and > 0).
    pub fn with_max_kinetic_energy(mut self, limit_j: f64) -> Result<Self, DynError> {
        if !(limit_j.is_finite() && limit_j > 0.0) {
            return Err(DynError::BadSetting {
                field: "max_kinetic_energy_j",
                message: format!("must be a finite number > 0 J, got {limit_j}"),
            });
        }
        self.max_kinetic_energy_j = limit_j;
        Ok(self)
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The kinetic-energy limit, J.
    pub fn max_kinetic_energy_j(&self) -> f64 {
        self.max_kinetic_energy_j
    }
}

/// A source of generalised forces Q(t, q, q̇) (joint torques, contact, …).
pub trait GeneralisedForce {
    /// Adds this force's generalised force into `q_out` (zeroed by the caller before the
    /// first source). `data` holds the kinematics at (q, q̇) (see [`crate::kinematics`]).
    fn add(
        &mut self,
        model: &Model,
        data: &Data,
        t: f64,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        q_out: &mut [f64; NQ],
    );
}

impl<F> GeneralisedForce for F
where
    F: FnMut(&Model, &Data, f64, &[f64; NQ], &[f64; NQ], &mut [f64; NQ]),
{
    fn add(
        &mut self,
        model: &Model,
        data: &Data,
        t: f64,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        q_out: &mut [f64; NQ],
    ) {
        self(model, data, t, q, qd, q_out)
    }
}

/// No generalised force: free flight under gravity.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoForce;

impl GeneralisedForce for NoForce {
    fn add(
        &mut self,
        _: &Model,
        _: &Data,
        _: f64,
        _: &[f64; NQ],
        _: &[f64; NQ],
        _: &mut [f64; NQ],
    ) {
    }
}

/// One evaluation of q̈(t, q, q̇): kinematics, the caller's Q, D, C q̇, G and the solve.
/// The generalised force used is left in `data.q_force`.
pub fn accelerations(
    model: &Model,
    data: &mut Data,
    t: f64,
    q: &[f64; NQ],
    qd: &[f64; NQ],
    force: &mut impl GeneralisedForce,
) -> Result<[f64; NQ], DynError> {
    compute_terms(model, data, q, qd);
    let mut qf = [0.0; NQ];
    force.add(model, data, t, q, qd, &mut qf);
    check_finite("Q", &qf, t)?;
    data.q_force = qf;
    solve_accelerations(model, data, &qf).map_err(|e| match e {
        DynError::NotPositiveDefinite { pivot, .. } => DynError::NotPositiveDefinite { pivot, t },
        other => other,
    })
}

#[inline(always)]
fn axpy(x: &[f64; NQ], h: f64, y: &[f64; NQ]) -> [f64; NQ] {
    let mut out = [0.0; NQ];
    for i in 0..NQ {
        out[i] = x[i] + h * y[i];
    }
    out
}

/// Advances `state` by one step. On error `state` is left unchanged (so the last good
/// state can be inspected), and the error carries the time at which the check failed.
pub fn step(
    model: &Model,
    data: &mut Data,
    integ: &Integrator,
    state: &mut State,
    force: &mut impl GeneralisedForce,
) -> Result<(), DynError> {
    let h = integ.dt;
    let State { t, q, qd } = *state;
    state.check_finite()?;
    let a1 = accelerations(model, data, t, &q, &qd, force)?;
    let kinetic_j = kinetic_energy(model, data);
    if kinetic_j.is_nan() || kinetic_j > integ.max_kinetic_energy_j {
        return Err(DynError::EnergyRunaway {
            t,
            kinetic_j,
            limit_j: integ.max_kinetic_energy_j,
        });
    }
    let (q_new, qd_new) = match integ.method {
        Method::ExplicitEuler => (axpy(&q, h, &qd), axpy(&qd, h, &a1)),
        Method::SemiImplicitEuler => {
            let v = axpy(&qd, h, &a1);
            (axpy(&q, h, &v), v)
        }
        Method::Rk4 => {
            let (q2, v2) = (axpy(&q, 0.5 * h, &qd), axpy(&qd, 0.5 * h, &a1));
            let a2 = accelerations(model, data, t + 0.5 * h, &q2, &v2, force)?;
            let (q3, v3) = (axpy(&q, 0.5 * h, &v2), axpy(&qd, 0.5 * h, &a2));
            let a3 = accelerations(model, data, t + 0.5 * h, &q3, &v3, force)?;
            let (q4, v4) = (axpy(&q, h, &v3), axpy(&qd, h, &a3));
            let a4 = accelerations(model, data, t + h, &q4, &v4, force)?;
            let mut qn = [0.0; NQ];
            let mut vn = [0.0; NQ];
            for i in 0..NQ {
                qn[i] = q[i] + h / 6.0 * (qd[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
                vn[i] = qd[i] + h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
            }
            (qn, vn)
        }
    };
    let next = State {
        t: t + h,
        q: q_new,
        qd: qd_new,
    };
    next.check_finite()?;
    *state = next;
    Ok(())
}

/// One step of a one-evaluation method (explicit or semi-implicit Euler) whose terms
/// D, C q̇, G are already in `data` at `state` ([`compute_terms`]) and whose generalised
/// force `q_force` is given — the same arithmetic as [`step`] without evaluating the terms
/// again, for a caller that needs them before the force is known (a controller reading the
/// model at the step's state, `biped_sim::balance`). RK4 needs its own evaluations: refused.
/// On error `state` is left unchanged.
pub fn step_with_terms(
    model: &Model,
    data: &mut Data,
    integ: &Integrator,
    state: &mut State,
    q_force: &[f64; NQ],
) -> Result<(), DynError> {
    let h = integ.dt;
    let State { t, q, qd } = *state;
    state.check_finite()?;
    check_finite("Q", q_force, t)?;
    data.q_force = *q_force;
    let a1 = solve_accelerations(model, data, q_force).map_err(|e| match e {
        DynError::NotPositiveDefinite { pivot, .. } => DynError::NotPositiveDefinite { pivot, t },
        other => other,
    })?;
    let kinetic_j = kinetic_energy(model, data);
    if kinetic_j.is_nan() || kinetic_j > integ.max_kinetic_energy_j {
        return Err(DynError::EnergyRunaway {
            t,
            kinetic_j,
            limit_j: integ.max_kinetic_energy_j,
        });
    }
    let (q_new, qd_new) = match integ.method {
        Method::ExplicitEuler => (axpy(&q, h, &qd), axpy(&qd, h, &a1)),
        Method::SemiImplicitEuler => {
            let v = axpy(&qd, h, &a1);
            (axpy(&q, h, &v), v)
        }
        Method::Rk4 => {
            return Err(DynError::BadSetting {
                field: "method",
                message: "step_with_terms takes one evaluation per step: explicit or \
                          semi-implicit Euler, not RK4"
                    .into(),
            });
        }
    };
    let next = State {
        t: t + h,
        q: q_new,
        qd: qd_new,
    };
    next.check_finite()?;
    *state = next;
    Ok(())
}

/// Runs `n` steps; stops at the first error (state left at the last good step).
pub fn run(
    model: &Model,
    data: &mut Data,
    integ: &Integrator,
    state: &mut State,
    n: usize,
    force: &mut impl GeneralisedForce,
) -> Result<(), DynError> {
    for _ in 0..n {
        step(model, data, integ, state, force)?;
    }
    Ok(())
}
