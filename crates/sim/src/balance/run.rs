//! A balanced walk from start to end: steps, fall and divergence checks, the metrics of
//! issue 10 (speed, stride, tracking after a settling time, torques against the limits,
//! penetration, cost of transport) and an optional recorder.
//!
//! Definitions (all after `settle_s`, default 2 s):
//! - strides and steps from the robot's own heel strikes: stride time = interval between
//!   two strikes of the same foot, stride length = distance between their ankle positions,
//!   speed = distance between the first and last strike of a foot over their interval;
//! - tracking error e = q_ref(c) − q against the *pure* human reference (no placement
//!   offset, no lean) at the re-phased clock c (re-phased at every heel strike);
//! - `commanded_over_limit_fraction`: share of steps whose commanded torque exceeds the
//!   limit (zero by construction of the allocation); `demand_over_limit_fraction`: share of
//!   steps whose unconstrained computed torque would have; `at_limit_fraction`: share of
//!   steps with the joint held at its limit;
//! - cost of transport = Σ max(0, τ_j q̇_j) Δt / (m g · distance) (positive mechanical work).

use crate::balance::control::{BalanceStep, Walker, WalkerState};
use crate::fall::FallReason;
use crate::pd::NJOINT;
use crate::plant::Workspace;

/// A push on the trunk: force (N, + forward) during [start, start + duration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// Start time, s.
    pub start_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Horizontal force, N.
    pub force_n: f64,
}

/// Hook called after every step (recording).
pub trait StepObserver {
    /// The state reached and what the step did.
    fn on_step(&mut self, walker: &Walker, s: &WalkerState, info: &BalanceStep, ws: &Workspace);
}

/// Observes nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl StepObserver for Quiet {
    fn on_step(&mut self, _: &Walker, _: &WalkerState, _: &BalanceStep, _: &Workspace) {}
}

/// A heel strike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strike {
    /// Time, s.
    pub t_s: f64,
    /// Foot: 0 right, 1 left.
    pub foot: usize,
    /// Ankle x at the strike, m.
    pub ankle_x_m: f64,
}

/// Running metrics of a balanced walk.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BalanceMetrics {
    /// Steps counted (after the settling time).
    pub n: u64,
    pub(crate) sum_e2: [f64; NJOINT],
    /// Steps counted from the start (the settling time included).
    pub n_all: u64,
    pub(crate) sum_e2_all: [f64; NJOINT],
    pub(crate) sum_pitch_e2: f64,
    /// Largest |joint error|, rad.
    pub max_e: [f64; NJOINT],
    /// Commanded torque peaks |τ|, N·m.
    pub torque_peak_nm: [f64; NJOINT],
    /// Unconstrained demand peaks, N·m.
    pub demand_peak_nm: [f64; NJOINT],
    /// Joint rate peaks |q̇|, rad/s.
    pub rate_peak_radps: [f64; NJOINT],
    pub(crate) over: [u64; NJOINT],
    pub(crate) demand_over: [u64; NJOINT],
    pub(crate) at_limit: [u64; NJOINT],
    /// Steps each joint was held at its torque-rate bound.
    pub(crate) rate_limited: [u64; NJOINT],
    /// Trunk pitch extremes (min, max), rad.
    pub pitch_range: (f64, f64),
    /// Largest |pitch − pitch_ref|, rad.
    pub max_pitch_dev: f64,
    /// Deepest sphere penetration over the whole walk (settling included), m.
    pub max_penetration_m: f64,
    /// Positive joint work, J.
    pub positive_work_j: f64,
    /// Heel strikes (all, including the settling time).
    pub strikes: Vec<Strike>,
    /// Sum of the loss samples (eq. 4.4 with α = 1, β = 0.1).
    pub sum_loss: f64,
    /// Steps whose allocation fell back (a singular computed-torque system, or a
    /// whole-body QP without a solution, then computed torque).
    pub fallback_steps: u64,
    /// Sum of the squared changes of the commanded torques over one window of
    /// [`change_window_steps`] steps (≈ 1 ms), (N·m)².
    pub(crate) sum_dtau2: [f64; NJOINT],
    /// Largest change over one window, N·m.
    pub(crate) max_dtau: [f64; NJOINT],
    /// Changes counted.
    pub(crate) dtau_n: u64,
    /// The last commanded torques (ring of [`TAU_RING`] steps).
    pub(crate) tau_ring: [[f64; NJOINT]; TAU_RING],
    /// Steps pushed into the ring.
    pub(crate) tau_pushed: u64,
    /// Integration step, s.
    pub(crate) dt_s: f64,
}

/// Length of the ring of past torques: the longest window of the torque-change measure.
pub(crate) const TAU_RING: usize = 16;

/// Steps in the torque-change window: 1 ms, at least one step, at most the ring.
pub(crate) fn change_window_steps(dt_s: f64) -> usize {
    ((1e-3 / dt_s).round() as usize).clamp(1, TAU_RING)
}

