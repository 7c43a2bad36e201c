//! The quantities `biped sweep` can put on the map's axes, and how each changes the base
//! scenario.

use crate::error::CliError;

/// A quantity a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Step size of the walking phase, m.
    Step,
    /// Speed of the walking phase, m/s.
    Speed,
    /// Controller rate, Hz (the plant's substeps keep h ≤ 2 ms; continuous barriers, with
    /// `sampled_barriers = false`, λ ≤ rate / 2).
    Rate,
    /// Impulse of a 0.1 s push at the trunk's centre of mass, N s (+: forwards).
    Push,
    /// The plant's trunk mass (and inertia) factor against the model file.
    TrunkMass,
    /// The plant's factor on every body's mass (and inertia) against the model file.
    Mass,
    /// The task ramp, m/s per step.
    TaskRamp,
    /// The sensors' angle noise (`[sensor] angle_noise`), rad.
    AngleNoise,
    /// The sensors' rate noise (`[sensor] rate_noise`), rad/s.
    RateNoise,
    /// The sensors' delay (`[sensor] delay`), s: a whole number of controller ticks.
    Delay,
    /// The height of the contact plant's floor beyond a step's edge, m (+: a step up), the
    /// edge at [`FLOOR_EDGE`] unless [`Axis::FloorAt`] moves it (`[contact] floor`).
    FloorStep,
    /// Where that step's edge begins, m from the standing start (floor x).
    FloorAt,
}

/// The floor step's edge of [`Axis::FloorStep`] when [`Axis::FloorAt`] is not swept, m: mid-way
/// between the third and fourth footholds of the bundled contact scenarios' 0.4 m steps.
pub const FLOOR_EDGE: f64 = 1.45;

/// The floor step's ramp, m: the height is reached over this (or |h| / [`simulation::MAX_FLOOR_SLOPE`],
/// if longer).
pub const FLOOR_RAMP: f64 = 0.02;

/// The body kinds of `[plant_error]` (`{kind}_mass`), in file order: what [`Axis::Mass`] and
/// `biped robustness`'s whole-body factors scale.
pub const BODY_KINDS: [&str; 4] = ["foot", "shank", "thigh", "trunk"];

/// Every axis, in the order of [`Axis::name`]s listed in messages.
pub const AXES: [Axis; 12] = [
    Axis::Step,
    Axis::Speed,
    Axis::Rate,
    Axis::Push,
    Axis::TrunkMass,
    Axis::Mass,
    Axis::TaskRamp,
    Axis::AngleNoise,
    Axis::RateNoise,
    Axis::Delay,
    Axis::FloorStep,
    Axis::FloorAt,
];

