//! The summary of a run (`summary.json`): per phase the commanded and measured speeds, the ZMP
//! range, how often the projection acted and the largest torques; over the run the touch-down
//! speeds, whether the robot fell, and the final rest state.

use serde::Serialize;

mod feet;
mod limits;
mod statistics;
mod tracking;

pub use feet::FeetSummary;
pub use limits::{LimitSummary, LimitTicks};
pub use statistics::{Last, PhaseStatistics, Statistics};
pub use tracking::{DEVIATION, MAX_DEVIATIONS, TrackingStatistics, TrackingSummary};

use controller::{DOF, equilibrium_trunk_angle};

use crate::run::{Outcome, Run};
use crate::scenario::{Phase, PlantType, Scenario};

/// Summary of one phase of the scenario.
#[derive(Debug, Clone, Serialize)]
pub struct PhaseSummary {
    /// Phase index.
    pub phase: usize,
    /// Commanded step size, m.
    pub step: f64,
    /// Commanded speed, m/s.
    pub speed: f64,
    /// Steps walked with this phase's parameters.
    pub steps: usize,
    /// Mean pelvis vx over the whole steps after the first (settling) step that were planned
    /// for the phase's speed (not on a task ramp toward it) and not capture steps, m/s (null
    /// if none).
    pub mean_pelvis_vx: Option<f64>,
    /// Mean CM vx over the same steps, m/s.
    pub mean_cm_vx: Option<f64>,
    /// Smallest ZMP x in the phase at the ticks, m.
    pub zmp_min: f64,
    /// Largest ZMP x in the phase at the ticks, m.
    pub zmp_max: f64,
    /// ZMP range in the phase over every integrator stage (between ticks, torques held), m.
    pub zmp_between: [f64; 2],
    /// Smallest vertical ground reaction in the phase, N.
    pub vertical_min: f64,
    /// Fraction of ticks in which the projection acted.
    pub projection_active: f64,
    /// Steps that became capture steps (the foot aimed at the capture point).
    pub capture_steps: usize,
    /// Largest |T| per joint, N m.
    pub max_abs_torque: [f64; DOF],
}

impl PhaseSummary {
    fn new(phase: usize, p: &Phase, s: &PhaseStatistics) -> PhaseSummary {
        PhaseSummary {
            phase,
            step: p.task.step_size,
            speed: p.task.speed,
            steps: s.steps,
            mean_pelvis_vx: s.mean_pelvis_vx(),
            mean_cm_vx: s.mean_cm_vx(),
            zmp_min: s.zmp[0],
            zmp_max: s.zmp[1],
            zmp_between: s.zmp_between,
            vertical_min: s.fy_min,
            projection_active: s.projected as f64 / s.records.max(1) as f64,
            capture_steps: s.capture_steps,
            max_abs_torque: s.max_abs_torque,
        }
    }
}

/// How the run ended.
#[derive(Debug, Clone, Serialize)]
pub struct FallSummary {
    /// Whether the robot fell (or the simulation failed).
    pub fell: bool,
    /// The kind of fall ([`crate::Fall::kind`]).
    pub kind: Option<&'static str>,
    /// Time of the fall, s.
    pub t: Option<f64>,
    /// Why.
    pub reason: Option<String>,
    /// Joint angles then, rad.
    pub q: Option<[f64; DOF]>,
    /// Joint rates then, rad/s.
    pub w: Option<[f64; DOF]>,
}

impl FallSummary {
    fn new(outcome: &Outcome) -> FallSummary {
        match outcome {
            Outcome::Completed => FallSummary {
                fell: false,
                kind: None,
                t: None,
                reason: None,
                q: None,
                w: None,
            },
            Outcome::Fell { t, fall, state } => FallSummary {
                fell: true,
                kind: Some(fall.kind()),
                t: Some(*t),
                reason: Some(fall.to_string()),
                q: Some(state.q),
                w: Some(state.w),
            },
        }
    }
}

