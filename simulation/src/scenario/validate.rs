//! Validation of a scenario file, one function per section: every value is checked, and an
//! error names the file, the field and the value.

use std::path::Path;

use controller::{
    BipedModel, CaptureStep, ConstraintConfig, ControllerConfig, DOF, MassDistribution, Projection,
    TaskChange, TaskParameters, TrunkRule, Weighting, models, standing_pose,
};

use super::file::{
    ConstraintsFile, ContactFile, InitialFile, PhaseFile, PlantErrorFile, PushFile, ScenarioFile,
    SensorFile,
};
use super::{ContactPlant, PlantType, TouchDownRule};
use crate::error::ScenarioError;
use crate::robot::contact::{ContactModel, FrictionLaw};
use crate::robot::floor::{Floor, FloorError};
use crate::robot::perturbed::{BodyFactors, MAX_PERTURBED_MODELS, MassError, PerturbedModel};
use crate::run::{ANGLE_FILTER, MAX_DELAY, Push, PushPoint, RATE_FILTER, SensorSettings};

/// The stiffest barrier rate a scenario may ask for, 1/s (sampled barriers tend to the
/// dead-beat gains 1/T², 3/(2T) as λT grows; 1e4 /s is within 1e-4 of them at 1 kHz).
const MAX_BARRIER_RATE: f64 = 1e4;

/// The most integrator steps (duration × rate × substeps) one run may take: about a minute of
/// computation on this project's machine (see README), and a bound on any input.
pub const MAX_INTEGRATOR_STEPS: f64 = 2e8;

/// Builds the errors of one file.
pub(crate) struct Check<'f> {
    pub file: &'f Path,
}

