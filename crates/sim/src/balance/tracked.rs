//! What the balanced walker tracks (issue 10): the scaled human reference reshaped by the
//! tuned periodic offset (module [`crate::balance::shape`]), or a planned, dynamically
//! consistent stride (module [`crate::stride`]) plus the same offset, and the COM tables of
//! the placement law from whichever is tracked. With a plan, the computed torque of
//! [`crate::balance::control`] blends the measured contact force with J_GRFᵀ F of the plan's
//! sphere forces at the robot's configuration (report eq. 3.21–3.24,
//! [`crate::stride::sample::sphere_forces_generalised`]; `BalanceSettings::planned_force_share`).
//! The walk starts on whichever is tracked.

use biped_dyn::{NQ, State, center_of_mass, linear_momentum};

use crate::balance::control::{TABLE_N, Walker, WalkerState};
use crate::balance::shape::{ShapeTiming, add_shape, shaped_targets, shaped_targets_from};
use crate::pd::NJOINT;
use crate::stride::StridePlan;

impl Walker {
    /// The same walker tracking a planned stride (module [`crate::stride`]) instead of the
    /// human reference itself; errors are still measured against the human. The plan must
    /// have the reference's stride time and left-heel-strike phase.
    pub fn with_plan(&self, plan: StridePlan) -> Result<Self, crate::SimError> {
        let r = self.plant.target.reference();
        if (plan.period_s - r.stride_time_s()).abs() > 1e-9
            || (plan.left_phase - r.left_phase()).abs() > 1e-9
        {
            return Err(crate::SimError::BadSetting {
                field: "stride_plan".into(),
                message: format!(
                    "planned for a stride of {} s (left strike at {}), but this robot's \
                     reference has {} s ({}): plan it for this robot",
                    plan.period_s,
                    plan.left_phase,
                    r.stride_time_s(),
                    r.left_phase()
                ),
            });
        }
        let mut w = self.clone();
        w.plan = Some(std::sync::Arc::new(plan));
        w.tabulate();
        Ok(w)
    }

    /// The planned stride the walker tracks, if any.
    pub fn plan(&self) -> Option<&StridePlan> {
        self.plan.as_deref()
    }

    /// The tracked full state (plan or human reference) at clock `c`.
    pub(crate) fn tracked_state(&self, c: f64) -> ([f64; NQ], [f64; NQ]) {
        match &self.plan {
            Some(p) => {
                let (q, qd, _) = p.state(c);
                (q, qd)
            }
            None => self.plant.target.state(c),
        }
    }

    /// The start: on the reference at phase `phase0` of a right stance (0 < φ < φ_L), with
    /// the reference rates, the feet at touch height.
    pub fn initial_state(&self, phase0: f64) -> WalkerState {
        let period = self.stride_time_s();
        let c = phase0 * period;
        let (mut q, qd) = self.tracked_state(c);
        // Start pressed into the ground by the static penetration of one foot (two spheres)
        // under the robot's weight, so that it does not drop at t = 0.
        let m = &self.plant.model;
        q[1] -= biped_contact::static_penetration(
            &self.plant.contact.params,
            0.5 * m.total_mass_kg * m.gravity_mps2,
        );
        let stance = if phase0.rem_euclid(1.0) < self.left_phase() {
            0
        } else {
            1
        };
        WalkerState {
            dyn_state: State { t: 0.0, q, qd },
            clock_s: c,
            stance,
            last_strike_s: -(phase0.rem_euclid(1.0)
                - if stance == 0 { 0.0 } else { self.left_phase() })
                * period,
            offset: [0.0; NJOINT + 1],
            strikes: 0,
            waited_s: 0.0,
            unloaded_s: 0.0,
            steps: 0,
            held: None,
        }
    }

    /// Reference pitch (rad) and its two derivatives at clock `c`.
    pub(crate) fn pitch_ref(&self, c: f64) -> [f64; 3] {
        if let Some(plan) = &self.plan {
            return plan.pitch(c);
        }
        self.plant
            .target
            .reference()
            .pelvis_pitch(c)
            .unwrap_or([0.0; 3])
    }

    /// Tabulates the tracked COM over one stride (the placement law's references).
    pub(crate) fn tabulate(&mut self) {
        let model = &self.plant.model;
        let mut data = biped_dyn::Data::new(model);
        let period = self.stride_time_s();
        for i in 0..TABLE_N {
            let c = period * i as f64 / TABLE_N as f64;
            let (q, qd) = self.tracked_state(c);
            biped_dyn::kinematics(model, &mut data, &q, &qd);
            let com = center_of_mass(model, &data);
            let p = linear_momentum(model, &data);
            self.table.d_ref[0][i] = com[0] - data.joint_pos_m[2][0];
            self.table.d_ref[1][i] = com[0] - data.joint_pos_m[4][0];
            self.table.v_ref[i] = p[0] / model.total_mass_kg;
        }
    }

    /// Joint targets at clock `c` with the reshaping `shape`: the plan's joints (or the
    /// human's) plus the periodic offset (faded over the swing for the joint kinds of
    /// `BalanceSettings::shape_swing_fade`). `base`: the human reference's joints at `c`
    /// where the caller has them (read only when the walker tracks the human).
    pub(crate) fn targets(
        &self,
        shape: &[f64; crate::balance::shape::NSHAPE],
        c: f64,
        base: Option<biped_gait::JointState>,
    ) -> ([f64; NJOINT], [f64; NJOINT], [f64; NJOINT]) {
        let (fade, toe_off) = (self.settings.shape_swing_fade, self.settings.toe_off_phase);
        match &self.plan {
            None => match base {
                None => shaped_targets(&self.plant.target, shape, c, fade, toe_off),
                Some(b) => shaped_targets_from(&self.plant.target, b, shape, c, fade, toe_off),
            },
            Some(plan) => {
                let timing = ShapeTiming {
                    period_s: plan.period_s,
                    left_phase: plan.left_phase,
                    fade,
                    toe_off,
                };
                add_shape(plan.joints(c), shape, c, &timing)
            }
        }
    }
}
