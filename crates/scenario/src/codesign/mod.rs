//! Motors that hold a design's own walk (issue 25, the co-design loop): size from the human
//! gait, walk within those motors' torque–speed envelopes, check each joint's motor on the
//! walk it commanded, and where a joint kind fails take the next motor up, until every kind
//! holds or the catalogue ends.
//!
//! 1. **Start** per joint kind (hip, knee, ankle): the lightest datasheet motor that holds the
//!    human-gait demand of this design (`biped_sizing::lightest_set`, report §1.3: peak ≥
//!    SF · max|τ|, the envelope τ_peak (1 − |ω|/ω₀) over every (τ, ω) point, RMS ≤ rated).
//! 2. **Walk** the free walk (`walk::build_walker`, `run_free`) with `torque_limit_nm:
//!    "envelope"` and `motor_hip / motor_knee / motor_ankle`: each step's torque bound is the
//!    joint's own motor line, so the controller plans within it.
//! 3. **Check** the commanded torques (`biped_sizing::MotorDuty`, after the settling time):
//!    a kind holds when both its joints (right and left) hold peak, envelope and RMS ≤ rated.
//! 4. **Next up** for each failing kind: the datasheet entry after it in the catalogue ordered
//!    by peak torque, then mass (issue 25's "next"). Repeat from 2; stop when every kind holds,
//!    when a failing kind has no entry left (the result says by how much its largest misses),
//!    or when the walk falls with every motor holding (the controller, not the motors, is what
//!    fails then; reported as such).
//!
//! 5. **Feedback** (`FitOptions::feedback`, on by default): every walk runs on the design with
//!    its current motors — their mass on the segments that carry them and their reflected
//!    rotor inertia as joint armature ([`motorised`]) — so a heavier motor's own weight is
//!    what the next walk carries.
//! 6. **Headroom and a walk that walks**: a kind holds only if neither joint sits on its
//!    motor's envelope more than `max_saturated_share` of the walk (a controller that plans
//!    within the envelope never exceeds it, so the time on it is what says the motor is too
//!    small); a completed walk counts only at ≥ `min_speed_ratio` of its reference's speed.
//! 7. **Per-design tuning** (`FitOptions::tune`): where the loop would end on a fall or a
//!    crawl — every motor holding, or the catalogue exhausted — the set does not carry over
//!    to this design: it is re-tuned, warm from the set that walk ran, with a short budget
//!    ([`TuneBudget`]: 12 particles × 8 iterations of 6 s windows) on this design, its motors
//!    and their envelopes. If the tuned set walks the design, the loop goes on with it (the
//!    same motors walked again, then climbing as before); if not, it is dropped. At most once
//!    per motor set and [`MAX_TUNINGS`] in all. A fall with a motor that does not hold climbs
//!    first (a weak motor is the likelier cause). The result says which tunings the design
//!    needed, how long each took and whether it rescued the walk.
//!
//! **Simplifications (labelled):** the walk's planar ankle is one joint driven by one motor,
//! while `sizing` splits the report's ankle torque over two motors in series (share ½, report
//! §1.3) — so the ankle's start is the per-motor choice and the loop steps it up where one
//! motor does not hold the joint; the start is sized on the robot without motors; a set that
//! walks is not re-tuned when the motors change (only a fall that ends the loop triggers the
//! tuning); those of
//! [`motorised`].

pub mod motorised;
pub mod options;

use std::time::Instant;

use biped_model::Robot;
use biped_sizing::{Catalogue, DutyReport, Motor};
use serde::Serialize;

use crate::error::ScenarioError;
use crate::sizing::{SizingRequest, sizing_of};
use crate::walk::{RobotSource, Silent, TorqueLimitChoice, WalkRequest, build_walker, run_free};
pub use motorised::{MotorLoad, MotorMounts, add_point_masses, motorised_robot};
pub use options::{
    DEFAULT_MAX_SATURATED_SHARE, DEFAULT_MIN_SPEED_RATIO, FitOptions, MAX_TUNINGS, TuneBudget,
};