/// The whole summary.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// The scenario file.
    pub scenario: String,
    /// The controller's model.
    pub model: String,
    /// The simulated robot's model.
    pub plant: String,
    /// The projection operator.
    pub projection: String,
    /// Controller rate, Hz.
    pub rate: f64,
    /// Simulated time reached, s.
    pub simulated_time: f64,
    /// Trunk end angle used by the controller at the first phase's pelvis height, rad (the paper
    /// reports 0.23 for its figure).
    pub trunk_angle: f64,
    /// Sec. 5's static-equilibrium trunk angle of the controller's model at the first phase's
    /// pelvis height, rad (pelvis above the ankle, feet side by side, CM above the ankle).
    pub equilibrium_trunk_angle: Option<f64>,
    /// Per phase.
    pub phases: Vec<PhaseSummary>,
    /// Number of touch-downs.
    pub touch_downs: usize,
    /// Largest swing-ankle speed at touch-down, m/s.
    pub max_touch_down_speed: f64,
    /// Largest |foot angle| at touch-down, rad.
    pub max_touch_down_foot_angle: f64,
    /// Largest |height| of the landing foot's lowest sole point just before touch-down, m.
    pub max_touch_down_height: f64,
    /// Energy lost in all impacts, J.
    pub impact_energy_loss: f64,
    /// Ticks in which the acceleration solve was damped.
    pub ik_damped_ticks: usize,
    /// Fall or failure.
    pub fell: FallSummary,
    /// |zmp_x - cm_x| at the last tick, m.
    pub final_zmp_cm_distance: f64,
    /// Largest |ω_i| at the last tick, rad/s.
    pub final_max_abs_w: f64,
    /// Largest |ω̇_i| over the last 0.1 s of the scheduled run (by differences of ω), rad/s²
    /// (null when the run fell before).
    pub final_max_abs_dw: Option<f64>,
    /// How close the run came to the robot's limits (knees, torques, floor, friction).
    pub limits: LimitSummary,
    /// The simulated robot's body–floor interface: "rigid-foot" or "contact".
    pub plant_type: String,
    /// The feet on the floor (stance-foot rotation and slip, lowest points, floor force).
    pub feet: FeetSummary,
    /// Largest floor force on a landing foot in the 0.1 s after it landed, N (the contact
    /// plant; null on the rigid-foot plant, whose impacts are impulses).
    pub max_touch_down_force: Option<f64>,
    /// How closely the run followed its reference (`biped track`; null for a walk).
    pub tracking: Option<TrackingSummary>,
}

impl Summary {
    /// Summarises `run` of `scenario` from the statistics `stats` of its records (a
    /// [`Statistics`] that observed the run).
    pub fn new(scenario: &Scenario, run: &Run, stats: &Statistics) -> Summary {
        let phases = scenario
            .phases
            .iter()
            .zip(stats.phases())
            .enumerate()
            .map(|(i, (p, s))| PhaseSummary::new(i, p, s))
            .collect();
        let last = stats.last();
        let tds = &run.touch_downs;
        let first_height = scenario.phases[0].task.pelvis_height;
        Summary {
            scenario: scenario.source.display().to_string(),
            model: scenario.model.parameters().name.into(),
            plant: scenario.plant.parameters().name.into(),
            projection: scenario.controller.projection.name().into(),
            rate: scenario.rate,
            simulated_time: last.map_or(0.0, |x| x.t),
            trunk_angle: scenario
                .controller
                .trunk
                .angle(scenario.model, first_height),
            equilibrium_trunk_angle: equilibrium_trunk_angle(scenario.model, first_height),
            phases,
            touch_downs: tds.len(),
            max_touch_down_speed: tds.iter().map(|t| t.touch_down.speed()).fold(0.0, f64::max),
            max_touch_down_foot_angle: tds
                .iter()
                .map(|t| t.touch_down.foot_angle.abs())
                .fold(0.0, f64::max),
            max_touch_down_height: tds.iter().map(|t| t.sole_height.abs()).fold(0.0, f64::max),
            impact_energy_loss: tds.iter().map(|t| t.touch_down.energy_loss).sum(),
            ik_damped_ticks: stats.ik_damped(),
            fell: FallSummary::new(&run.outcome),
            final_zmp_cm_distance: last.map_or(f64::NAN, |x| (x.zmp_x - x.cm_x).abs()),
            final_max_abs_w: last.map_or(f64::NAN, |x| {
                x.w.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
            }),
            final_max_abs_dw: stats.final_max_abs_dw(),
            limits: *stats.limits(),
            plant_type: match scenario.plant_type {
                PlantType::RigidFoot => "rigid-foot",
                PlantType::Contact(_) => "contact",
            }
            .into(),
            feet: *stats.feet(),
            max_touch_down_force: tds.iter().filter_map(|t| t.peak_force).reduce(f64::max),
            tracking: stats.tracking(),
        }
    }

