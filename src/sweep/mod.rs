//! `biped sweep`: a grid of two quantities derived from a base scenario — by default step size
//! × speed, one walking phase from its standing start, then a stop; or any two of
//! the other axes (controller rate, a push at the trunk, the plant's trunk mass, the task
//! ramp) — simulated on all cores, written as sweep.csv (one row per run) and the stability map
//! (stability_map.svg, .png).

mod axis;

pub use axis::{Axis, AxisValues, BODY_KINDS};

use std::path::{Path, PathBuf};

use clap::Args;
use rayon::prelude::*;
use simulation::{Scenario, Statistics, Summary, simulate};

use crate::error::CliError;
use crate::output;

/// The most values one axis of a sweep may have.
pub const MAX_AXIS_VALUES: usize = 200;

/// The most runs one sweep may have.
pub const MAX_RUNS: usize = 10_000;

/// The largest relative error of the mean walking speed for a run to count as walking at its
/// speed (the experiment's 3 %, sec. 6).
pub const SPEED_TOLERANCE: f64 = 0.03;

/// A run that did not fall is at rest at its end when its ZMP is within this of its centre of
/// mass (m) and every joint rate below [`REST_RATE`]: the stop's criterion of sec. 6 with a
/// tolerance (the runs that settled were within 1e-4 m and 3e-4 rad/s after a fixed 3 s
/// stop, those still stepping 2e-3 m and 1e-2 rad/s or more, measured on the default maps).
pub const REST_ZMP: f64 = 1e-3;

/// The largest joint rate at rest (rad/s), see [`REST_ZMP`].
pub const REST_RATE: f64 = 1e-2;

/// Arguments of `biped sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// The base scenario file (TOML): its models, controller, plant and initial state; its
    /// first phase gives the pelvis height and swing height. Default: scenarios/paper.toml.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Step sizes, m: LO:HI:STEP (both ends included).
    #[arg(long, default_value = "0.1:0.8:0.1")]
    step: String,
    /// Speeds, m/s: LO:HI:STEP.
    #[arg(long, default_value = "0.1:1.2:0.1")]
    speed: String,
    /// The map's x axis instead of the speeds: NAME=LO:HI:STEP with NAME one of step, speed,
    /// rate (Hz), push (N s at the trunk for 0.1 s from --push-at, + forwards), trunk_mass
    /// (the plant's factor), mass (the plant's factor on every body), task_ramp (m/s per step),
    /// the sensors' angle_noise (rad), rate_noise (rad/s) and delay (s, whole ticks), and on
    /// the contact plant floor_step (m, + up: the floor beyond an edge, over a 2 cm ramp) and
    /// floor_at (m: that edge, 1.45 unless swept). Without step or speed on an axis the runs
    /// are the base scenario's experiment.
    #[arg(long)]
    x: Option<String>,
    /// The map's y axis instead of the step sizes (as --x).
    #[arg(long)]
    y: Option<String>,
    /// When a push of the push axis starts, s.
    #[arg(long, default_value_t = 3.5)]
    push_at: f64,
    /// Instead of a grid: N random standing starts of the base experiment (pelvis x −0.1…0.2 m,
    /// height 0.80…0.95 of the leg, trunk −0.3…0.3 rad, swing ankle x −0.3…0.3 m; those with the
    /// centre of mass in the footprint are run), mapped as swing ankle x × pelvis x.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    starts: Option<u32>,
    /// Seed of the random starts.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Duration of the walking phase, s; then the stop phase.
    #[arg(long, default_value_t = 5.0)]
    walk: f64,
    /// How long a run lasts after its stop step's planned end, s (the walking phase's last
    /// step and the stop step, which keeps its duration, take 2 × step/speed after --walk).
    #[arg(long, default_value_t = 3.0)]
    stop: f64,
    /// Set the task ramp of every run: the largest change of the walking speed from one step
    /// to the next, m/s (0: the paper's rule; default: the base scenario's).
    #[arg(long)]
    task_ramp: Option<f64>,
    /// Output folder, created if missing.
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
}