impl Axis {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Axis::Step => "step",
            Axis::Speed => "speed",
            Axis::Rate => "rate",
            Axis::Push => "push",
            Axis::TrunkMass => "trunk_mass",
            Axis::Mass => "mass",
            Axis::TaskRamp => "task_ramp",
            Axis::AngleNoise => "angle_noise",
            Axis::RateNoise => "rate_noise",
            Axis::Delay => "delay",
            Axis::FloorStep => "floor_step",
            Axis::FloorAt => "floor_at",
        }
    }

    /// The column of sweep.csv.
    pub fn column(self) -> &'static str {
        match self {
            Axis::Step => "step_m",
            Axis::Speed => "speed_mps",
            Axis::Rate => "rate_hz",
            Axis::Push => "push_ns",
            Axis::TrunkMass => "trunk_mass_factor",
            Axis::Mass => "mass_factor",
            Axis::TaskRamp => "task_ramp_mps",
            Axis::AngleNoise => "angle_noise_rad",
            Axis::RateNoise => "rate_noise_radps",
            Axis::Delay => "delay_s",
            Axis::FloorStep => "floor_step_m",
            Axis::FloorAt => "floor_at_m",
        }
    }

    /// The map's axis label.
    pub fn label(self) -> &'static str {
        match self {
            Axis::Step => "step size (m)",
            Axis::Speed => "commanded speed (m/s)",
            Axis::Rate => "controller rate (Hz)",
            Axis::Push => "push at the trunk, 0.1 s (N s, + forwards)",
            Axis::TrunkMass => "plant's trunk mass / model's",
            Axis::Mass => "plant's masses / model's (every body)",
            Axis::TaskRamp => "task ramp (m/s per step)",
            Axis::AngleNoise => "sensors' angle noise σ (rad)",
            Axis::RateNoise => "sensors' rate noise σ (rad/s)",
            Axis::Delay => "sensors' delay (s)",
            Axis::FloorStep => "floor step beyond the edge (m, + up)",
            Axis::FloorAt => "floor step's edge (m from the start)",
        }
    }

    /// Whether the axis shapes the walking phase (the run is then one walking phase from
    /// standing and a stop, not the base scenario's phases).
    pub fn is_gait(self) -> bool {
        matches!(self, Axis::Step | Axis::Speed)
    }

    /// Writes `value` of this axis into the scenario document `doc` (the walking phase's
    /// step and speed excepted: [`super::derived`] builds that phase); `push_at` is the push's
    /// start, s.
    pub fn apply(self, doc: &mut toml::Table, value: f64, push_at: f64) {
        let table = |pairs: Vec<(&str, toml::Value)>| {
            toml::Value::Table(pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
        };
        match self {
            Axis::Step | Axis::Speed => {}
            Axis::Rate => {
                doc.insert("rate".into(), value.into());
                if value > 0.0 && value.is_finite() {
                    doc.insert("substeps".into(), ((500.0 / value).ceil() as i64).into());
                }
                // continuous barriers (sampled_barriers = false) need λ ≤ rate / 2
                if let Some(t) = doc
                    .get_mut("constraints")
                    .and_then(toml::Value::as_table_mut)
                    && t.get("sampled_barriers").and_then(toml::Value::as_bool) == Some(false)
                {
                    let barrier = t
                        .get("barrier_rate")
                        .and_then(toml::Value::as_float)
                        .unwrap_or(200.0);
                    t.insert("barrier_rate".into(), barrier.min(0.5 * value).into());
                }
            }
            Axis::Push => {
                let duration = 0.1;
                let push = table(vec![
                    ("start", push_at.into()),
                    ("duration", duration.into()),
                    (
                        "force",
                        toml::Value::Array(vec![(value / duration).into(), 0.0.into()]),
                    ),
                    ("body", "trunk".into()),
                ]);
                doc.insert("push".into(), toml::Value::Array(vec![push]));
            }
            Axis::TrunkMass | Axis::Mass => {
                let error = doc
                    .entry("plant_error")
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                if let Some(t) = error.as_table_mut() {
                    let bodies: &[&str] = if self == Axis::TrunkMass {
                        &["trunk"]
                    } else {
                        &BODY_KINDS
                    };
                    for body in bodies {
                        t.insert(format!("{body}_mass"), value.into());
                    }
                }
            }
            Axis::TaskRamp => {
                doc.insert("task_ramp".into(), value.into());
            }
            Axis::AngleNoise | Axis::RateNoise | Axis::Delay => {
                let sensor = doc
                    .entry("sensor")
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                if let Some(t) = sensor.as_table_mut() {
                    t.insert(self.name().into(), value.into());
                }
            }
            Axis::FloorStep | Axis::FloorAt => {
                let contact = doc
                    .entry("contact")
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                if let Some(t) = contact.as_table_mut() {
                    // the other floor axis's value, if it was written first
                    let (mut at, mut height) =
                        floor_step(t.get("floor")).unwrap_or((FLOOR_EDGE, 0.0));
                    if self == Axis::FloorStep {
                        height = value;
                    } else {
                        at = value;
                    }
                    let ramp = FLOOR_RAMP.max(height.abs() / simulation::MAX_FLOOR_SLOPE);
                    let vertex = |x: f64, h: f64| toml::Value::Array(vec![x.into(), h.into()]);
                    let floor = vec![vertex(at, 0.0), vertex(at + ramp, height)];
                    t.insert("floor".into(), toml::Value::Array(floor));
                }
            }
        }
    }

    /// Whether the axis needs the contact plant (the rigid-foot plant has no floor profile).
    pub fn needs_contact(self) -> bool {
        matches!(self, Axis::FloorStep | Axis::FloorAt)
    }
}

/// The edge and height (m) of a floor profile of one step, [[x, 0], [x + ramp, h]], as the
/// floor axes write it.
fn floor_step(floor: Option<&toml::Value>) -> Option<(f64, f64)> {
    let vertices = floor?.as_array()?;
    let number = |v: &toml::Value, i: usize| v.as_array()?.get(i)?.as_float();
    match vertices.as_slice() {
        [a, b] => Some((number(a, 0)?, number(b, 1)?)),
        _ => None,
    }
}

/// An axis and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisValues {
    /// The quantity.
    pub axis: Axis,
    /// Its values, increasing.
    pub values: Vec<f64>,
}

/// `NAME=LO:HI:STEP` of `flag` (NAME one of [`AXES`]).
pub fn parse(flag: &'static str, text: &str) -> Result<AxisValues, CliError> {
    let Some((name, range)) = text.split_once('=') else {
        return Err(CliError::Flag {
            flag,
            value: text.into(),
            reason: format!("must be NAME=LO:HI:STEP with NAME one of {}", names()),
        });
    };
    let axis = AXES
        .into_iter()
        .find(|a| a.name() == name.trim())
        .ok_or_else(|| CliError::Flag {
            flag,
            value: text.into(),
            reason: format!("no axis {name:?}; the axes are {}", names()),
        })?;
    Ok(AxisValues {
        axis,
        values: super::axis(flag, range)?,
    })
}

fn names() -> String {
    AXES.iter().map(|a| a.name()).collect::<Vec<_>>().join(", ")
}
