//! Our walk through the sensor-only controller (issue 23): per step the plant's terms and
//! contact at its true state, the readings of its sensors ([`read_sensors`], with the noise
//! and delay of a [`SensorModel`]), the [`Controller`]'s torques from those readings alone,
//! and the step integrated with them (semi-implicit Euler, `biped_dyn::step_with_terms`).
//! What this loop shows is what any simulator feeding the same sensors gets. The
//! estimator's error on the trunk velocity (the one state the sensors do not give) is kept.

use biped_contact::contact_forces;
use biped_dyn::{Body, DynError, NQ, add_point_force, compute_terms, step_with_terms};

use crate::balance::control::{BalanceStep, External, Walker, WalkerState};
use crate::balance::controller::Controller;
use crate::balance::sensors::{SensorModel, Sensors, read_sensors};
use crate::fall::joint_rate_runaway;
use crate::pd::NJOINT;
use crate::plant::{Divergence, Workspace};

/// The estimator's error on the trunk velocity (x, y), over the steps walked.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EstimatorError {
    /// Steps counted.
    pub n: u64,
    /// Σ of the squared error, (m/s)², per axis.
    pub sum_e2: [f64; 2],
    /// Largest |error|, m/s, per axis.
    pub max: [f64; 2],
}

impl EstimatorError {
    /// RMS error per axis, m/s.
    pub fn rms_mps(&self) -> [f64; 2] {
        let n = self.n.max(1) as f64;
        self.sum_e2.map(|s| (s / n).sqrt())
    }
}

/// Our plant seen through its sensors: the readings of a state and the step with given
/// torques (what `biped.Plant` runs; [`SensedLoop`] adds the controller between them).
#[derive(Debug, Clone)]
pub struct SensedPlant {
    sensors: SensorModel,
    qdd_prev: [f64; NQ],
    q_force: [f64; NQ],
}

impl SensedPlant {
    /// The sensor model of `noise_rad` RMS joint noise (seed `seed`), `delay_steps` of delay.
    pub fn new(noise_rad: f64, seed: u64, delay_steps: usize) -> Self {
        SensedPlant {
            sensors: SensorModel::new(noise_rad, seed, delay_steps),
            qdd_prev: [0.0; NQ],
            q_force: [0.0; NQ],
        }
    }

    /// The reading at `s` (its terms and contact evaluated into `ws`, kept for
    /// [`Self::integrate`]); once per step: the delay advances at each call.
    pub fn read(&mut self, walker: &Walker, ws: &mut Workspace, s: &WalkerState) -> Sensors {
        let plant = &walker.plant;
        let (model, contact) = (&plant.model, &plant.contact);
        let st = &s.dyn_state;
        compute_terms(model, &mut ws.data, &st.q, &st.qd);
        self.q_force = [0.0; NQ];
        contact_forces(contact, model, &ws.data, &mut ws.contact, &mut self.q_force);
        let truth = read_sensors(
            model,
            contact,
            (&ws.data, &ws.contact),
            (&st.q, &st.qd, &self.qdd_prev),
            st.t,
        );
        self.sensors.measure(truth)
    }

    /// The step from the state [`Self::read`] evaluated, with the joint torques `tau` and a
    /// push `push_n` on the trunk COM; `s.dyn_state` advances.
    pub fn integrate(
        &mut self,
        walker: &Walker,
        ws: &mut Workspace,
        s: &mut WalkerState,
        tau: &[f64; NJOINT],
        push_n: [f64; 2],
    ) -> Result<(), Divergence> {
        let plant = &walker.plant;
        let st = s.dyn_state;
        let t = st.t;
        let mut q_force = self.q_force;
        for j in 0..NJOINT {
            q_force[3 + j] += tau[j];
        }
        if walker.settings.joint_stops {
            walker.add_stops(&st.q, &st.qd, &mut q_force);
        }
        if push_n != [0.0, 0.0] {
            add_point_force(
                &ws.data,
                Body::Trunk,
                walker.trunk_com_local,
                push_n,
                &mut q_force,
            );
        }
        let mut next = st;
        if let Err(e) = step_with_terms(
            &plant.model,
            &mut ws.data,
            plant.integrator(),
            &mut next,
            &q_force,
        ) {
            return Err(Divergence { t, source: Some(e) });
        }
        if joint_rate_runaway(&next.qd, plant.config.max_joint_rate_radps) {
            return Err(Divergence { t, source: None });
        }
        self.qdd_prev = ws.data.qdd;
        s.dyn_state = next;
        Ok(())
    }
}

/// The loop's memory: the sensed plant and the controller its readings feed.
#[derive(Debug, Clone)]
pub struct SensedLoop {
    /// The controller the readings feed.
    pub controller: Controller,
    plant: SensedPlant,
    started: bool,
    /// The estimator's error so far.
    pub error: EstimatorError,
}

impl SensedLoop {
    /// The loop of `walker` started at phase 0.2 (our walk's start), with joint noise of
    /// `noise_rad` RMS (seed `seed`) and `delay_steps` of sensor delay.
    pub fn new(walker: &Walker, noise_rad: f64, seed: u64, delay_steps: usize) -> Self {
        SensedLoop {
            controller: Controller::new(walker, 0.2),
            plant: SensedPlant::new(noise_rad, seed, delay_steps),
            started: false,
            error: EstimatorError::default(),
        }
    }

    /// One step (module header); `ext`'s push acts, its noise is the sensor model's own.
    pub fn step(
        &mut self,
        walker: &Walker,
        ws: &mut Workspace,
        s: &mut WalkerState,
        ext: &External,
    ) -> Result<BalanceStep, Divergence> {
        let t = s.dyn_state.t;
        let reading = self.plant.read(walker, ws, s);
        let fail = |e: crate::SimError| Divergence {
            t,
            source: Some(DynError::BadSetting {
                field: "controller",
                message: e.to_string(),
            }),
        };
        if !self.started {
            self.controller.reset(&reading).map_err(fail)?;
            self.started = true;
        }
        let info = self.controller.step_info(&reading).map_err(fail)?;
        let (_, qd_est) = self.controller.estimate();
        let e = &mut self.error;
        e.n += 1;
        for k in 0..2 {
            let d = qd_est[k] - s.dyn_state.qd[k];
            e.sum_e2[k] += d * d;
            e.max[k] = e.max[k].max(d.abs());
        }
        self.plant
            .integrate(walker, ws, s, &info.alloc.tau, ext.push_n)?;
        if let Some(m) = self.controller.memory() {
            *s = WalkerState {
                dyn_state: s.dyn_state,
                ..*m
            };
        }
        Ok(info)
    }
}
