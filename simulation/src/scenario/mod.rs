//! Scenario files: which models, the task parameters over time, the controller and integrator
//! settings, the initial state and the duration of a simulated experiment (TOML).

mod file;
mod validate;

use std::path::{Path, PathBuf};

use controller::{BipedModel, ControllerConfig, DOF, TaskParameters};

use crate::error::ScenarioError;
use crate::robot::contact::ContactModel;
use crate::robot::floor::Floor;
use file::ScenarioFile;
use validate::Check;
pub use validate::MAX_INTEGRATOR_STEPS;

/// The default scenario: the experiment of paper sec. 6 (`scenarios/paper.toml`).
pub const PAPER: &str = include_str!("../../../scenarios/paper.toml");

/// Values given on the command line in place of the scenario file's: they pass the same
/// validation as the file's (an error names the flag).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// `--projection`: the operator's name.
    pub projection: Option<String>,
    /// `--rate`: the controller rate, Hz.
    pub rate: Option<f64>,
    /// `--substeps`: plant integrator steps per tick.
    pub substeps: Option<u32>,
    /// `--plant`: the plant type's name (`"rigid-foot"` or `"contact"`).
    pub plant_type: Option<String>,
    /// `--task-ramp`: the largest speed change per step, m/s (0: the paper's rule).
    pub task_ramp: Option<f64>,
}

impl Overrides {
    /// Writes the overrides into the raw file.
    fn apply(&self, raw: &mut ScenarioFile) {
        if let Some(p) = &self.projection {
            raw.projection = Some(p.clone());
        }
        if let Some(r) = self.rate {
            raw.rate = r;
        }
        if let Some(n) = self.substeps {
            raw.substeps = Some(n);
        }
        if let Some(p) = &self.plant_type {
            raw.plant_type = Some(p.clone());
        }
        if let Some(r) = self.task_ramp {
            raw.task_ramp = Some(r);
        }
    }

    /// The command-line flag that overrides `field`, if it was given.
    fn flag(&self, field: &str) -> Option<&'static str> {
        match field {
            "projection" if self.projection.is_some() => Some("--projection"),
            "rate" if self.rate.is_some() => Some("--rate"),
            "substeps" if self.substeps.is_some() => Some("--substeps"),
            "plant_type" if self.plant_type.is_some() => Some("--plant"),
            "task_ramp" if self.task_ramp.is_some() => Some("--task-ramp"),
            _ => None,
        }
    }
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
/// foot lands when it reaches the floor at rest. A step therefore ends once the swing foot's
/// lowest sole point is within `height` of the floor, at its planned end time if the swing
/// ankle is slower than `speed` then, or as soon as it is, but no later than `max_delay` after
/// the planned end: at the last controller tick not later than that (meanwhile eq. (5),
/// floored at Δt_min, holds every task coordinate on its end state, extrapolated along its
/// end velocity, and the pelvis runs on). A foot still above the floor then lands when it
/// reaches it, at most [`AIRBORNE_WAIT`] later (then wherever it is: the touch-down's sole
/// height is recorded). `max_delay = 0`, or one shorter than a tick, is the paper's rule for
/// a foot on the floor: the first tick at or after the planned end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchDownRule {
    /// Largest swing-ankle speed at which the foot lands, m/s.
    pub speed: f64,
    /// Longest extension of a step past its planned end, s (the foot lands at the last tick
    /// not later).
    pub max_delay: f64,
    /// Highest the swing foot's lowest sole point may be above the floor to land, m.
    pub height: f64,
}

/// How long past `max_delay` a swing foot still above the floor may take to reach it, s.
pub const AIRBORNE_WAIT: f64 = 0.1;

/// The simulated robot's body–floor interface.
#[derive(Debug, Clone, Copy, PartialEq)]
// one per scenario, copied with it: the floor profile's fixed capacity (no allocation in a
// run) outweighs the rigid foot's nothing
#[allow(clippy::large_enum_variant)]
pub enum PlantType {
    /// The paper's assumption: the stance foot welded flat to the floor (the fixed-stance
    /// model, [`crate::rkn_step`]), the legs exchanged by an impact map at touch-down.
    RigidFoot,
    /// The free biped ([`crate::FloatingPlant`]) whose heels and toes touch the floor through
    /// compliant contact forces.
    Contact(ContactPlant),
}