/// One walk of the loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitRound {
    /// Hip, knee, ankle motors of this walk.
    pub motors: [String; 3],
    /// The walk completed its duration.
    pub completed: bool,
    /// When it fell or diverged, s.
    pub stop_time_s: Option<f64>,
    /// Per kind: both joints hold the motor on this walk.
    pub holds: [bool; 3],
    /// Mean speed over the reference's (none: no speed measured).
    pub speed_ratio: Option<f64>,
    /// This walk ran on the design's own tuned set.
    pub tuned_set: bool,
}

/// What the per-design tuning did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignTuning {
    /// The round whose walk fell and triggered it (1-based).
    pub round: usize,
    /// Hip, knee, ankle motors it tuned on.
    pub motors: [String; 3],
    /// Wall time of the tuning, s.
    pub wall_s: f64,
    /// Its best cost.
    pub cost: Option<f64>,
    /// The walk after it completed its duration at the speed the loop asks.
    pub rescued: bool,
}

/// The joint kinds, in the order of the walk's joints (right then left of each).
pub const KINDS: [&str; 3] = ["hip", "knee", "ankle"];

/// Most walks one fit runs (a catalogue of n entries needs at most n per kind).
pub const MAX_ROUNDS: usize = 24;

/// One joint kind's fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KindFit {
    /// `hip`, `knee` or `ankle`.
    pub kind: &'static str,
    /// The motor of the last walk.
    pub motor: String,
    /// Both joints of this kind hold it on the last walk.
    pub holds: bool,
    /// Motor peak / peak |τ| commanded, the smaller of the two joints.
    pub peak_margin: f64,
    /// Rated / RMS τ, the smaller of the two joints (≥ 1: within the continuous rating).
    pub rms_margin: f64,
    /// The torque–speed envelope margin, the smaller of the two joints.
    pub envelope_margin: Option<f64>,
    /// Share of the samples on the envelope, the larger of the two joints.
    pub saturated_share: f64,
    /// The motor's mass, kg (none: the catalogue does not give it).
    pub mass_kg: Option<f64>,
    /// Every motor tried for this kind, in order.
    pub tried: Vec<String>,
}

/// The co-design result of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotorFit {
    /// Hip, knee, ankle.
    pub kinds: Vec<KindFit>,
    /// Every kind holds its motor on the design's own walk, and that walk completed at the
    /// speed the loop asks (`walk_ok`).
    pub all_hold: bool,
    /// Mass of the six motors (two of each kind), kg; motors without a mass count 0.
    pub motor_mass_kg: f64,
    /// Walks run.
    pub rounds: usize,
    /// The last walk completed its duration.
    pub walk_completed: bool,
    /// When the last walk fell or diverged, s.
    pub walk_stop_time_s: Option<f64>,
    /// The last walk's mean speed over its reference's.
    pub speed_ratio: Option<f64>,
    /// The last walk completed at a speed ratio ≥ the options' `min_speed_ratio`.
    pub walk_ok: bool,
    /// The last walk's JSON summary (the walk with the chosen motors).
    pub walk: serde_json::Value,
    /// What the chosen motors add to the design (zero without feedback).
    pub load: MotorLoad,
    /// The per-design tunings, in order, where the design needed them.
    pub tunings: Vec<DesignTuning>,
    /// Every walk of the loop, in order.
    pub history: Vec<FitRound>,
    /// Why the loop stopped, one line.
    pub outcome: String,
}

/// The catalogue's datasheet entries in the order "next" climbs: the report's rule's order,
/// by peak torque, then mass ([`biped_sizing::by_peak_then_mass`]).
pub fn climb_order(cat: &Catalogue) -> Vec<Motor> {
    biped_sizing::by_peak_then_mass(cat)
        .into_iter()
        .cloned()
        .collect()
}