impl Check<'_> {
    pub fn invalid(&self, field: &str, value: String, reason: String) -> ScenarioError {
        ScenarioError::Invalid {
            file: self.file.to_path_buf(),
            field: field.into(),
            value,
            reason,
        }
    }

    /// `v` if finite and in [lo, hi], else an error with `what`.
    pub fn number(
        &self,
        field: &str,
        v: f64,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<f64, ScenarioError> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            // Debug: the shortest decimal that reads back as `v`, in exponent form (1e300) where
            // Display's would be hundreds of digits long
            Err(self.invalid(field, format!("{v:?}"), what.to_string()))
        }
    }

    /// The generated model named in `field`.
    pub fn model(&self, field: &str, name: &str) -> Result<&'static dyn BipedModel, ScenarioError> {
        models::by_name(name).ok_or_else(|| {
            self.invalid(
                field,
                format!("{name:?}"),
                format!(
                    "no such model; the generated models are: {}",
                    models::names().collect::<Vec<_>>().join(", ")
                ),
            )
        })
    }

    /// Duration (s), controller rate (Hz) and plant steps per tick, and the work they make
    /// (the rigid-foot plant's integrator; the contact plant's step is `contact.step`).
    pub fn integrator(&self, raw: &ScenarioFile) -> Result<(f64, f64, u32), ScenarioError> {
        let rigid = raw.plant_type.as_deref() != Some("contact");
        let duration = self.number(
            "duration",
            raw.duration,
            1e-3,
            3600.0,
            "must be a time in s between 0.001 and 3600",
        )?;
        let rate = self.number(
            "rate",
            raw.rate,
            50.0,
            1e6,
            "must be a controller rate in Hz between 50 and 1e6",
        )?;
        let substeps = raw.substeps.unwrap_or(4);
        if !(1..=1000).contains(&substeps) {
            return Err(self.invalid(
                "substeps",
                substeps.to_string(),
                "must be a whole number of integrator steps per tick, 1 to 1000".into(),
            ));
        }
        let h = 1.0 / (rate * substeps as f64);
        if rigid && h > 2e-3 {
            return Err(self.invalid(
                "substeps",
                substeps.to_string(),
                format!(
                    "with rate = {rate} Hz an integrator step of {:.3} ms is too coarse for the \
                     plant integrator on this model; use rate × substeps ≥ 500 Hz (substeps ≥ {})",
                    h * 1e3,
                    (500.0 / rate).ceil()
                ),
            ));
        }
        let steps = duration * rate * substeps as f64;
        if steps > MAX_INTEGRATOR_STEPS {
            return Err(self.invalid(
                "rate",
                rate.to_string(),
                format!(
                    "duration × rate × substeps = {duration} s × {rate} Hz × {substeps} = {steps:.3e} \
                     integrator steps, more than the {MAX_INTEGRATOR_STEPS:.0e} a run may take \
                     (about a minute of computation); shorten the duration or lower the rate"
                ),
            ));
        }
        Ok((duration, rate, substeps))
    }

    /// The controller's settings.
    pub fn controller(
        &self,
        raw: &ScenarioFile,
        model: &dyn BipedModel,
        rate: f64,
    ) -> Result<ControllerConfig, ScenarioError> {
        let defaults = ControllerConfig::default();
        let config = ControllerConfig {
            projection: self.projection(raw.projection.as_deref())?,
            // eq. (5)'s floor at least `dt_min_ticks` ticks: the floored law is a PD of natural
            // frequency √6/Δt_min, which a torque held for a tick needs well below the rate
            dt_min: self
                .number(
                    "dt_min",
                    raw.dt_min.unwrap_or(defaults.dt_min),
                    1e-4,
                    1.0,
                    "must be a time in s between 1e-4 and 1",
                )?
                .max(
                    self.number(
                        "dt_min_ticks",
                        raw.dt_min_ticks.unwrap_or(0.0),
                        0.0,
                        100.0,
                        "must be a number of controller ticks between 0 (the floor is dt_min \
                         alone) and 100",
                    )? / rate,
                ),
            zmp_margin: self.number(
                "zmp_margin",
                raw.zmp_margin.unwrap_or(defaults.zmp_margin),
                0.0,
                0.05,
                "must be a distance in m between 0 and 0.05",
            )?,
            ik_epsilon: self.number(
                "ik_epsilon",
                raw.ik_epsilon.unwrap_or(defaults.ik_epsilon),
                1e-6,
                0.5,
                "must be a singular-value threshold in m between 1e-6 and 0.5",
            )?,
            trunk: self.trunk(raw.trunk.as_ref())?,
            constraints: self.constraints(raw.constraints.as_ref(), rate)?,
            drift_guard: raw.zmp_drift_guard.unwrap_or(false),
            exchange_speed: raw.exchange_speed.unwrap_or(false),
            dwell: raw.dwell.unwrap_or(false),
            posture_horizon: self.number(
                "posture_horizon",
                raw.posture_horizon.unwrap_or(defaults.posture_horizon),
                0.0,
                10.0,
                "must be a time in s between 0 (the paper's rule: the step's time left) and 10",
            )?,
            model_observer: self.number(
                "model_observer",
                raw.model_observer.unwrap_or(defaults.model_observer),
                0.0,
                10.0,
                "must be a time constant in s between 0 (off: the paper's inverse dynamics on the \
                 model alone) and 10",
            )?,
            mass_estimate: self.number(
                "mass_estimate",
                raw.mass_estimate.unwrap_or(defaults.mass_estimate),
                0.0,
                60.0,
                "must be a time constant in s between 0 (off: the model's masses) and 60",
            )?,
            mass_distribution: self.mass_distribution(raw.mass_distribution.as_deref())?,
            landing_speed: self.number(
                "landing_speed",
                raw.landing_speed.unwrap_or(defaults.landing_speed),
                0.0,
                0.5,
                "must be a speed in m/s between 0 (the paper's rule: the swing ankle at rest at \
                 the step's end) and 0.5",
            )?,
            reach_speed: self.number(
                "reach_speed",
                raw.reach_speed.unwrap_or(defaults.reach_speed),
                0.0,
                0.5,
                "must be a speed in m/s between 0 (off: the paper's end state held past a step's \
                 planned end) and 0.5",
            )?,
            reach_depth: self.number(
                "reach_depth",
                raw.reach_depth.unwrap_or(defaults.reach_depth),
                0.0,
                0.2,
                "must be a depth in m below the stance sole between 0 and 0.2",
            )?,
            push_off_handover: raw.push_off_handover.unwrap_or(defaults.push_off_handover),
            leg_reach: match raw.leg_reach {
                None => defaults.leg_reach,
                Some(0.0) => 0.0,
                Some(v) => self.number(
                    "leg_reach",
                    v,
                    0.5,
                    1.0,
                    "must be 0 (the paper's rule: the commanded pelvis height) or the fraction of \
                     the leg's length both legs may span at the leg exchange, between 0.5 and 1",
                )?,
            },
            capture: self.capture_step(raw.capture_step.as_ref())?,
            standing_horizon: self.number(
                "standing_horizon",
                raw.standing_horizon.unwrap_or(defaults.standing_horizon),
                0.0,
                10.0,
                "must be a time in s between 0 (the paper's rule) and 10",
            )?,
            task_change: match raw.task_ramp {
                None => TaskChange::Immediate,
                Some(0.0) => TaskChange::Immediate,
                Some(v) => TaskChange::Ramp {
                    speed_per_step: self.number(
                        "task_ramp",
                        v,
                        1e-3,
                        2.0,
                        "must be a speed change per step in m/s between 0.001 and 2 (0: the \
                         paper's rule, the new task parameters whole at the next step)",
                    )?,
                },
            },
        };
        let mp = model.parameters();
        if (mp.footprint_max - mp.footprint_min) <= 2.0 * config.zmp_margin {
            return Err(self.invalid(
                "zmp_margin",
                config.zmp_margin.to_string(),
                "leaves no room in the footprint".into(),
            ));
        }
        Ok(config)
    }

    /// `mass_distribution`: where the mass estimate puts the mass it finds beyond the model's.
    fn mass_distribution(&self, name: Option<&str>) -> Result<MassDistribution, ScenarioError> {
        match name {
            None | Some("uniform") => Ok(MassDistribution::Uniform),
            Some("trunk") => Ok(MassDistribution::Trunk),
            Some(name) => Err(self.invalid(
                "mass_distribution",
                format!("{name:?}"),
                "must be \"uniform\" (every body by one factor) or \"trunk\" (a payload at the \
                 trunk's centre of mass)"
                    .into(),
            )),
        }
    }

    fn projection(&self, name: Option<&str>) -> Result<Projection, ScenarioError> {
        match name {
            None => Ok(Projection::Perpendicular),
            Some(name) => Projection::from_name(name).ok_or_else(|| {
                self.invalid(
                    "projection",
                    format!("{name:?}"),
                    "must be one of \"perpendicular\", \"scale\", \"single\", \
                     \"swing-protected\", \"constrained\", \"off\""
                        .into(),
                )
            }),
        }
    }

    /// The `[constraints]` section; every field optional, defaults of [`ConstraintConfig`]
    /// (the barrier rate 200 /s; the barriers sampled at the controller rate, T = 1 / rate,
    /// unless `sampled_barriers = false`, which keeps the continuous gains and then lowers the
    /// rate to half the controller rate below 400 Hz: held over a tick they are unstable beyond
    /// λT = 1).
    fn constraints(
        &self,
        raw: Option<&ConstraintsFile>,
        rate: f64,
    ) -> Result<ConstraintConfig, ScenarioError> {
        let sampled = raw.and_then(|r| r.sampled_barriers).unwrap_or(true);
        let default = ConstraintConfig::default();
        let d = ConstraintConfig {
            barrier_hold: if sampled { 1.0 / rate } else { 0.0 },
            barrier_rate: if sampled {
                default.barrier_rate
            } else {
                default.barrier_rate.min(0.5 * rate)
            },
            ..default
        };
        let Some(raw) = raw else { return Ok(d) };
        let friction = match raw.friction {
            None => d.friction,
            Some(mu) => self.number(
                "constraints.friction",
                mu,
                0.0,
                10.0,
                "must be a friction coefficient between 0 and 10",
            )?,
        };
        let min_vertical = self.number(
            "constraints.min_vertical",
            raw.min_vertical.unwrap_or(d.min_vertical),
            0.0,
            1.0,
            "must be a fraction of the weight m g between 0 and 1",
        )?;
        let (most, why) = if sampled {
            (MAX_BARRIER_RATE, String::new())
        } else {
            (
                0.5 * rate,
                format!(
                    " (half the controller rate, {rate} Hz, with sampled_barriers = false: the \
                     continuous barrier held over a tick is unstable from the controller rate on)"
                ),
            )
        };
        let barrier_rate = self.number(
            "constraints.barrier_rate",
            raw.barrier_rate.unwrap_or(d.barrier_rate),
            0.1,
            most,
            &format!("must be a rate in 1/s between 0.1 and {most}{why}"),
        )?;
        let angle_margin = self.number(
            "constraints.angle_margin",
            raw.angle_margin.unwrap_or(d.angle_margin),
            0.0,
            0.2,
            "must be an angle in rad between 0 and 0.2",
        )?;
        let weighting = match &raw.weights {
            None => d.weighting,
            Some(toml::Value::String(s)) if s == "joint" => Weighting::Joint,
            Some(toml::Value::Array(a)) if a.len() == DOF => {
                let mut w = [0.0; DOF];
                for (k, v) in a.iter().enumerate() {
                    let x = v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
                    w[k] = match x {
                        Some(x) if x.is_finite() && x > 0.0 && x <= 1e6 => x,
                        _ => {
                            return Err(self.invalid(
                                "constraints.weights",
                                v.to_string(),
                                format!("entry {k} must be a weight between 0 (excluded) and 1e6"),
                            ));
                        }
                    };
                }
                Weighting::Task(w)
            }
            Some(v) => {
                return Err(self.invalid(
                    "constraints.weights",
                    v.to_string(),
                    "must be \"joint\" (W = I) or six task weights [pelvis x, pelvis y, trunk, \
                     swing x, swing y, swing foot]"
                        .into(),
                ));
            }
        };
        Ok(ConstraintConfig {
            friction,
            min_vertical,
            barrier_rate,
            barrier_hold: d.barrier_hold,
            angle_margin,
            torques: raw.torques.unwrap_or(d.torques),
            joint_angles: raw.joint_angles.unwrap_or(d.joint_angles),
            floor_clearance: raw.floor_clearance.unwrap_or(d.floor_clearance),
            weighting,
        })
    }

    /// `capture_step`: `false` (the paper's stop), `true` (the defaults of [`CaptureStep`]) or
    /// a table of `duration` (s), `max_step` (m), `swing_height` (m), `reach_reserve`,
    /// `rest_time`, `while_walking`, `early_landing`, `reach`, `rest_aim`, each optional.
    fn capture_step(
        &self,
        value: Option<&toml::Value>,
    ) -> Result<Option<CaptureStep>, ScenarioError> {
        let what = "must be false (the paper's stop), true, or a table of duration (s), max_step \
                    (m), swing_height (m), reach_reserve (a share), rest_time (time \
                    constants), while_walking, early_landing, reach and rest_aim (true or false)";
        let table = match value {
            None | Some(toml::Value::Boolean(false)) => return Ok(None),
            Some(toml::Value::Boolean(true)) => return Ok(Some(CaptureStep::default())),
            Some(toml::Value::Table(t)) => t,
            Some(other) => {
                return Err(self.invalid("capture_step", other.to_string(), what.into()));
            }
        };
        let mut rule = CaptureStep::default();
        for (key, v) in table {
            let field = format!("capture_step.{key}");
            let flag = match key.as_str() {
                "while_walking" => Some(&mut rule.while_walking),
                "early_landing" => Some(&mut rule.early_landing),
                "reach" => Some(&mut rule.reach),
                "rest_aim" => Some(&mut rule.rest_aim),
                _ => None,
            };
            if let Some(flag) = flag {
                *flag = v.as_bool().ok_or_else(|| {
                    self.invalid(&field, v.to_string(), "must be true or false".into())
                })?;
                continue;
            }
            let (slot, lo, hi, unit) = match key.as_str() {
                "duration" => (
                    &mut rule.duration,
                    0.05,
                    2.0,
                    "a time in s between 0.05 and 2",
                ),
                "max_step" => (
                    &mut rule.max_step,
                    0.01,
                    1.5,
                    "a length in m between 0.01 and 1.5",
                ),
                "swing_height" => (
                    &mut rule.swing_height,
                    0.0,
                    0.2,
                    "a height in m between 0 and 0.2",
                ),
                "reach_reserve" => (
                    &mut rule.reach_reserve,
                    0.0,
                    0.9,
                    "a share of the safe footprint between 0 and 0.9",
                ),
                "rest_time" => (
                    &mut rule.rest_time,
                    0.0,
                    10.0,
                    "a number of the pendulum's time constants between 0 and 10",
                ),
                _ => {
                    return Err(self.invalid(
                        &field,
                        v.to_string(),
                        format!("unknown key; {what}"),
                    ));
                }
            };
            let Some(x) = v.as_float().or_else(|| v.as_integer().map(|i| i as f64)) else {
                return Err(self.invalid(&field, v.to_string(), format!("must be {unit}")));
            };
            *slot = self.number(&field, x, lo, hi, &format!("must be {unit}"))?;
        }
        Ok(Some(rule))
    }

    fn trunk(&self, value: Option<&toml::Value>) -> Result<TrunkRule, ScenarioError> {
        match value {
            None => Ok(TrunkRule::Equilibrium),
            Some(toml::Value::String(s)) if s == "equilibrium" => Ok(TrunkRule::Equilibrium),
            Some(toml::Value::Float(a)) => Ok(TrunkRule::Fixed(self.number(
                "trunk",
                *a,
                -1.0,
                1.0,
                "must be \"equilibrium\" or an angle in rad between -1 and 1",
            )?)),
            Some(other) => Err(self.invalid(
                "trunk",
                other.to_string(),
                "must be \"equilibrium\" or an angle in rad (a float, e.g. 0.23)".into(),
            )),
        }
    }

    /// When the legs are exchanged.
    pub fn touch_down(&self, raw: &ScenarioFile) -> Result<TouchDownRule, ScenarioError> {
        Ok(TouchDownRule {
            speed: self.number(
                "touch_down_speed",
                raw.touch_down_speed.unwrap_or(0.005),
                0.0,
                10.0,
                "must be a speed in m/s between 0 and 10",
            )?,
            max_delay: self.number(
                "touch_down_max_delay",
                raw.touch_down_max_delay.unwrap_or(0.0),
                0.0,
                0.5,
                "must be a time in s between 0 (the paper's rule) and 0.5",
            )?,
            height: self.number(
                "touch_down_height",
                raw.touch_down_height.unwrap_or(0.001),
                0.0,
                0.1,
                "must be a height in m between 0 and 0.1",
            )?,
        })
    }

    /// `plant_type` and the `[contact]` section: the floor's law (μ defaults to the constraint
    /// block's), the integrator step and the fall thresholds; the work within bounds.
    pub fn plant_type(
        &self,
        raw: &ScenarioFile,
        plant: &dyn BipedModel,
        controller: &ControllerConfig,
        rate: f64,
        duration: f64,
    ) -> Result<PlantType, ScenarioError> {
        match raw.plant_type.as_deref() {
            None | Some("rigid-foot") => {
                // a [contact] section is checked even when it is not used
                if let Some(c) = &raw.contact {
                    self.contact(c, plant, controller.constraints.friction)?;
                }
                Ok(PlantType::RigidFoot)
            }
            Some("contact") => {
                let empty = ContactFile::default();
                let c = raw.contact.as_ref().unwrap_or(&empty);
                let contact = self.contact(c, plant, controller.constraints.friction)?;
                let steps = duration * rate * contact.substeps(rate) as f64;
                if steps > MAX_INTEGRATOR_STEPS {
                    return Err(self.invalid(
                        "contact.step",
                        contact.step.to_string(),
                        format!(
                            "{steps:.3e} integrator steps over {duration} s, more than the \
                             {MAX_INTEGRATOR_STEPS:.0e} a run may take; use a larger step or a \
                             shorter run"
                        ),
                    ));
                }
                Ok(PlantType::Contact(contact))
            }
            Some(other) => Err(self.invalid(
                "plant_type",
                format!("{other:?}"),
                "must be \"rigid-foot\" (the stance foot welded to the floor, the paper's \
                 assumption) or \"contact\" (the free biped on a compliant floor)"
                    .into(),
            )),
        }
    }

    /// The `[contact]` section; defaults of [`ContactModel`], the step 0.5 ms, touch-down at
    /// 3 % of the weight, falls at 0.1 rad of foot rotation, 2 cm of slip, 50 ms of flight.
    fn contact(
        &self,
        c: &ContactFile,
        plant: &dyn BipedModel,
        friction: f64,
    ) -> Result<ContactPlant, ScenarioError> {
        let d = ContactModel::default();
        let p = plant.parameters();
        let weight = p.total_mass * p.gravity;
        let law = ContactModel {
            stiffness: self.number(
                "contact.stiffness",
                c.stiffness.unwrap_or(d.stiffness),
                1e3,
                1e10,
                "must be a stiffness in N/m^n between 1e3 and 1e10",
            )?,
            exponent: self.number(
                "contact.exponent",
                c.exponent.unwrap_or(d.exponent),
                1.0,
                3.0,
                "must be a Hunt–Crossley exponent between 1 (linear) and 3 (1.5: Hertz)",
            )?,
            dissipation: self.number(
                "contact.dissipation",
                c.dissipation.unwrap_or(d.dissipation),
                0.0,
                10.0,
                "must be a Hunt–Crossley dissipation in s/m between 0 and 10",
            )?,
            friction: self.number(
                "contact.friction",
                c.friction.unwrap_or(friction),
                0.0,
                10.0,
                "must be a friction coefficient between 0 and 10",
            )?,
            tangential: self.friction_law(c)?,
        };
        Ok(ContactPlant {
            law,
            step: self.number(
                "contact.step",
                c.step.unwrap_or(5e-4),
                1e-6,
                1e-3,
                "must be an integrator step in s between 1e-6 and 1e-3 (at 1 ms the centre of \
                 pressure is 4 cm off, see README)",
            )?,
            touch_down_force: self.number(
                "contact.touch_down_force",
                c.touch_down_force.unwrap_or(0.03 * weight),
                1e-3,
                weight,
                &format!("must be a force in N between 0.001 and the weight m g = {weight:.1}"),
            )?,
            tip_angle: self.number(
                "contact.tip_angle",
                c.tip_angle.unwrap_or(0.1),
                1e-3,
                1.5,
                "must be an angle in rad between 0.001 and 1.5",
            )?,
            slip: self.number(
                "contact.slip",
                c.slip.unwrap_or(0.02),
                1e-5,
                1.0,
                "must be a distance in m between 1e-5 and 1",
            )?,
            flight: self.number(
                "contact.flight",
                c.flight.unwrap_or(0.05),
                0.0,
                10.0,
                "must be a time in s between 0 and 10",
            )?,
            floor: self.floor(c.floor.as_deref().unwrap_or(&[]))?,
        })
    }

    /// `contact.floor`: the floor profile's vertices [[x, h], …] (m), at most
    /// [`crate::MAX_FLOOR_POINTS`], x increasing, |h| ≤ 1 m, ramps no steeper than
    /// [`crate::MAX_FLOOR_SLOPE`].
    fn floor(&self, vertices: &[[f64; 2]]) -> Result<Floor, ScenarioError> {
        Floor::new(vertices).map_err(|e| {
            let value = match e {
                FloorError::TooMany { count } => format!("{count} vertices"),
                _ => format!("{vertices:?}"),
            };
            self.invalid(
                "contact.floor",
                value,
                format!("must be a floor profile [[x, h], …] in m: {e}"),
            )
        })
    }

    /// `contact.friction_law` and its parameters: `"stiction"` (the default; `tangential_stiffness`,
    /// `tangential_damping`) or `"regularised"` (`slip_velocity`); a parameter of the other law
    /// is refused, not ignored.
    fn friction_law(&self, c: &ContactFile) -> Result<FrictionLaw, ScenarioError> {
        let (k, d, v) = (
            FrictionLaw::STICTION_STIFFNESS,
            FrictionLaw::STICTION_DAMPING,
            FrictionLaw::SLIP_VELOCITY,
        );
        let foreign = |field: &str, value: Option<f64>, law: &str| match value {
            Some(x) => Err(self.invalid(
                field,
                format!("{x:?}"),
                format!("applies to friction_law = \"{law}\" only"),
            )),
            None => Ok(()),
        };
        match c.friction_law.as_deref() {
            None | Some("stiction") => {
                foreign("contact.slip_velocity", c.slip_velocity, "regularised")?;
                Ok(FrictionLaw::Stiction {
                    stiffness: self.number(
                        "contact.tangential_stiffness",
                        c.tangential_stiffness.unwrap_or(k),
                        1e3,
                        1e9,
                        "must be a stiffness in N/m between 1e3 and 1e9",
                    )?,
                    damping: self.number(
                        "contact.tangential_damping",
                        c.tangential_damping.unwrap_or(d),
                        0.0,
                        1e6,
                        "must be a damping in N s/m between 0 and 1e6",
                    )?,
                })
            }
            Some("regularised") => {
                foreign(
                    "contact.tangential_stiffness",
                    c.tangential_stiffness,
                    "stiction",
                )?;
                foreign(
                    "contact.tangential_damping",
                    c.tangential_damping,
                    "stiction",
                )?;
                Ok(FrictionLaw::Regularised {
                    slip_velocity: self.number(
                        "contact.slip_velocity",
                        c.slip_velocity.unwrap_or(v),
                        1e-5,
                        1.0,
                        "must be a speed in m/s between 1e-5 and 1",
                    )?,
                })
            }
            Some(other) => Err(self.invalid(
                "contact.friction_law",
                format!("{other:?}"),
                "must be \"stiction\" (Coulomb friction with a stick point: a loaded foot stays \
                 where it landed below μ F_n) or \"regularised\" (continuous over slip_velocity; \
                 creeps below μ F_n)"
                    .into(),
            )),
        }
    }

    /// The `[plant_error]` section: the plant's mass and inertia factors per body kind
    /// (an inertia factor defaults to its body's mass factor: a uniformly denser body).
    pub fn plant_error(
        &self,
        raw: Option<&PlantErrorFile>,
        plant: &'static dyn BipedModel,
    ) -> Result<&'static dyn BipedModel, ScenarioError> {
        let Some(e) = raw else {
            return Ok(plant);
        };
        let factor = |field: &str, v: Option<f64>, default: f64| {
            self.number(
                &format!("plant_error.{field}"),
                v.unwrap_or(default),
                0.5,
                2.0,
                "must be a factor on the model file's value between 0.5 and 2",
            )
        };
        let body = |name: &str, mass: Option<f64>, inertia: Option<f64>| {
            let m = factor(&format!("{name}_mass"), mass, 1.0)?;
            Ok::<_, ScenarioError>(BodyFactors {
                mass: m,
                inertia: factor(&format!("{name}_inertia"), inertia, m)?,
            })
        };
        let error = MassError {
            foot: body("foot", e.foot_mass, e.foot_inertia)?,
            shank: body("shank", e.shank_mass, e.shank_inertia)?,
            thigh: body("thigh", e.thigh_mass, e.thigh_inertia)?,
            trunk: body("trunk", e.trunk_mass, e.trunk_inertia)?,
        };
        if error.is_none() {
            return Ok(plant);
        }
        match PerturbedModel::get(plant, &error) {
            Some(m) => Ok(m),
            None => Err(self.invalid(
                "plant_error",
                format!("{error:?}"),
                format!(
                    "this process has made {MAX_PERTURBED_MODELS} distinct perturbed plants, the \
                     most it keeps"
                ),
            )),
        }
    }

    /// The `[sensor]` section: noise (standard deviations) and delay (s, a whole number of
    /// ticks at `rate` Hz, at most [`MAX_DELAY`] ticks), none by default; the controller's
    /// angle filter (τ, s, [`ANGLE_FILTER`] by default), its delay prediction (s, whole
    /// ticks, the sensor's delay by default) and its rate filter (τ, s, [`RATE_FILTER`] by
    /// default).
    pub fn sensor(
        &self,
        raw: Option<&SensorFile>,
        rate: f64,
    ) -> Result<SensorSettings, ScenarioError> {
        let Some(s) = raw else {
            return Ok(SensorSettings::default());
        };
        let angle_noise = self.number(
            "sensor.angle_noise",
            s.angle_noise.unwrap_or(0.0),
            0.0,
            0.1,
            "must be a standard deviation in rad between 0 and 0.1",
        )?;
        let rate_noise = self.number(
            "sensor.rate_noise",
            s.rate_noise.unwrap_or(0.0),
            0.0,
            10.0,
            "must be a standard deviation in rad/s between 0 and 10",
        )?;
        let max = MAX_DELAY as f64 / rate;
        let delay = self.number(
            "sensor.delay",
            s.delay.unwrap_or(0.0),
            0.0,
            max,
            &format!("must be a delay in s between 0 and {max} ({MAX_DELAY} ticks at {rate} Hz)"),
        )?;
        let ticks = self.whole_ticks("sensor.delay", delay, rate)?;
        let prediction = self.number(
            "sensor.delay_prediction",
            s.delay_prediction.unwrap_or(delay),
            0.0,
            max,
            &format!(
                "must be the delay in s the controller predicts over, between 0 (none) and \
                 {max} ({MAX_DELAY} ticks at {rate} Hz)"
            ),
        )?;
        let prediction = self.whole_ticks("sensor.delay_prediction", prediction, rate)?;
        let angle_filter = self.number(
            "sensor.angle_filter",
            s.angle_filter.unwrap_or(ANGLE_FILTER),
            0.0,
            1.0,
            "must be the angle filter's time constant in s between 0 (off) and 1",
        )?;
        let rate_filter = self.number(
            "sensor.rate_filter",
            s.rate_filter.unwrap_or(RATE_FILTER),
            0.0,
            1.0,
            "must be the rate filter's time constant in s between 0 (off) and 1",
        )?;
        Ok(SensorSettings {
            angle_noise,
            rate_noise,
            delay: ticks,
            seed: s.seed.unwrap_or(1),
            foot_force: s.foot_force.unwrap_or(false),
            angle_filter,
            prediction,
            rate_filter,
        })
    }

    /// `seconds` of field `field` as a whole number of ticks at `rate` Hz.
    fn whole_ticks(&self, field: &str, seconds: f64, rate: f64) -> Result<usize, ScenarioError> {
        let ticks = seconds * rate;
        if (ticks - ticks.round()).abs() > 1e-6 {
            return Err(self.invalid(
                field,
                seconds.to_string(),
                format!(
                    "must be a whole number of controller ticks ({} s at {rate} Hz)",
                    1.0 / rate
                ),
            ));
        }
        Ok(ticks.round() as usize)
    }

    /// The `[[push]]` entries: each within the run, at most 10 kN for at most 5 s, on the
    /// trunk (its centre of mass; the default) or the pelvis; at most 1000 of them.
    pub fn pushes(&self, raw: &[PushFile], duration: f64) -> Result<Vec<Push>, ScenarioError> {
        if raw.len() > 1000 {
            return Err(self.invalid(
                "push",
                format!("{} entries", raw.len()),
                "at most 1000 pushes".into(),
            ));
        }
        raw.iter()
            .enumerate()
            .map(|(i, p)| {
                let f = |name: &str| format!("push[{i}].{name}");
                let start = self.number(
                    &f("start"),
                    p.start,
                    0.0,
                    duration,
                    "must lie within the run",
                )?;
                let duration = self.number(
                    &f("duration"),
                    p.duration,
                    1e-4,
                    5.0,
                    "must be a time in s between 1e-4 and 5",
                )?;
                for (axis, v) in p.force.iter().enumerate() {
                    self.number(
                        &format!("push[{i}].force[{axis}]"),
                        *v,
                        -1e4,
                        1e4,
                        "must be a force in N between -10000 and 10000",
                    )?;
                }
                let point = match p.body.as_deref() {
                    None | Some("trunk") => PushPoint::Trunk,
                    Some("pelvis") => PushPoint::Pelvis,
                    Some(other) => {
                        return Err(self.invalid(
                            &f("body"),
                            format!("{other:?}"),
                            "must be \"trunk\" (its centre of mass) or \"pelvis\" (the hip)".into(),
                        ));
                    }
                };
                Ok(Push {
                    start,
                    duration,
                    force: p.force,
                    point,
                })
            })
            .collect()
    }

    /// Phase `i`: its start (after `previous`, within `duration`) and task parameters that
    /// the legs (`leg` m long) can walk.
    pub fn phase(
        &self,
        i: usize,
        p: &PhaseFile,
        previous: Option<f64>,
        duration: f64,
        leg: f64,
    ) -> Result<(f64, TaskParameters), ScenarioError> {
        let f = |name: &str| format!("phase[{i}].{name}");
        let start = self.number(
            &f("start"),
            p.start,
            0.0,
            duration,
            "must lie within the run",
        )?;
        if i == 0 && start != 0.0 {
            return Err(self.invalid(
                &f("start"),
                start.to_string(),
                "the first phase must start at 0".into(),
            ));
        }
        if let Some(prev) = previous
            && start <= prev
        {
            return Err(self.invalid(
                &f("start"),
                start.to_string(),
                format!("phases must be in increasing order of start (previous: {prev})"),
            ));
        }
        let speed = self.number(
            &f("speed"),
            p.speed,
            0.0,
            5.0,
            "must be a speed in m/s, 0 to 5",
        )?;
        let step = self.number(
            &f("step"),
            p.step,
            0.0,
            2.0 * leg,
            "must be a step size in m ≥ 0",
        )?;
        let height = self.pelvis_height(&f("pelvis_height"), p.pelvis_height, leg)?;
        self.reach(&f("step"), step, height, leg)?;
        self.step_timing(&f("speed"), step, speed)?;
        let swing_height = self.number(
            &f("swing_height"),
            p.swing_height.unwrap_or(0.0),
            0.0,
            0.3 * leg,
            "must be a height in m between 0 and 0.3 × leg length",
        )?;
        Ok((
            start,
            TaskParameters {
                step_size: step,
                speed,
                pelvis_height: height,
                swing_height,
            },
        ))
    }

    fn pelvis_height(&self, field: &str, v: f64, leg: f64) -> Result<f64, ScenarioError> {
        let height = self.number(
            field,
            v,
            0.3 * leg,
            leg,
            &format!(
                "must be a pelvis height in m between {:.3} and the leg length {leg}",
                0.3 * leg
            ),
        )?;
        if height >= 0.999 * leg {
            return Err(self.invalid(
                field,
                height.to_string(),
                format!(
                    "the legs ({leg} m) would have to be straight; use less than {:.3}",
                    0.999 * leg
                ),
            ));
        }
        Ok(height)
    }

    /// At the end of a step the hip is step/2 ahead of one ankle and behind the other.
    fn reach(&self, field: &str, step: f64, height: f64, leg: f64) -> Result<(), ScenarioError> {
        let reach = ((step / 2.0).powi(2) + height * height).sqrt();
        if reach >= 0.999 * leg {
            return Err(self.invalid(
                field,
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
        Ok(())
    }

    fn step_timing(&self, field: &str, step: f64, speed: f64) -> Result<(), ScenarioError> {
        if (step > 0.0) != (speed > 0.0) {
            return Err(self.invalid(
                field,
                speed.to_string(),
                "step and speed must both be zero (stop) or both be positive".into(),
            ));
        }
        if step > 0.0 && !(0.2..=5.0).contains(&(step / speed)) {
            return Err(self.invalid(
                field,
                speed.to_string(),
                format!(
                    "the step duration step/speed = {:.3} s must be between 0.2 and 5 s",
                    step / speed
                ),
            ));
        }
        Ok(())
    }

    /// The initial joint angles of the standing pose in `init`.
    pub fn initial(
        &self,
        init: &InitialFile,
        model: &dyn BipedModel,
    ) -> Result<[f64; DOF], ScenarioError> {
        let leg = model.parameters().leg_length();
        let swing_x = init.swing_x.unwrap_or(0.0);
        for (field, v) in [
            ("initial.pelvis_x", init.pelvis_x),
            ("initial.pelvis_y", init.pelvis_y),
            ("initial.trunk", init.trunk),
            ("initial.swing_x", swing_x),
        ] {
            self.number(
                field,
                v,
                -2.0 * leg,
                2.0 * leg,
                "must be a finite position (m) or angle (rad)",
            )?;
        }
        standing_pose(model, [init.pelvis_x, init.pelvis_y], init.trunk, swing_x).ok_or_else(|| {
            self.invalid(
                "initial",
                format!(
                    "pelvis ({}, {}), swing ankle x {}",
                    init.pelvis_x, init.pelvis_y, swing_x
                ),
                format!("the legs ({leg} m) cannot reach this pose"),
            )
        })
    }
}