/// The values LO, LO + STEP, … ≤ HI of `text` ("LO:HI:STEP") for `flag`.
pub fn axis(flag: &'static str, text: &str) -> Result<Vec<f64>, CliError> {
    let bad = |reason: String| CliError::Flag {
        flag,
        value: text.into(),
        reason,
    };
    let parts: Vec<&str> = text.split(':').collect();
    let [lo, hi, step] = parts.as_slice() else {
        return Err(bad("must be LO:HI:STEP".into()));
    };
    let number = |s: &str| -> Result<f64, CliError> {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("{s:?} is not a finite number")))
    };
    let (lo, hi, step) = (number(lo)?, number(hi)?, number(step)?);
    if step <= 0.0 || hi < lo {
        return Err(bad("needs STEP > 0 and HI ≥ LO".into()));
    }
    let count = ((hi - lo) / step + 1e-9).floor() + 1.0;
    if count > MAX_AXIS_VALUES as f64 {
        return Err(bad(format!("{count} values; at most {MAX_AXIS_VALUES}")));
    }
    // values as decimal multiples of STEP, rounded to 1e-9 so that 0.1 + 2 · 0.1 prints as 0.3
    Ok((0..count as usize)
        .map(|k| ((lo + k as f64 * step) * 1e9).round() / 1e9)
        .collect())
}

/// What one run of the sweep gave.
#[derive(Debug, Clone)]
pub struct SweepRun {
    /// The x axis' value.
    pub x: f64,
    /// The y axis' value.
    pub y: f64,
    /// The walking phase's commanded speed, m/s (the base scenario's first phase's unless an
    /// axis sets it).
    pub speed: f64,
    /// The values that define the run, sweep.csv's first columns (the y and the x axis', or a
    /// random start's four).
    pub values: Vec<f64>,
    /// The outcome.
    pub outcome: SweepOutcome,
}

/// How one run ended.
#[derive(Debug, Clone)]
pub enum SweepOutcome {
    /// The scenario check refused the combination before the run.
    Refused {
        /// The check's message.
        reason: String,
    },
    /// It ran; the summary says how.
    Ran(Box<Summary>),
}

impl SweepRun {
    /// The defining values as CSV fields.
    fn leading(&self) -> String {
        self.values
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(",")
    }

    /// The map's category: "walks", "walks, off speed", "walks, not at rest", "walks, knee
    /// past straight", "refused", or for a fall "falls: " and the fall's kind ("tipping", "collapse",
    /// "lift-off", …).
    pub fn category(&self) -> String {
        match &self.outcome {
            SweepOutcome::Ran(s) if s.fell.fell => {
                format!("falls: {}", s.fell.kind.unwrap_or("failure"))
            }
            _ => self.class().into(),
        }
    }

    /// "walks", "walks, off speed" (it did not fall, but its walking phase's mean speed over
    /// the steps planned for it is more than [`SPEED_TOLERANCE`] off, or no step reached it),
    /// "walks, not at rest" (it did not fall, but at its end it has not come to rest:
    /// [`REST_ZMP`], [`REST_RATE`]), "walks, knee past straight", "falls" or "refused".
    pub fn class(&self) -> &'static str {
        match &self.outcome {
            SweepOutcome::Refused { .. } => "refused",
            SweepOutcome::Ran(s) if s.fell.fell => "falls",
            SweepOutcome::Ran(s) if s.limits.min_knee_offset.iter().any(|k| *k < 0.0) => {
                "walks, knee past straight"
            }
            SweepOutcome::Ran(s)
                if !(s.final_zmp_cm_distance <= REST_ZMP && s.final_max_abs_w <= REST_RATE) =>
            {
                "walks, not at rest"
            }
            SweepOutcome::Ran(s) => {
                let at_speed = s
                    .phases
                    .first()
                    .and_then(|p| p.mean_pelvis_vx)
                    .is_some_and(|v| (v - self.speed).abs() <= SPEED_TOLERANCE * self.speed);
                if at_speed {
                    "walks"
                } else {
                    "walks, off speed"
                }
            }
        }
    }
}