impl BalanceMetrics {
    /// Counts the commanded torques of one step in the torque-change measure: the change
    /// from the torques one window (≈ 1 ms) earlier, so that torques held between the
    /// solves of a 1 kHz controller count their real step once per millisecond.
    pub(crate) fn push_torques(&mut self, tau: &[f64; NJOINT]) {
        let w = change_window_steps(self.dt_s);
        let k = self.tau_pushed as usize;
        if k >= w {
            let old = self.tau_ring[(k - w) % TAU_RING];
            for j in 0..NJOINT {
                let d = tau[j] - old[j];
                self.sum_dtau2[j] += d * d;
                self.max_dtau[j] = self.max_dtau[j].max(d.abs());
            }
            self.dtau_n += 1;
        }
        self.tau_ring[k % TAU_RING] = *tau;
        self.tau_pushed += 1;
    }

    fn frac(&self, c: &[u64; NJOINT]) -> [f64; NJOINT] {
        c.map(|v| {
            if self.n == 0 {
                0.0
            } else {
                v as f64 / self.n as f64
            }
        })
    }

    /// RMS joint error, rad.
    pub fn rms_error_rad(&self) -> [f64; NJOINT] {
        self.sum_e2.map(|s| {
            if self.n == 0 {
                0.0
            } else {
                (s / self.n as f64).sqrt()
            }
        })
    }

    /// The RMS tracking error a summary reports, rad, and over which window: after the
    /// settling time ([`Self::rms_error_rad`]); for a walk that fell before it, over the
    /// steps up to the fall, flagged so (never a silent 0).
    pub fn rms_error_reported(&self) -> ([f64; NJOINT], &'static str) {
        if self.n > 0 {
            (self.rms_error_rad(), "after the settling time")
        } else if self.n_all > 0 {
            let n = self.n_all as f64;
            (
                self.sum_e2_all.map(|s| (s / n).sqrt()),
                "up to the fall (it fell before the settling time)",
            )
        } else {
            ([f64::NAN; NJOINT], "no step walked")
        }
    }

    /// RMS trunk-pitch deviation from the reference, rad.
    pub fn rms_pitch_error_rad(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum_pitch_e2 / self.n as f64).sqrt()
        }
    }

    /// Share of steps with the commanded torque beyond the limit.
    pub fn commanded_over_limit_fraction(&self) -> [f64; NJOINT] {
        self.frac(&self.over)
    }

    /// Share of steps whose unconstrained demand exceeded the limit.
    pub fn demand_over_limit_fraction(&self) -> [f64; NJOINT] {
        self.frac(&self.demand_over)
    }

    /// Share of steps with the joint held at its limit.
    pub fn at_limit_fraction(&self) -> [f64; NJOINT] {
        self.frac(&self.at_limit)
    }

    /// Share of steps each joint was held at its torque-rate bound.
    pub fn rate_limited_fraction(&self) -> [f64; NJOINT] {
        self.frac(&self.rate_limited)
    }

    /// RMS of the commanded torque's change over one millisecond, N·m/ms (a measure of
    /// chatter: a smooth 100 N·m swing over 0.1 s is 1 N·m/ms; torques held between the
    /// solves of a 1 kHz controller count their step once per millisecond).
    pub fn torque_change_rms_nm_per_ms(&self) -> [f64; NJOINT] {
        let scale = 1e-3 / (change_window_steps(self.dt_s) as f64 * self.dt_s);
        self.sum_dtau2.map(|s| {
            if self.dtau_n == 0 || self.dt_s <= 0.0 {
                0.0
            } else {
                (s / self.dtau_n as f64).sqrt() * scale
            }
        })
    }

    /// Largest change of the commanded torque over one millisecond, N·m/ms.
    pub fn torque_change_max_nm_per_ms(&self) -> [f64; NJOINT] {
        let scale = 1e-3 / (change_window_steps(self.dt_s) as f64 * self.dt_s);
        self.max_dtau
            .map(|m| if self.dt_s > 0.0 { m * scale } else { 0.0 })
    }

    /// Mean loss sample.
    pub fn mean_loss(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.sum_loss / self.n as f64
        }
    }

    /// Strikes of one foot after `t0`.
    fn foot_strikes(&self, foot: usize, t0: f64) -> Vec<Strike> {
        self.strikes
            .iter()
            .filter(|s| s.foot == foot && s.t_s >= t0)
            .copied()
            .collect()
    }

    /// Mean stride time and length over both feet's strides after `t0` (None without two
    /// strikes of a foot).
    pub fn stride(&self, t0: f64) -> Option<(f64, f64)> {
        let mut dt = 0.0;
        let mut dx = 0.0;
        let mut n = 0usize;
        for foot in 0..2 {
            let s = self.foot_strikes(foot, t0);
            for w in s.windows(2) {
                dt += w[1].t_s - w[0].t_s;
                dx += w[1].ankle_x_m - w[0].ankle_x_m;
                n += 1;
            }
        }
        (n > 0).then(|| (dt / n as f64, dx / n as f64))
    }

    /// Mean speed from the strike positions after `t0` (both feet averaged).
    pub fn speed_mps(&self, t0: f64) -> Option<f64> {
        let mut v = Vec::new();
        for foot in 0..2 {
            let s = self.foot_strikes(foot, t0);
            if let (Some(a), Some(b)) = (s.first(), s.last())
                && b.t_s > a.t_s
            {
                v.push((b.ankle_x_m - a.ankle_x_m) / (b.t_s - a.t_s));
            }
        }
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    }
}