/// The contact plant of a scenario: the floor, the integrator step and what counts as a
/// touch-down and as a fall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPlant {
    /// The contact law of the floor (its friction coefficient is the floor's μ).
    pub law: ContactModel,
    /// The integrator step, s (the semi-implicit step, [`crate::FloatingPlant::step_semi_implicit`]).
    pub step: f64,
    /// The swing foot has landed once its floor force exceeds this, N.
    pub touch_down_force: f64,
    /// A stance foot turned further than this (about heel or toe) has tipped, rad.
    pub tip_angle: f64,
    /// A stance foot that slid further than this since it landed has slipped, m.
    pub slip: f64,
    /// No point of either foot on the floor for longer than this is a fall (the robot
    /// jumped), s.
    pub flight: f64,
    /// The floor's profile (level at 0 by default; `contact.floor`).
    pub floor: Floor,
}

impl ContactPlant {
    /// Integrator steps per controller tick at `rate` Hz: the step divides the tick.
    pub fn substeps(&self, rate: f64) -> u32 {
        (1.0 / (rate * self.step) - 1e-9).ceil().max(1.0) as u32
    }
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
    /// Plant integrator steps (Runge–Kutta–Nyström, [`crate::rkn_step`]) per
    /// controller tick.
    pub substeps: u32,
    /// The controller's settings.
    pub controller: ControllerConfig,
    /// With `true` a ZMP outside the footprint is recorded but the robot is assumed not to tip
    /// (the study of sec. 5); with `false` it ends the run as a fall.
    pub assume_no_tipping: bool,
    /// When the legs are exchanged.
    pub touch_down: TouchDownRule,
    /// The simulated robot's body–floor interface.
    pub plant_type: PlantType,
    /// What the controller measures of the plant (noise, delay).
    pub sensor: crate::run::SensorSettings,
    /// Pushes on the robot.
    pub pushes: Vec<crate::run::Push>,
    /// Whether the plant's actuators clip the torques to the model's T_max (default: on the
    /// contact plant, not on the rigid-foot plant).
    pub saturate_torques: bool,
    /// Initial joint angles, rad.
    pub initial: [f64; DOF],
    /// Initial joint rates, rad/s (zero but along a reference, [`Scenario::tracking`]).
    pub initial_rates: [f64; DOF],
    /// The reference the controller follows instead of the gait rules (`None`: the walk).
    pub tracking: Option<crate::reference::Tracking>,
    /// The phases, in order of start time; the first starts at 0.
    pub phases: Vec<Phase>,
    /// The file it was read from (for messages).
    pub source: PathBuf,
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn from_path(path: &Path) -> Result<Scenario, ScenarioError> {
        Scenario::from_path_with(path, &Overrides::default())
    }

    /// Reads a scenario file, applies `overrides` and validates the result.
    pub fn from_path_with(path: &Path, overrides: &Overrides) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Read {
            file: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Scenario::from_toml_with(&text, path, overrides)
    }

    /// The default scenario (the paper's experiment).
    pub fn paper() -> Scenario {
        Scenario::from_toml(PAPER, Path::new("scenarios/paper.toml"))
            .expect("the bundled scenario is valid (tested)")
    }

