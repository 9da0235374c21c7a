//! The balance controller as a component a robot (or another simulator) runs (issue 23):
//! built once from a [`Walker`] (robot model, reference, parameters, settings), then
//! [`Controller::reset`] with the first sensor reading and [`Controller::step`] per control
//! cycle, `Sensors → [τ; 6]`, allocation-free. Inside: the state estimate from the sensors
//! alone ([`crate::balance::estimator`]), then the same parts as our own walk — gait clock,
//! targets, desired accelerations, allocator ([`Walker::control`], [`Walker::finish_step`]).
//!
//! The control rate is our plant's step, 10 kHz ([`Controller::rate_hz`]): the computed
//! torque runs every cycle, the whole-body QP every `every_steps` cycles with its torques
//! held in between, as in our walk. The torques a step returns are meant to be held until
//! the next call.

use crate::balance::control::{BalanceStep, Walker, WalkerState};
use crate::balance::estimator::KinematicEstimator;
use crate::balance::sensors::Sensors;
use crate::error::SimError;
use crate::pd::NJOINT;

/// The sensor-only balance controller (module header).
#[derive(Debug, Clone)]
pub struct Controller {
    walker: Walker,
    estimator: KinematicEstimator,
    memory: Option<WalkerState>,
    phase0: f64,
}

impl Controller {
    /// The controller of `walker` (its parameters and settings), starting its gait clock at
    /// phase `phase0` of a right stance when reset (our walk's start: 0.2).
    pub fn new(walker: &Walker, phase0: f64) -> Self {
        Controller {
            estimator: KinematicEstimator::new(&walker.plant.model),
            walker: walker.clone(),
            memory: None,
            phase0,
        }
    }

    /// Control cycles per second (the plant's step).
    pub fn rate_hz(&self) -> f64 {
        1.0 / self.walker.plant.dt()
    }

    /// The walker it runs.
    pub fn walker(&self) -> &Walker {
        &self.walker
    }

    /// Starts a walk at the reading `s`: the estimator forgets its past, the gait clock is
    /// set to the start phase (the robot is expected in the walker's start pose).
    pub fn reset(&mut self, s: &Sensors) -> Result<(), SimError> {
        check(s)?;
        self.estimator.reset();
        let mut m = self.walker.initial_state(self.phase0);
        m.dyn_state.t = s.t;
        m.last_strike_s += s.t;
        self.memory = Some(m);
        Ok(())
    }

    /// One control cycle: the torques (hip, knee, ankle right, then left), N·m, to hold until
    /// the next cycle. Refused before [`Self::reset`], on a non-finite reading and on a
    /// reading older than the last one.
    pub fn step(&mut self, s: &Sensors) -> Result<[f64; NJOINT], SimError> {
        self.step_info(s).map(|i| i.alloc.tau)
    }

    /// [`Self::step`] with everything the step did (targets, allocation, a heel strike).
    pub fn step_info(&mut self, s: &Sensors) -> Result<BalanceStep, SimError> {
        check(s)?;
        let Some(mut mem) = self.memory else {
            return Err(SimError::BadSetting {
                field: "controller".into(),
                message: "stepped before reset: call reset(sensors) with the first reading".into(),
            });
        };
        if s.t < mem.dyn_state.t {
            return Err(SimError::BadSetting {
                field: "sensors.t".into(),
                message: format!(
                    "{} s is before the last reading's {} s: the time must not go backwards \
                     (reset for a new walk)",
                    s.t, mem.dyn_state.t
                ),
            });
        }
        let w = &self.walker;
        let view = self.estimator.update(&w.plant.model, &w.plant.contact, s);
        let p = w.params;
        let (mut info, swing_phase) = w.control(&p, &view, &mem, None);
        let load = view.foot_load_n;
        w.finish_step(&p, &mut mem, &mut info, load, s.t, swing_phase);
        mem.dyn_state.t = s.t;
        self.memory = Some(mem);
        Ok(info)
    }

    /// The estimated q and q̇ of the last cycle (eq. 3.1; the base position is integrated and
    /// drifts, see [`crate::balance::estimator`]).
    pub fn estimate(&self) -> ([f64; 9], [f64; 9]) {
        (self.estimator.q, self.estimator.qd)
    }

    /// The gait clock's memory (stance leg, clock, strikes), once reset.
    pub fn memory(&self) -> Option<&WalkerState> {
        self.memory.as_ref()
    }
}

fn check(s: &Sensors) -> Result<(), SimError> {
    match s.non_finite() {
        Some(field) => Err(SimError::BadSetting {
            field: format!("sensors.{field}"),
            message: "not finite: every reading must be a finite number".into(),
        }),
        None => Ok(()),
    }
}