/// The scenario of one run: `base` (TOML text of a scenario file) with `values` of the axes
/// written in. When step or speed is among them, the phases are replaced by one walking phase
/// (step and speed from `values`, else the base's first phase's) for `walk` s and a stop,
/// the run lasting `stop` s after the stop step's planned end ([`stepping_time`]: a slow gait's
/// stop step lasts as long as its walking steps, 5 s at 0.5 m and 0.1 m/s); otherwise the
/// base's phases and duration stay. Validated as any scenario file.
pub fn derived(
    base: &str,
    file: &Path,
    values: &[(Axis, f64)],
    (walk, stop, push_at): (f64, f64, f64),
) -> Result<Scenario, String> {
    let mut doc: toml::Table = base.parse().map_err(|e| format!("{e}"))?;
    if values.iter().any(|(a, _)| a.is_gait()) {
        let first = doc
            .get("phase")
            .and_then(|p| p.as_array())
            .and_then(|p| p.first())
            .and_then(|p| p.as_table())
            .cloned()
            .ok_or("the base scenario has no [[phase]]")?;
        let keep = |key: &str| first.get(key).cloned();
        let value = |axis: Axis, key: &str| {
            values
                .iter()
                .find(|(a, _)| *a == axis)
                .map(|(_, v)| toml::Value::from(*v))
                .or_else(|| keep(key))
                .unwrap_or(toml::Value::from(0.0))
        };
        let phase = |start: f64, step, speed, swing: Option<toml::Value>| {
            let mut t = toml::Table::new();
            t.insert("start".into(), start.into());
            t.insert("step".into(), step);
            t.insert("speed".into(), speed);
            if let Some(h) = keep("pelvis_height") {
                t.insert("pelvis_height".into(), h);
            }
            if let Some(h) = swing {
                t.insert("swing_height".into(), h);
            }
            toml::Value::Table(t)
        };
        let (step, speed) = (value(Axis::Step, "step"), value(Axis::Speed, "speed"));
        let stepping = stepping_time(&step, &speed);
        doc.insert(
            "phase".into(),
            toml::Value::Array(vec![
                phase(0.0, step, speed, keep("swing_height")),
                phase(walk, 0.0.into(), 0.0.into(), Some(0.0.into())),
            ]),
        );
        doc.insert("duration".into(), (walk + stepping + stop).into());
    }
    for &(axis, v) in values {
        axis.apply(&mut doc, v, push_at);
    }
    let text = toml::to_string(&doc).map_err(|e| e.to_string())?;
    Scenario::from_toml(&text, file).map_err(|e| e.to_string())
}

/// The time from the end of the walking phase to the planned end of the stop step, s, at most:
/// the step under way then (one step duration, step / speed) and the stop step, which keeps the
/// last step's duration (sec. 5) — 2 step / speed; 0 when either is not a positive number (the
/// scenario check refuses the run then).
fn stepping_time(step: &toml::Value, speed: &toml::Value) -> f64 {
    let number = |v: &toml::Value| {
        v.as_float()
            .or_else(|| v.as_integer().map(|i| i as f64))
            .unwrap_or(f64::NAN)
    };
    let duration = number(step) / number(speed);
    if duration.is_finite() && duration > 0.0 {
        2.0 * duration
    } else {
        0.0
    }
}

/// The text and name of the scenario file `path` (default: the bundled paper.toml).
pub fn base_scenario(path: Option<&PathBuf>) -> Result<(String, PathBuf), CliError> {
    Ok(match path {
        Some(path) => (
            std::fs::read_to_string(path).map_err(|source| CliError::Read {
                path: path.clone(),
                source,
            })?,
            path.clone(),
        ),
        None => (
            simulation::PAPER.to_string(),
            PathBuf::from("scenarios/paper.toml"),
        ),
    })
}

/// Runs `biped sweep`.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    let x = match &args.x {
        Some(text) => axis::parse("--x", text)?,
        None => AxisValues {
            axis: Axis::Speed,
            values: axis("--speed", &args.speed)?,
        },
    };
    let y = match &args.y {
        Some(text) => axis::parse("--y", text)?,
        None => AxisValues {
            axis: Axis::Step,
            values: axis("--step", &args.step)?,
        },
    };
    if x.axis == y.axis {
        return Err(CliError::Flag {
            flag: "--x/--y",
            value: x.axis.name().into(),
            reason: "the two axes must differ".into(),
        });
    }
    if x.values.len() * y.values.len() > MAX_RUNS {
        return Err(CliError::Flag {
            flag: "--x/--y",
            value: format!("{} × {} values", x.values.len(), y.values.len()),
            reason: format!(
                "{} runs; at most {MAX_RUNS}",
                x.values.len() * y.values.len()
            ),
        });
    }
    for (flag, v) in [
        ("--walk", args.walk),
        ("--stop", args.stop),
        ("--push-at", args.push_at),
    ] {
        if !(v.is_finite() && v > 0.0 && v <= 600.0) {
            return Err(CliError::Flag {
                flag,
                value: v.to_string(),
                reason: "must be a duration in s, 0 < d ≤ 600".into(),
            });
        }
    }
    let (text, file) = prepared_base(args)?;
    if let Some(n) = args.starts {
        return run_starts(args, &text, &file, n);
    }
    crate::create_folder(&args.out)?;
    let grid: Vec<(f64, f64)> = y
        .values
        .iter()
        .flat_map(|&b| x.values.iter().map(move |&a| (a, b)))
        .collect();
    let base = Scenario::from_toml(&text, &file)?;
    let base_speed = base.phases[0].task.speed;
    let rigid = !matches!(base.plant_type, simulation::PlantType::Contact(_));
    if let Some(a) = [x.axis, y.axis]
        .into_iter()
        .find(|a| a.needs_contact() && rigid)
    {
        return Err(CliError::Flag {
            flag: "--x/--y",
            value: a.name().into(),
            reason: format!(
                "the floor's profile is the contact plant's; {} has plant_type = \"rigid-foot\"",
                file.display()
            ),
        });
    }
    let bar = crate::walk::progress_bar_of(grid.len() as u64);
    let timing = (args.walk, args.stop, args.push_at);
    let runs: Vec<SweepRun> = grid
        .par_iter()
        .map(|&(xv, yv)| {
            let values = [(x.axis, xv), (y.axis, yv)];
            let speed = values
                .iter()
                .find(|(a, _)| *a == Axis::Speed)
                .map_or(base_speed, |(_, v)| *v);
            let outcome = outcome(derived(&text, &file, &values, timing));
            if let Some(b) = &bar {
                b.inc(1);
            }
            SweepRun {
                x: xv,
                y: yv,
                speed,
                values: vec![yv, xv],
                outcome,
            }
        })
        .collect();
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let csv = write_table(&args.out, &runs, &[y.axis.column(), x.axis.column()])?;
    let files = output::map::write(&runs, &x, &y, &args.out)?;
    report(&runs, &csv, &files);
    Ok(())
}