    /// A short human-readable account.
    pub fn text(&self) -> String {
        let mut s = format!(
            "scenario {} — model {}, plant {} ({}), projection {}, {} Hz, {:.2} s simulated\n",
            self.scenario,
            self.model,
            self.plant,
            self.plant_type,
            self.projection,
            self.rate,
            self.simulated_time
        );
        s += &format!(
            "trunk end angle {:.4} rad; this model's static-equilibrium angle (sec. 5) {} rad; \
             the paper's: 0.23 rad\n",
            self.trunk_angle,
            self.equilibrium_trunk_angle
                .map_or("none".into(), |a| format!("{a:.4}"))
        );
        // on the contact plant the run's ZMP is the contact forces' centre of pressure, in
        // double support between the feet
        let (zmp, between) = if self.plant_type == "contact" {
            ("CoP", "integrator steps")
        } else {
            ("ZMP", "ticks")
        };
        for p in &self.phases {
            let f = |v: Option<f64>| v.map_or("  —  ".into(), |v| format!("{v:.3}"));
            let label = match self.tracking {
                // along a reference the gait's task parameters are not used
                Some(_) => "along the reference".to_string(),
                None => format!("phase {}: step {} m at {} m/s", p.phase, p.step, p.speed),
            };
            s += &format!(
                "{label}, {} steps{}: mean vx pelvis {} CM {} m/s; \
                 {zmp} [{:.4}, {:.4}] m ([{:.4}, {:.4}] between {between}); projection active \
                 {:.1} %; max |T| {:.0} N m\n",
                p.steps,
                match p.capture_steps {
                    0 => String::new(),
                    n => format!(" ({n} capture steps)"),
                },
                f(p.mean_pelvis_vx),
                f(p.mean_cm_vx),
                p.zmp_min,
                p.zmp_max,
                p.zmp_between[0],
                p.zmp_between[1],
                100.0 * p.projection_active,
                p.max_abs_torque.iter().fold(0.0f64, |a, &b| a.max(b)),
            );
        }
        s += &format!(
            "{} touch-downs, largest swing-foot speed {:.2e} m/s and sole height {:.2e} m; \
             impacts lost {:.3} J\n",
            self.touch_downs,
            self.max_touch_down_speed,
            self.max_touch_down_height,
            self.impact_energy_loss
        );
        let l = &self.limits;
        s += &format!(
            "limits: knees at least {:.3} / {:.3} m in front of the ankle–hip line (flexion \
             {:.3} / {:.3} rad, limit {:.3}); |T|/T_max ≤ {:.3}; F_y ≥ {:.0} N; |F_x|/F_y ≤ \
             {:.3}; swing sole ≥ {:.2e} m; rows active in {} / {} / {} / {} ticks (contact / \
             friction / torques / kinematics), given up in {}\n",
            l.min_knee_offset[0],
            l.min_knee_offset[1],
            l.min_knee_flexion[0],
            l.min_knee_flexion[1],
            l.knee_limit,
            l.max_torque_ratio,
            l.min_vertical,
            l.max_friction_ratio,
            l.lowest_swing_sole,
            l.ticks_at_limit.contact,
            l.ticks_at_limit.friction,
            l.ticks_at_limit.torques,
            l.ticks_at_limit.kinematics,
            l.relaxed_ticks
        );
        if let Some(force) = self.max_touch_down_force {
            let f = &self.feet;
            s += &format!(
                "feet: stance foot turned ≤ {:.2} mrad ({:.2} mrad in single support), slid ≤ \
                 {:.2} mm; swinging foot ≥ {:.2} mm, lowest point {:.2} mm; floor force ≤ {:.0} \
                 N, landing ≤ {force:.0} N\n",
                1e3 * f.max_foot_rotation,
                1e3 * f.max_foot_rotation_single_support,
                1e3 * f.max_slip,
                1e3 * f.lowest_swinging,
                1e3 * f.lowest_point,
                f.max_floor_force,
            );
        }
        if let Some(t) = &self.tracking {
            s += &t.text();
        }
        match &self.fell.reason {
            Some(r) => {
                s += &format!(
                    "FELL at t = {:.3} s: {r}\n",
                    self.fell.t.unwrap_or(f64::NAN)
                )
            }
            None => s += "did not fall\n",
        }
        s += &format!(
            "at the end: |zmp_x - cm_x| = {:.2e} m, max |ω| = {:.2e} rad/s, max |ω̇| = {} rad/s²\n",
            self.final_zmp_cm_distance,
            self.final_max_abs_w,
            self.final_max_abs_dw
                .map_or("—".into(), |v| format!("{v:.2e}"))
        );
        s
    }
}