/// The motors that hold `robot`'s own walk (module header); `base` is the walk (duration,
/// parameters, pushes…; its motor and torque-limit fields are the loop's), `sizing` the
/// human-gait sizing that gives the start, `opts` the feedback and tuning.
pub fn fit_motors(
    robot: &Robot,
    base: &WalkRequest,
    sizing: &SizingRequest,
    cat: &Catalogue,
    opts: &FitOptions,
) -> Result<MotorFit, ScenarioError> {
    let order = climb_order(cat);
    let (s, _) = sizing_of(robot, sizing, cat)?;
    // Start: the lightest that holds the human gait per kind, or the bottom of the climb.
    let mut pick: [usize; 3] = [0; 3];
    for (k, e) in s.lightest_set.entries.iter().take(3).enumerate() {
        if e.choice.covered
            && let Some(i) = order.iter().position(|m| m.name == e.choice.motor)
        {
            pick[k] = i;
        }
    }
    let mut tried: [Vec<String>; 3] = Default::default();
    let mut rounds = 0;
    let mut tuned: Option<biped_sim::balance::BalanceParams> = None;
    let mut tunings: Vec<DesignTuning> = Vec::new();
    let mut history = Vec::new();
    loop {
        rounds += 1;
        let motors_now: [String; 3] = std::array::from_fn(|k| order[pick[k]].name.clone());
        for k in 0..3 {
            tried[k].push(motors_now[k].clone());
        }
        let (design, load) = if opts.feedback {
            let (mut d, mut l) = motorised_robot(
                robot,
                [&order[pick[0]], &order[pick[1]], &order[pick[2]]],
                &opts.mounts,
            )?;
            if !opts.armature {
                d.joint_armature_kgm2 = None;
                l.armature_kgm2 = [None; 3];
            }
            (d, l)
        } else {
            let none = MotorLoad {
                added_mass_kg: 0.0,
                total_mass_kg: robot.total_mass_kg,
                armature_kgm2: [None; 3],
            };
            (robot.clone(), none)
        };
        let mut req = base.clone();
        req.robot = Some(RobotSource::Inline(Box::new(design)));
        req.torque_limit_nm = Some(TorqueLimitChoice::Envelope);
        req.motor = None;
        [req.motor_hip, req.motor_knee, req.motor_ankle] = motors_now.clone().map(Some);
        let mut built = build_walker(&req, &mut Silent)?;
        if let Some(p) = tuned {
            built.walker = built.walker.with_params(p)?;
        }
        let f = run_free(&req, built, false)?;
        let kinds = kind_fits(
            &f.motor_check,
            &order,
            &pick,
            &tried,
            opts.max_saturated_share,
        );
        let failing: Vec<usize> = (0..3).filter(|&k| !kinds[k].holds).collect();
        let stop = f
            .run
            .fall
            .map(|x| x.0)
            .or(f.run.diverged.as_ref().map(|d| d.0));
        let completed = f.run.survived();
        let speed_ratio = speed_ratio_of(&f);
        let walks = completed && speed_ratio.is_some_and(|r| r >= opts.min_speed_ratio);
        history.push(FitRound {
            motors: motors_now.clone(),
            completed,
            stop_time_s: stop,
            holds: std::array::from_fn(|k| kinds[k].holds),
            speed_ratio,
            tuned_set: tuned.is_some(),
        });
        let mut outcome = None;
        if failing.is_empty() {
            outcome = Some(if walks {
                "every joint kind holds its motor on the design's own walk".to_string()
            } else if completed {
                format!(
                    "every motor holds, but the walk keeps only {:.2} of its reference's speed (< {:.2}): the set does not carry over to this design",
                    speed_ratio.unwrap_or(0.0),
                    opts.min_speed_ratio
                )
            } else {
                format!(
                    "the walk falls at {:.2} s with every motor holding: the controller, not the motors, fails this design",
                    stop.unwrap_or(f64::NAN)
                )
            });
        } else if let Some(&k) = failing.iter().find(|&&k| pick[k] + 1 >= order.len()) {
            let kf = &kinds[k];
            outcome = Some(match stop {
                // A walk that fell has no margins to give (its check reads inf / none).
                Some(t) if !completed => format!(
                    "no catalogue motor holds the {}: with the largest, {}, the walk falls at {t:.2} s",
                    KINDS[k], kf.motor
                ),
                _ => format!(
                    "no catalogue motor holds the {}: the largest, {}, leaves peak margin {:.2}, RMS margin {:.2}, envelope margin {}",
                    KINDS[k],
                    kf.motor,
                    kf.peak_margin,
                    kf.rms_margin,
                    kf.envelope_margin.map_or("-".into(), |m| format!("{m:.2}"))
                ),
            });
        } else if rounds >= MAX_ROUNDS {
            outcome = Some(format!("stopped after {MAX_ROUNDS} walks"));
        }
        let retune = tunings.len() < MAX_TUNINGS && !tunings.iter().any(|t| t.motors == motors_now);
        if let (Some(_), false, Some(b), true) = (&outcome, walks, opts.tune, retune) {
            // The loop would end on a fall (or a crawl): the set does not carry over to this
            // design with these motors. Re-tune it, warm from the set this walk ran, on these
            // motors; keep it only if it walks the design.
            let mut treq = req.clone();
            treq.tune_particles = Some(b.particles);
            treq.tune_iterations = Some(b.iterations);
            treq.tune_window_s = Some(b.window_s);
            treq.seed = b.seed;
            let t0 = Instant::now();
            // The walker that just walked (this design, these motors, the set it ran).
            let mut tb = f.built.clone();
            crate::walk::tune::tune_built(&treq, &mut tb, &mut Silent)?;
            let wall_s = t0.elapsed().as_secs_f64();
            let params = tb.walker.params;
            let cost = tb.tune_cost;
            let tf = run_free(&req, tb, false)?;
            let rescued =
                tf.run.survived() && speed_ratio_of(&tf).is_some_and(|r| r >= opts.min_speed_ratio);
            tunings.push(DesignTuning {
                round: rounds,
                motors: motors_now,
                wall_s,
                cost,
                rescued,
            });
            if rescued {
                // Walk these motors again on the tuned set (the next round).
                tuned = Some(params);
                for t in tried.iter_mut() {
                    t.pop();
                }
                continue;
            }
        }
        if let Some(outcome) = outcome {
            let motor_mass_kg = 2.0 * kinds.iter().filter_map(|k| k.mass_kg).sum::<f64>();
            let mut walk = f.summary();
            if let Some(o) = walk.as_object_mut() {
                o.remove("wall_s");
            }
            return Ok(MotorFit {
                all_hold: failing.is_empty() && walks,
                kinds,
                motor_mass_kg,
                rounds,
                walk_completed: completed,
                walk_stop_time_s: stop,
                speed_ratio,
                walk_ok: walks,
                walk,
                load,
                tunings,
                history,
                outcome,
            });
        }
        for k in failing {
            pick[k] += 1;
        }
    }
}