/// The base scenario's text (the file, or the bundled paper.toml) with `--task-ramp` written
/// in, checked as a scenario (its errors name its file and field, or the flag).
fn prepared_base(args: &SweepArgs) -> Result<(String, PathBuf), CliError> {
    let (text, file) = base_scenario(args.scenario.as_ref())?;
    let overrides = simulation::Overrides {
        task_ramp: args.task_ramp,
        ..simulation::Overrides::default()
    };
    Scenario::from_toml_with(&text, &file, &overrides)?;
    let text = match args.task_ramp {
        None => text,
        Some(ramp) => {
            let mut doc: toml::Table = text.parse().map_err(|e| CliError::Flag {
                flag: "--scenario",
                value: file.display().to_string(),
                reason: format!("{e}"),
            })?;
            doc.insert("task_ramp".into(), ramp.into());
            toml::to_string(&doc).map_err(|e| CliError::Flag {
                flag: "--task-ramp",
                value: ramp.to_string(),
                reason: e.to_string(),
            })?
        }
    };
    Ok((text, file))
}

/// `--starts N`: the base experiment from N random standing starts (those with the centre of
/// mass in the footprint), on all cores; sweep.csv with each start's four values first and the
/// map as swing ankle x × pelvis x.
fn run_starts(args: &SweepArgs, text: &str, file: &Path, n: u32) -> Result<(), CliError> {
    let base = Scenario::from_toml(text, file)?;
    let starts = crate::robustness::random_starts(&base, n as usize, args.seed);
    crate::create_folder(&args.out)?;
    let bar = crate::walk::progress_bar_of(starts.len() as u64);
    let runs: Vec<SweepRun> = starts
        .par_iter()
        .map(|start| {
            let scenario = starting(text, file, start);
            if let Some(b) = &bar {
                b.inc(1);
            }
            SweepRun {
                x: start[3],
                y: start[0],
                speed: base.phases[0].task.speed,
                values: start.to_vec(),
                outcome: outcome(scenario),
            }
        })
        .collect();
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let csv = write_table(
        &args.out,
        &runs,
        &["pelvis_x_m", "pelvis_y_m", "trunk_rad", "swing_x_m"],
    )?;
    let title = format!(
        "Random standing starts ({} of {n} with the CM in the footprint, seed {})",
        starts.len(),
        args.seed
    );
    let files = output::map::write_scatter(&runs, &title, &args.out)?;
    report(&runs, &csv, &files);
    Ok(())
}

/// The base scenario `text` starting from `start` = [pelvis x, pelvis y, trunk, swing ankle x].
pub(crate) fn starting(text: &str, file: &Path, start: &[f64; 4]) -> Result<Scenario, String> {
    let mut doc: toml::Table = text.parse().map_err(|e| format!("{e}"))?;
    let initial: toml::Table = ["pelvis_x", "pelvis_y", "trunk", "swing_x"]
        .iter()
        .zip(start)
        .map(|(k, v)| (k.to_string(), toml::Value::from(*v)))
        .collect();
    doc.insert("initial".into(), toml::Value::Table(initial));
    let text = toml::to_string(&doc).map_err(|e| e.to_string())?;
    Scenario::from_toml(&text, file).map_err(|e| e.to_string())
}