    /// Parses and validates a scenario from TOML text; `file` names it in messages.
    pub fn from_toml(text: &str, file: &Path) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml_with(text, file, &Overrides::default())
    }

    /// [`Scenario::from_toml`] with command-line `overrides` applied before validation.
    pub fn from_toml_with(
        text: &str,
        file: &Path,
        overrides: &Overrides,
    ) -> Result<Scenario, ScenarioError> {
        let mut raw: ScenarioFile = toml::from_str(text).map_err(|e| ScenarioError::Syntax {
            file: file.to_path_buf(),
            // toml's message names the line and column and shows the line
            message: e.to_string().trim_end().to_string(),
        })?;
        overrides.apply(&mut raw);
        Scenario::validate(&raw, file).map_err(|e| match e {
            ScenarioError::Invalid {
                file,
                field,
                value,
                reason,
            } => match overrides.flag(&field) {
                Some(flag) => ScenarioError::Override {
                    flag,
                    file,
                    field,
                    value,
                    reason,
                },
                None => ScenarioError::Invalid {
                    file,
                    field,
                    value,
                    reason,
                },
            },
            other => other,
        })
    }

    fn validate(raw: &ScenarioFile, file: &Path) -> Result<Scenario, ScenarioError> {
        let check = Check { file };
        let model = check.model("model", &raw.model)?;
        let plant = check.model("plant", raw.plant.as_deref().unwrap_or(&raw.model))?;
        let plant = check.plant_error(raw.plant_error.as_ref(), plant)?;
        let (duration, rate, substeps) = check.integrator(raw)?;
        let controller = check.controller(raw, model, rate)?;
        let touch_down = check.touch_down(raw)?;
        let plant_type = check.plant_type(raw, plant, &controller, rate, duration)?;
        let sensor = check.sensor(raw.sensor.as_ref(), rate)?;
        if controller.model_observer > 0.0 && !sensor.foot_force {
            // measured: without the reaction a trunk 5 % lighter than the model tips at the
            // start (the ZMP rows keep the model's ZMP, the robot's is further out)
            return Err(check.invalid(
                "model_observer",
                controller.model_observer.to_string(),
                "needs the feet's measured normal forces ([sensor] foot_force = true): the \
                 observer corrects the ZMP rows by the vertical reaction the model misses"
                    .into(),
            ));
        }
        if controller.push_off_handover && !sensor.foot_force {
            return Err(check.invalid(
                "push_off_handover",
                "true".into(),
                "needs the feet's measured normal forces ([sensor] foot_force = true): the \
                 trailing ankle keeps its push-off in proportion to the load its foot carries"
                    .into(),
            ));
        }
        if controller.mass_estimate > 0.0 && !sensor.foot_force {
            return Err(check.invalid(
                "mass_estimate",
                controller.mass_estimate.to_string(),
                "needs the feet's measured normal forces ([sensor] foot_force = true): the \
                 estimate reads the robot's mass from the vertical force its feet carry"
                    .into(),
            ));
        }
        let pushes = check.pushes(&raw.push, duration)?;
        if raw.phase.is_empty() {
            return Err(check.invalid(
                "phase",
                "[]".into(),
                "at least one [[phase]] is needed".into(),
            ));
        }
        let leg = model.parameters().leg_length();
        let mut phases: Vec<Phase> = Vec::with_capacity(raw.phase.len());
        for (i, p) in raw.phase.iter().enumerate() {
            let previous = phases.last().map(|p| p.start);
            let (start, task) = check.phase(i, p, previous, duration, leg)?;
            phases.push(Phase { start, task });
        }
        Ok(Scenario {
            model,
            plant,
            duration,
            rate,
            substeps,
            controller,
            assume_no_tipping: raw.assume_no_tipping.unwrap_or(false),
            touch_down,
            plant_type,
            sensor,
            pushes,
            saturate_torques: raw
                .saturate_torques
                .unwrap_or(matches!(plant_type, PlantType::Contact(_))),
            initial: check.initial(&raw.initial, model)?,
            initial_rates: [0.0; DOF],
            tracking: None,
            phases,
            source: file.to_path_buf(),
        })
    }

    /// The number of controller ticks after the first (the run has `ticks() + 1` records).
    pub fn ticks(&self) -> usize {
        (self.duration * self.rate).round() as usize
    }

    /// The floor the plant stands on: the contact plant's profile, or the level floor of the
    /// rigid foot (the model's).
    pub fn floor(&self) -> &Floor {
        match &self.plant_type {
            PlantType::Contact(c) => &c.floor,
            PlantType::RigidFoot => &crate::robot::floor::LEVEL,
        }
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
