//! The summary of a run (`summary.json`): per phase the commanded and measured speeds, the ZMP
//! range, how often the projection acted and the largest torques; over the run the touch-down
//! speeds, whether the robot fell, and the final rest state.

use serde::Serialize;

use super::run::{Outcome, Run};
use super::scenario::Scenario;
use crate::model::DOF;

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
    /// Mean pelvis vx over the whole steps after the first (settling) step, m/s (null if none).
    pub mean_pelvis_vx: Option<f64>,
    /// Mean CM vx over the same steps, m/s.
    pub mean_cm_vx: Option<f64>,
    /// Smallest ZMP x in the phase, m.
    pub zmp_min: f64,
    /// Largest ZMP x in the phase, m.
    pub zmp_max: f64,
    /// Fraction of ticks in which the projection acted.
    pub projection_active: f64,
    /// Largest |T| per joint, N m.
    pub max_abs_torque: [f64; DOF],
}

/// How the run ended.
#[derive(Debug, Clone, Serialize)]
pub struct FallSummary {
    /// Whether the robot fell (or the simulation failed).
    pub fell: bool,
    /// Time of the fall, s.
    pub t: Option<f64>,
    /// Why.
    pub reason: Option<String>,
    /// Joint angles then, rad.
    pub q: Option<[f64; DOF]>,
    /// Joint rates then, rad/s.
    pub w: Option<[f64; DOF]>,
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
    /// Largest |ω̇_i| over the last 0.1 s (by differences of ω), rad/s².
    pub final_max_abs_dw: f64,
}

impl Summary {
    /// Summarises `run` of `scenario`.
    pub fn new(scenario: &Scenario, run: &Run) -> Summary {
        let r = &run.records;
        let mut phases = Vec::new();
        for (i, p) in scenario.phases.iter().enumerate() {
            let rows: Vec<_> = r.iter().filter(|x| x.phase == i).collect();
            let mut steps: Vec<usize> = rows.iter().map(|x| x.step).collect();
            steps.dedup();
            // whole steps after the first: those that ended in a touch-down
            let complete: Vec<usize> = steps
                .iter()
                .skip(1)
                .copied()
                .filter(|s| run.touch_downs.iter().any(|t| t.step == *s))
                .collect();
            let settled: Vec<_> = rows.iter().filter(|x| complete.contains(&x.step)).collect();
            let mean = |f: &dyn Fn(&super::run::Record) -> f64| {
                (!settled.is_empty())
                    .then(|| settled.iter().map(|x| f(x)).sum::<f64>() / settled.len() as f64)
            };
            let mut max_t = [0.0f64; DOF];
            for x in &rows {
                for j in 0..DOF {
                    max_t[j] = max_t[j].max(x.torques[j].abs());
                }
            }
            let zmps = rows.iter().map(|x| x.zmp_x).filter(|z| z.is_finite());
            phases.push(PhaseSummary {
                phase: i,
                step: p.task.step_size,
                speed: p.task.speed,
                steps: steps.len(),
                mean_pelvis_vx: mean(&|x| x.pelvis[2]),
                mean_cm_vx: mean(&|x| x.cm[2]),
                zmp_min: zmps.clone().fold(f64::INFINITY, f64::min),
                zmp_max: zmps.fold(f64::NEG_INFINITY, f64::max),
                projection_active: rows.iter().filter(|x| x.projection != 0).count() as f64
                    / rows.len().max(1) as f64,
                max_abs_torque: max_t,
            });
        }
        let fell = match &run.outcome {
            Outcome::Completed => FallSummary {
                fell: false,
                t: None,
                reason: None,
                q: None,
                w: None,
            },
            Outcome::Fell { t, reason, state } => FallSummary {
                fell: true,
                t: Some(*t),
                reason: Some(reason.clone()),
                q: Some(state.q),
                w: Some(state.w),
            },
        };
        let last = r.last();
        let dt = 1.0 / scenario.rate;
        let window = ((0.1 / dt).round() as usize).min(r.len().saturating_sub(1));
        let mut final_dw: f64 = 0.0;
        for pair in r[r.len() - window - 1..].windows(2) {
            for j in 0..DOF {
                final_dw = final_dw.max(((pair[1].w[j] - pair[0].w[j]) / dt).abs());
            }
        }
        let tds = &run.touch_downs;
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
                .angle(scenario.model, scenario.phases[0].task.pelvis_height),
            equilibrium_trunk_angle: crate::blocks::geometric_parameters::equilibrium_trunk_angle(
                scenario.model,
                scenario.phases[0].task.pelvis_height,
            ),
            phases,
            touch_downs: tds.len(),
            max_touch_down_speed: tds.iter().map(|t| t.touch_down.speed()).fold(0.0, f64::max),
            max_touch_down_foot_angle: tds
                .iter()
                .map(|t| t.touch_down.foot_angle.abs())
                .fold(0.0, f64::max),
            impact_energy_loss: tds.iter().map(|t| t.touch_down.energy_loss).sum(),
            ik_damped_ticks: r.iter().filter(|x| x.ik_damped).count(),
            fell,
            final_zmp_cm_distance: last.map_or(f64::NAN, |x| (x.zmp_x - x.cm[0]).abs()),
            final_max_abs_w: last.map_or(f64::NAN, |x| {
                x.w.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
            }),
            final_max_abs_dw: final_dw,
        }
    }

    /// A short human-readable account.
    pub fn text(&self) -> String {
        let mut s = format!(
            "scenario {} — model {}, plant {}, projection {}, {} Hz, {:.2} s simulated\n",
            self.scenario, self.model, self.plant, self.projection, self.rate, self.simulated_time
        );
        s += &format!(
            "trunk end angle {:.4} rad; this model's static-equilibrium angle (sec. 5) {} rad; \
             the paper's: 0.23 rad\n",
            self.trunk_angle,
            self.equilibrium_trunk_angle
                .map_or("none".into(), |a| format!("{a:.4}"))
        );
        for p in &self.phases {
            let f = |v: Option<f64>| v.map_or("  —  ".into(), |v| format!("{v:.3}"));
            s += &format!(
                "phase {}: step {} m at {} m/s, {} steps: mean vx pelvis {} CM {} m/s; \
                 ZMP [{:.4}, {:.4}] m; projection active {:.1} %; max |T| {:.0} N m\n",
                p.phase,
                p.step,
                p.speed,
                p.steps,
                f(p.mean_pelvis_vx),
                f(p.mean_cm_vx),
                p.zmp_min,
                p.zmp_max,
                100.0 * p.projection_active,
                p.max_abs_torque.iter().fold(0.0f64, |a, &b| a.max(b)),
            );
        }
        s += &format!(
            "{} touch-downs, largest swing-foot speed {:.2e} m/s; impacts lost {:.3} J\n",
            self.touch_downs, self.max_touch_down_speed, self.impact_energy_loss
        );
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
            "at the end: |zmp_x - cm_x| = {:.2e} m, max |ω| = {:.2e} rad/s, max |ω̇| = {:.2e} rad/s²\n",
            self.final_zmp_cm_distance, self.final_max_abs_w, self.final_max_abs_dw
        );
        s
    }
}
