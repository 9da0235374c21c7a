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
use crate::balance::sensors::{SensorModel, read_sensors};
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

/// The loop's memory: the controller, the sensor model, the last acceleration.
#[derive(Debug, Clone)]
pub struct SensedLoop {
    /// The controller the readings feed.
    pub controller: Controller,
    sensors: SensorModel,
    qdd_prev: [f64; NQ],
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
            sensors: SensorModel::new(noise_rad, seed, delay_steps),
            qdd_prev: [0.0; NQ],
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
        let plant = &walker.plant;
        let (model, contact) = (&plant.model, &plant.contact);
        let st = s.dyn_state;
        let t = st.t;
        compute_terms(model, &mut ws.data, &st.q, &st.qd);
        let mut q_force = [0.0; NQ];
        contact_forces(contact, model, &ws.data, &mut ws.contact, &mut q_force);
        let truth = read_sensors(
            model,
            contact,
            (&ws.data, &ws.contact),
            (&st.q, &st.qd, &self.qdd_prev),
            t,
        );
        let reading = self.sensors.measure(truth);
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
            let d = qd_est[k] - st.qd[k];
            e.sum_e2[k] += d * d;
            e.max[k] = e.max[k].max(d.abs());
        }
        for j in 0..NJOINT {
            q_force[3 + j] += info.alloc.tau[j];
        }
        if ext.push_n != [0.0, 0.0] {
            add_point_force(
                &ws.data,
                Body::Trunk,
                walker.trunk_com_local,
                ext.push_n,
                &mut q_force,
            );
        }
        let mut next = st;
        if let Err(e) =
            step_with_terms(model, &mut ws.data, plant.integrator(), &mut next, &q_force)
        {
            return Err(Divergence { t, source: Some(e) });
        }
        if joint_rate_runaway(&next.qd, plant.config.max_joint_rate_radps) {
            return Err(Divergence { t, source: None });
        }
        self.qdd_prev = ws.data.qdd;
        if let Some(m) = self.controller.memory() {
            *s = WalkerState {
                dyn_state: next,
                ..*m
            };
        }
        s.dyn_state = next;
        Ok(info)
    }
}