/// The walk's mean speed (after its settling time) over its reference's.
fn speed_ratio_of(f: &crate::walk::FreeWalk) -> Option<f64> {
    let v = f.run.metrics.speed_mps(f.run.settle_s)?;
    let r = f.built.walker.plant.target.reference().speed_mps();
    (r > 0.0 && v.is_finite()).then_some(v / r)
}

/// Per kind, the worse of its two joints (right `k`, left `k + 3`) on the walk's check.
fn kind_fits(
    check: &DutyReport,
    order: &[Motor],
    pick: &[usize; 3],
    tried: &[Vec<String>; 3],
    max_saturated_share: f64,
) -> Vec<KindFit> {
    (0..3)
        .map(|k| {
            let m = &order[pick[k]];
            let js = [&check.joints[k], &check.joints[k + 3]];
            let min = |f: &dyn Fn(usize) -> f64| f(0).min(f(1));
            let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { f64::INFINITY };
            let env = js.iter().filter_map(|j| j.envelope_margin).reduce(f64::min);
            let sat = js[0].saturated_share.max(js[1].saturated_share);
            KindFit {
                kind: KINDS[k],
                motor: m.name.clone(),
                holds: js.iter().all(|j| j.holds) && sat <= max_saturated_share,
                peak_margin: min(&|i| ratio(m.peak_nm, js[i].peak_nm)),
                rms_margin: min(&|i| ratio(m.rated_nm, js[i].rms_nm)),
                envelope_margin: env,
                saturated_share: sat,
                mass_kg: m.mass_kg,
                tried: tried[k].clone(),
            }
        })
        .collect()
}
