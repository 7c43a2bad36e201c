//! Scenario files: which models, the task parameters over time, the controller and integrator
//! settings, the initial state and the duration of a simulated experiment (TOML).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::blocks::geometric_parameters::{TaskParameters, TrunkRule, standing_pose};
use crate::blocks::nonlinear_ctrl::Projection;
use crate::controller::ControllerConfig;
use crate::error::ScenarioError;
use crate::model::{BipedModel, DOF};
use crate::models;

/// The default scenario: the experiment of paper sec. 6 (`scenarios/paper.toml`).
pub const PAPER: &str = include_str!("../../../scenarios/paper.toml");

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    model: String,
    plant: Option<String>,
    duration: f64,
    rate: f64,
    substeps: Option<u32>,
    projection: Option<String>,
    dt_min: Option<f64>,
    zmp_margin: Option<f64>,
    ik_epsilon: Option<f64>,
    trunk: Option<toml::Value>,
    assume_no_tipping: Option<bool>,
    touch_down_speed: Option<f64>,
    touch_down_max_delay: Option<f64>,
    initial: InitialFile,
    phase: Vec<PhaseFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InitialFile {
    pelvis_x: f64,
    pelvis_y: f64,
    trunk: f64,
    swing_x: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PhaseFile {
    start: f64,
    step: f64,
    speed: f64,
    pelvis_height: f64,
    swing_height: Option<f64>,
}

/// One phase: task parameters commanded from `start` on (they take effect at the next step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase {
    /// Time from which these parameters are commanded, s.
    pub start: f64,
    /// The task parameters.
    pub task: TaskParameters,
}

/// When the legs are exchanged. The paper exchanges them at the planned end of the step; a real
/// foot lands when it reaches the floor at rest. A step therefore ends at its planned end time
/// if the swing ankle is slower than `speed` then, or as soon as it is, but no later than
/// `max_delay` after the planned end (meanwhile eq. (5), floored at Δt_min, holds every task
/// coordinate on its end state, extrapolated along its end velocity). `max_delay = 0` is the
/// paper's rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchDownRule {
    /// Largest swing-ankle speed at which the foot lands, m/s.
    pub speed: f64,
    /// Longest extension of a step past its planned end, s.
    pub max_delay: f64,
}