/// The run of one scenario (or the check's refusal).
fn outcome(scenario: Result<Scenario, String>) -> SweepOutcome {
    match scenario {
        Err(reason) => SweepOutcome::Refused { reason },
        Ok(scenario) => {
            let mut stats = Statistics::new(&scenario);
            let run = simulate(&scenario, &mut stats);
            SweepOutcome::Ran(Box::new(Summary::new(&scenario, &run, &stats)))
        }
    }
}

/// Writes sweep.csv (first columns `leading`) into `out`; its path.
fn write_table(out: &Path, runs: &[SweepRun], leading: &[&str]) -> Result<PathBuf, CliError> {
    let csv = out.join("sweep.csv");
    std::fs::write(&csv, table(runs, leading)).map_err(|e| CliError::Write {
        path: csv.clone(),
        message: e.to_string(),
    })?;
    Ok(csv)
}

/// The counts of the outcomes and the files written, to stdout.
fn report(runs: &[SweepRun], csv: &Path, files: &[PathBuf]) {
    let count = |class: &str| runs.iter().filter(|r| r.class() == class).count();
    crate::say(&format!(
        "{} runs: {} walk, {} walk off the commanded speed, {} walk but are not at rest at \
         the end, {} walk with a knee past straight, {} fall, {} refused by the scenario \
         check\nwrote {} and {}\n",
        runs.len(),
        count("walks"),
        count("walks, off speed"),
        count("walks, not at rest"),
        count("walks, knee past straight"),
        count("falls"),
        count("refused"),
        csv.display(),
        files
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ));
}

/// sweep.csv: one row per run, its defining values (columns `leading`) first.
fn table(runs: &[SweepRun], leading: &[&str]) -> String {
    let mut s = format!(
        "{},outcome,fall,fall_t_s,mean_pelvis_vx_mps,speed_error_mps,zmp_min_m,\
         zmp_max_m,max_abs_torque_Nm,min_knee_offset_m,max_touch_down_speed_mps,\
         capture_steps,final_zmp_cm_m,final_max_abs_w_radps,reason\n",
        leading.join(",")
    );
    let num = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    for r in runs {
        match &r.outcome {
            SweepOutcome::Refused { reason } => {
                s += &format!("{},refused,,,,,,,,,,,,,{}\n", r.leading(), quoted(reason));
            }
            SweepOutcome::Ran(sum) => {
                let walk = sum.phases.first();
                let vx = walk.and_then(|p| p.mean_pelvis_vx);
                let torque = sum
                    .phases
                    .iter()
                    .flat_map(|p| p.max_abs_torque)
                    .fold(0.0f64, f64::max);
                let zmp = sum
                    .phases
                    .iter()
                    .fold([f64::INFINITY, f64::NEG_INFINITY], |z, p| {
                        [z[0].min(p.zmp_between[0]), z[1].max(p.zmp_between[1])]
                    });
                let knee = sum.limits.min_knee_offset[0].min(sum.limits.min_knee_offset[1]);
                let captures: usize = sum.phases.iter().map(|p| p.capture_steps).sum();
                s += &format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                    r.leading(),
                    quoted(r.class()),
                    sum.fell.kind.unwrap_or(""),
                    num(sum.fell.t),
                    num(vx),
                    num(vx.map(|v| v - r.speed)),
                    zmp[0],
                    zmp[1],
                    torque,
                    knee,
                    sum.max_touch_down_speed,
                    captures,
                    sum.final_zmp_cm_distance,
                    sum.final_max_abs_w,
                    quoted(sum.fell.reason.as_deref().unwrap_or(""))
                );
            }
        }
    }
    s
}

/// A CSV field in double quotes when it holds a comma, a quote or a line break.
fn quoted(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cell's run lasts `--stop` s after its stop step's planned end: the walking phase's
    /// last step and the stop step (which keeps the last step's duration) after `--walk`.
    #[test]
    fn a_slow_cell_is_given_its_stop_steps_time() {
        let base = simulation::PAPER;
        let file = Path::new("scenarios/paper.toml");
        let duration = |step: f64, speed: f64| {
            let values = [(Axis::Step, step), (Axis::Speed, speed)];
            derived(base, file, &values, (5.0, 3.0, 3.5))
                .unwrap()
                .duration
        };
        // 0.5 m at 0.1 m/s: 5 s steps, so two of them after the 5 s walking phase
        assert!((duration(0.5, 0.1) - 18.0).abs() < 1e-12);
        // the paper's first operating point: 1 s steps
        assert!((duration(0.4, 0.4) - 10.0).abs() < 1e-12);
        assert_eq!(stepping_time(&0.4.into(), &0.0.into()), 0.0);
        assert_eq!(stepping_time(&1.into(), &2.into()), 1.0);
    }
}