/// How a balanced walk ended.
#[derive(Debug, Clone, PartialEq)]
pub struct BalanceRun {
    /// Time and reason of a fall.
    pub fall: Option<(f64, FallReason)>,
    /// A numerical divergence (time, description).
    pub diverged: Option<(f64, String)>,
    /// Initial and final state.
    pub initial: WalkerState,
    /// Final state.
    pub last: WalkerState,
    /// Metrics.
    pub metrics: BalanceMetrics,
    /// Settling time excluded from the metrics, s.
    pub settle_s: f64,
    /// Hip x when the metrics started, m.
    pub metrics_start_x: f64,
    /// With the sensor-only controller: the estimator's error on the trunk velocity.
    pub estimator_error: Option<crate::balance::sensed::EstimatorError>,
}

impl BalanceRun {
    /// Whether the walk reached its end upright.
    pub fn survived(&self) -> bool {
        self.fall.is_none() && self.diverged.is_none()
    }

    /// Hip distance travelled, m.
    pub fn distance_m(&self) -> f64 {
        self.last.dyn_state.q[0] - self.initial.dyn_state.q[0]
    }

    /// Positive mechanical joint work / (m g distance) after the settling time.
    pub fn cost_of_transport(&self, walker: &Walker) -> f64 {
        let m = &walker.plant.model;
        let dist = self.metrics_distance_m();
        if dist <= 0.0 {
            return f64::INFINITY;
        }
        self.metrics.positive_work_j / (m.total_mass_kg * m.gravity_mps2 * dist)
    }

    fn metrics_distance_m(&self) -> f64 {
        self.last.dyn_state.q[0] - self.metrics_start_x
    }
}

/// Options of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Simulated time, s.
    pub seconds: f64,
    /// Metrics start after this time, s.
    pub settle_s: f64,
    /// A push, if any.
    pub push: Option<Push>,
    /// Joint-angle sensor noise, rad RMS (0 = none).
    pub noise_rad: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// Where the controller's state comes from.
    pub estimator: EstimatorChoice,
    /// A user's schedule of pushes (besides `push`), each on the trunk COM; overlapping
    /// pushes add.
    pub schedule: [Option<Push>; MAX_SCHEDULED_PUSHES],
}

/// Most pushes of a user's schedule.
pub const MAX_SCHEDULED_PUSHES: usize = 8;

/// The controller's state source in a run (issue 23).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EstimatorChoice {
    /// The plant's true state and contact (the walk of the unsplit controller, bit for bit).
    #[default]
    Oracle,
    /// Only the sensors' readings (`balance::sensors`), estimated by
    /// `balance::estimator`, delayed by this many 0.1 ms steps.
    Sensors {
        /// Sensor delay, steps.
        delay_steps: usize,
    },
}

impl RunOptions {
    /// `seconds` of walking, 2 s settling, no disturbance.
    pub fn plain(seconds: f64) -> Self {
        RunOptions {
            seconds,
            settle_s: 2.0_f64.min(0.5 * seconds),
            push: None,
            noise_rad: 0.0,
            seed: 0,
            estimator: EstimatorChoice::Oracle,
            schedule: [None; MAX_SCHEDULED_PUSHES],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(dt_s: f64) -> BalanceMetrics {
        BalanceMetrics {
            dt_s,
            ..BalanceMetrics::default()
        }
    }

    #[test]
    fn torque_change_counts_a_held_step_once_per_millisecond() {
        // A 1 kHz controller at 0.1 ms steps: the torque holds for 10 steps and then steps
        // by 7 N·m. Its change over every 1 ms window is exactly 7 N·m: RMS and max 7 N·m/ms
        // (the per-step measure scaled by 10 would read 7 √10 = 22.1).
        let mut m = metrics(1e-4);
        for k in 0..1000 {
            let v = 7.0 * (k / 10) as f64;
            m.push_torques(&[v; NJOINT]);
        }
        for j in 0..NJOINT {
            assert!((m.torque_change_rms_nm_per_ms()[j] - 7.0).abs() < 1e-9);
            assert!((m.torque_change_max_nm_per_ms()[j] - 7.0).abs() < 1e-9);
        }
        // A smooth ramp of 0.3 N·m per step is 3 N·m per ms both ways; at 1 ms steps the
        // window is one step.
        let mut m = metrics(1e-4);
        for k in 0..100 {
            m.push_torques(&[0.3 * k as f64; NJOINT]);
        }
        assert!((m.torque_change_rms_nm_per_ms()[0] - 3.0).abs() < 1e-9);
        let mut m = metrics(1e-3);
        for k in 0..100 {
            m.push_torques(&[0.3 * k as f64; NJOINT]);
        }
        assert!((m.torque_change_max_nm_per_ms()[0] - 0.3).abs() < 1e-9);
        assert_eq!(metrics(1e-4).torque_change_rms_nm_per_ms(), [0.0; NJOINT]);
    }
}