/// A validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The controller's nominal model.
    pub model: &'static dyn BipedModel,
    /// The simulated robot's model.
    pub plant: &'static dyn BipedModel,
    /// Simulated time, s.
    pub duration: f64,
    /// Controller rate, Hz (torques held between ticks).
    pub rate: f64,
    /// Plant integrator steps (Runge–Kutta–Nyström, [`crate::robot::plant::rkn_step`]) per
    /// controller tick.
    pub substeps: u32,
    /// The controller's settings.
    pub controller: ControllerConfig,
    /// With `true` a ZMP outside the footprint is recorded but the robot is assumed not to tip
    /// (the study of sec. 5); with `false` it ends the run as a fall.
    pub assume_no_tipping: bool,
    /// When the legs are exchanged.
    pub touch_down: TouchDownRule,
    /// Initial joint angles (velocities are zero), rad.
    pub initial: [f64; DOF],
    /// The phases, in order of start time; the first starts at 0.
    pub phases: Vec<Phase>,
    /// The file it was read from (for messages).
    pub source: PathBuf,
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn from_path(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Read {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Scenario::from_toml(&text, path)
    }

    /// The default scenario (the paper's experiment).
    pub fn paper() -> Scenario {
        Scenario::from_toml(PAPER, Path::new("scenarios/paper.toml"))
            .expect("the bundled scenario is valid (tested)")
    }

    /// Parses and validates a scenario from TOML text; `file` names it in messages.
    pub fn from_toml(text: &str, file: &Path) -> Result<Scenario, ScenarioError> {
        let raw: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError::Syntax {
            file: file.to_path_buf(),
            message: describe_toml_error(text, &e),
        })?;
        let invalid = |field: &str, value: String, reason: String| ScenarioError::Invalid {
            file: file.to_path_buf(),
            field: field.into(),
            value,
            reason,
        };
        let known = || models::names().collect::<Vec<_>>().join(", ");
        let model = models::by_name(&raw.model).ok_or_else(|| {
            invalid(
                "model",
                format!("{:?}", raw.model),
                format!("no such model; the generated models are: {}", known()),
            )
        })?;
        let plant_name = raw.plant.clone().unwrap_or_else(|| raw.model.clone());
        let plant = models::by_name(&plant_name).ok_or_else(|| {
            invalid(
                "plant",
                format!("{plant_name:?}"),
                format!("no such model; the generated models are: {}", known()),
            )
        })?;
        let number = |field: &str, v: f64, lo: f64, hi: f64, what: &str| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(v)
            } else {
                Err(invalid(field, v.to_string(), what.to_string()))
            }
        };
        let duration = number(
            "duration",
            raw.duration,
            1e-3,
            3600.0,
            "must be a time in s between 0.001 and 3600",
        )?;
        let rate = number(
            "rate",
            raw.rate,
            50.0,
            1e6,
            "must be a controller rate in Hz between 50 and 1e6",
        )?;
        let substeps = raw.substeps.unwrap_or(4);
        if !(1..=1000).contains(&substeps) {
            return Err(invalid(
                "substeps",
                substeps.to_string(),
                "must be a whole number of integrator steps per tick, 1 to 1000".into(),
            ));
        }
        let h = 1.0 / (rate * substeps as f64);
        if h > 2e-3 {
            return Err(invalid(
                "substeps",
                substeps.to_string(),
                format!(
                    "an integrator step of {:.3} ms is too coarse for the plant integrator on this model; \
                     use rate × substeps ≥ 500 Hz",
                    h * 1e3
                ),
            ));
        }
        let projection = match &raw.projection {
            None => Projection::Perpendicular,
            Some(name) => Projection::from_name(name).ok_or_else(|| {
                invalid(
                    "projection",
                    format!("{name:?}"),
                    "must be one of \"perpendicular\", \"scale\", \"single\", \"swing-protected\", \"off\"".into(),
                )
            })?,
        };
        let defaults = ControllerConfig::default();
        let dt_min = number(
            "dt_min",
            raw.dt_min.unwrap_or(defaults.dt_min),
            1e-4,
            1.0,
            "must be a time in s between 1e-4 and 1",
        )?;
        let zmp_margin = number(
            "zmp_margin",
            raw.zmp_margin.unwrap_or(defaults.zmp_margin),
            0.0,
            0.05,
            "must be a distance in m between 0 and 0.05",
        )?;
        let ik_epsilon = number(
            "ik_epsilon",
            raw.ik_epsilon.unwrap_or(defaults.ik_epsilon),
            1e-6,
            0.5,
            "must be a singular-value threshold in m between 1e-6 and 0.5",
        )?;
        let trunk = match &raw.trunk {
            None => TrunkRule::Equilibrium,
            Some(toml::Value::String(s)) if s == "equilibrium" => TrunkRule::Equilibrium,
            Some(toml::Value::Float(a)) => TrunkRule::Fixed(number(
                "trunk",
                *a,
                -1.0,
                1.0,
                "must be \"equilibrium\" or an angle in rad between -1 and 1",
            )?),
            Some(other) => {
                return Err(invalid(
                    "trunk",
                    other.to_string(),
                    "must be \"equilibrium\" or an angle in rad (a float, e.g. 0.23)".into(),
                ));
            }
        };
        let touch_down = TouchDownRule {
            speed: number(
                "touch_down_speed",
                raw.touch_down_speed.unwrap_or(0.005),
                0.0,
                10.0,
                "must be a speed in m/s between 0 and 10",
            )?,
            max_delay: number(
                "touch_down_max_delay",
                raw.touch_down_max_delay.unwrap_or(0.0),
                0.0,
                0.5,
                "must be a time in s between 0 (the paper's rule) and 0.5",
            )?,
        };
        let mp = model.parameters();
        if (mp.footprint_max - mp.footprint_min) <= 2.0 * zmp_margin {
            return Err(invalid(
                "zmp_margin",
                zmp_margin.to_string(),
                "leaves no room in the footprint".into(),
            ));
        }
        let leg = mp.leg_length();
        if raw.phase.is_empty() {
            return Err(invalid(
                "phase",
                "[]".into(),
                "at least one [[phase]] is needed".into(),
            ));
        }
        let mut phases = Vec::with_capacity(raw.phase.len());
        for (i, p) in raw.phase.iter().enumerate() {
            let f = |name: &str| format!("phase[{i}].{name}");
            let start = number(
                &f("start"),
                p.start,
                0.0,
                duration,
                "must lie within the run",
            )?;
            if i == 0 && start != 0.0 {
                return Err(invalid(
                    &f("start"),
                    start.to_string(),
                    "the first phase must start at 0".into(),
                ));
            }
            if let Some(prev) = phases.last().map(|p: &Phase| p.start)
                && start <= prev
            {
                return Err(invalid(
                    &f("start"),
                    start.to_string(),
                    format!("phases must be in increasing order of start (previous: {prev})"),
                ));
            }
            let speed = number(
                &f("speed"),
                p.speed,
                0.0,
                5.0,
                "must be a speed in m/s, 0 to 5",
            )?;
            let step = number(
                &f("step"),
                p.step,
                0.0,
                2.0 * leg,
                "must be a step size in m ≥ 0",
            )?;
            let height = number(
                &f("pelvis_height"),
                p.pelvis_height,
                0.3 * leg,
                leg,
                &format!(
                    "must be a pelvis height in m between {:.3} and the leg length {leg}",
                    0.3 * leg
                ),
            )?;
            if height >= 0.999 * leg {
                return Err(invalid(
                    &f("pelvis_height"),
                    height.to_string(),
                    format!(
                        "the legs ({leg} m) would have to be straight; use less than {:.3}",
                        0.999 * leg
                    ),
                ));
            }
            let reach = ((step / 2.0).powi(2) + height * height).sqrt();
            if reach >= 0.999 * leg {
                return Err(invalid(
                    &f("step"),
                    step.to_string(),
                    format!(
                        "the legs cannot reach: at the end of a step the hip would be {reach:.3} m \
                         from each ankle (step/2 ahead of one, behind the other, at height \
                         {height}), but a leg is {leg} m long; the largest step at this height is \
                         {:.3} m",
                        2.0 * ((0.999 * leg).powi(2) - height * height).sqrt()
                    ),
                ));
            }
            if (step > 0.0) != (speed > 0.0) {
                return Err(invalid(
                    &f("speed"),
                    speed.to_string(),
                    "step and speed must both be zero (stop) or both be positive".into(),
                ));
            }
            if step > 0.0 && !(0.2..=5.0).contains(&(step / speed)) {
                return Err(invalid(
                    &f("speed"),
                    speed.to_string(),
                    format!(
                        "the step duration step/speed = {:.3} s must be between 0.2 and 5 s",
                        step / speed
                    ),
                ));
            }
            let swing_height = number(
                &f("swing_height"),
                p.swing_height.unwrap_or(0.0),
                0.0,
                0.3 * leg,
                "must be a height in m between 0 and 0.3 × leg length",
            )?;
            phases.push(Phase {
                start,
                task: TaskParameters {
                    step_size: step,
                    speed,
                    pelvis_height: height,
                    swing_height,
                },
            });
        }
        let init = &raw.initial;
        let initial_swing = init.swing_x.unwrap_or(0.0);
        for (field, v) in [
            ("initial.pelvis_x", init.pelvis_x),
            ("initial.pelvis_y", init.pelvis_y),
            ("initial.trunk", init.trunk),
            ("initial.swing_x", initial_swing),
        ] {
            number(
                field,
                v,
                -2.0 * leg,
                2.0 * leg,
                "must be a finite position (m) or angle (rad)",
            )?;
        }
        let initial = standing_pose(
            model,
            [init.pelvis_x, init.pelvis_y],
            init.trunk,
            initial_swing,
        )
        .ok_or_else(|| {
            invalid(
                "initial",
                format!(
                    "pelvis ({}, {}), swing ankle x {}",
                    init.pelvis_x, init.pelvis_y, initial_swing
                ),
                format!("the legs ({leg} m) cannot reach this pose"),
            )
        })?;
        Ok(Scenario {
            model,
            plant,
            duration,
            rate,
            substeps,
            controller: ControllerConfig {
                projection,
                dt_min,
                ik_epsilon,
                zmp_margin,
                trunk,
            },
            assume_no_tipping: raw.assume_no_tipping.unwrap_or(false),
            touch_down,
            initial,
            phases,
            source: file.to_path_buf(),
        })
    }

    /// The task parameters commanded at time `t`.
    pub fn task_at(&self, t: f64) -> TaskParameters {
        self.phases
            .iter()
            .rev()
            .find(|p| p.start <= t + 1e-12)
            .unwrap_or(&self.phases[0])
            .task
    }

    /// The index of the phase commanded at time `t`.
    pub fn phase_at(&self, t: f64) -> usize {
        self.phases
            .iter()
            .rposition(|p| p.start <= t + 1e-12)
            .unwrap_or(0)
    }
}

/// Formats a TOML error as `line L, column C: message`.
pub fn describe_toml_error(text: &str, e: &toml::de::Error) -> String {
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
            format!("line {line}, column {column}: {}", e.message())
        }
        None => e.message().to_string(),
    }
}
