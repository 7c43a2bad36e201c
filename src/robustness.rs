//! `biped robustness`: the robustness table of a scenario, measured — the largest push at the
//! trunk survived forwards and backwards (bisection to 0.1 N s), the lowest controller rate
//! that walks, the share of random standing starts (CM inside the footprint) that complete the
//! experiment, the largest sensor delay, angle noise and rate noise survived, the plant's mass
//! factors that walk, and on the contact plant the floor steps down and up that walk. Every run
//! is the scenario file with one field changed, validated as any scenario; the numbers go to
//! robustness.json.

use std::path::PathBuf;

use clap::Args;
use rayon::prelude::*;
use serde::Serialize;
use simulation::{Outcome, PlantType, Scenario, simulate};

use crate::error::CliError;

/// The angle noises tried (standard deviations, rad): from an encoder's to a cheap IMU's.
pub const ANGLE_NOISES: [f64; 8] = [0.0, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2];

/// The rate noises tried (standard deviations, rad/s).
pub const RATE_NOISES: [f64; 9] = [0.0, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2, 0.1, 0.2];

/// Noise seeds tried per noise level (a level survives when every seed completes).
pub const NOISE_SEEDS: u64 = 3;

/// The sensor delays tried, ticks, smallest first (a delay survives when it and every smaller
/// one walk); at most [`simulation::MAX_DELAY`].
pub const DELAYS: [usize; 14] = [0, 1, 2, 3, 4, 5, 7, 10, 15, 20, 30, 50, 70, 100];

/// Arguments of `biped robustness`.
#[derive(Args, Debug)]
pub struct RobustnessArgs {
    /// The scenario file (TOML). Default: the bundled scenarios/paper.toml.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// When the push starts, s (default: mid-step of the fourth step at 0.4 m/s).
    #[arg(long, default_value_t = 3.5)]
    push_at: f64,
    /// How long the push lasts, s.
    #[arg(long, default_value_t = 0.1)]
    push_duration: f64,
    /// Random standing starts drawn.
    #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    samples: u32,
    /// Seed of the random starts; the sensor noise is tried with the seeds SEED, SEED + 1 and
    /// SEED + 2 (their low 63 bits).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output folder, created if missing.
    #[arg(long, default_value = "out/robustness")]
    out: PathBuf,
}

/// The measured table.
#[derive(Debug, Clone, Serialize)]
pub struct Robustness {
    /// The scenario file.
    pub scenario: String,
    /// Largest impulse at the trunk survived forwards (+x), N s (`None`: the first try falls).
    pub push_forwards: Option<f64>,
    /// The same backwards (−x).
    pub push_backwards: Option<f64>,
    /// The controller rates tried, Hz, and whether each walked.
    pub rates: Vec<(f64, bool)>,
    /// Random starts with the CM inside the footprint, and how many of them complete.
    pub starts_inside: usize,
    /// See `starts_inside`.
    pub starts_completed: usize,
    /// Starts drawn.
    pub starts_drawn: usize,
    /// The starts that did not complete: [pelvis x, pelvis y, trunk, swing ankle x] (m, rad)
    /// and how the run ended.
    pub starts_failed: Vec<([f64; 4], String)>,
    /// Largest sensor delay survived, ticks (of [`DELAYS`]; the controller's delay predictor
    /// as the scenario sets it, by default over the delay).
    pub delay_ticks: Option<usize>,
    /// Largest angle noise survived, rad (of [`ANGLE_NOISES`]): it and every smaller level
    /// complete with each of the [`NOISE_SEEDS`] seeds.
    pub angle_noise: Option<f64>,
    /// Largest rate noise survived, rad/s (of [`RATE_NOISES`]), as `angle_noise`.
    pub rate_noise: Option<f64>,
    /// The plant's trunk mass (and inertia) factors tried against the controller's model
    /// (`[plant_error]`), and whether each walked.
    pub trunk_mass: Vec<(f64, bool)>,
    /// The widest range of trunk mass factors around 1 in which every one tried walks.
    pub trunk_mass_range: [f64; 2],
    /// The plant's factors on every body's mass (and inertia) tried against the controller's
    /// model (`[plant_error]`, all four body kinds), and whether each walked.
    pub mass: Vec<(f64, bool)>,
    /// The widest range of those factors around 1 in which every one tried walks.
    pub mass_range: [f64; 2],
    /// The floor steps tried (m, + up: the floor beyond an edge, `biped sweep`'s floor_step)
    /// and whether each walked at every edge of [`FLOOR_EDGES`]; `None` on the rigid foot,
    /// whose floor is the model's.
    pub floor_step: Option<Vec<(f64, bool)>>,
    /// The widest [down, up] range around the level floor in which every step tried walks.
    pub floor_step_range: Option<[f64; 2]>,
}

/// The floor steps `biped robustness` tries on the contact plant, m (+: up).
pub const FLOOR_STEPS: [f64; 9] = [
    -0.03, -0.02, -0.015, -0.01, -0.005, 0.005, 0.01, 0.015, 0.02,
];

/// Where those steps' edges are tried, m from the standing start: between two footholds of the
/// bundled contact scenarios' 0.4 m steps and of their 0.8 m steps.
pub const FLOOR_EDGES: [f64; 2] = [1.45, 3.25];

/// The trunk mass factors `biped robustness` tries.
const TRUNK_MASS: [f64; 14] = [
    0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 1.05, 1.1, 1.15, 1.2, 1.3, 1.5, 2.0,
];

/// The factors on every body's mass `biped robustness` tries.
const MASS: [f64; 12] = [0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.05, 1.1, 1.2, 1.4, 1.6, 1.8];

/// The base scenario's text with `edit` applied to its TOML table, validated.
fn derived(
    base: &str,
    file: &std::path::Path,
    edit: impl FnOnce(&mut toml::Table),
) -> Option<Scenario> {
    let mut doc: toml::Table = base.parse().ok()?;
    edit(&mut doc);
    let text = toml::to_string(&doc).ok()?;
    Scenario::from_toml(&text, file).ok()
}

/// Whether `s` completes.
fn walks(s: &Scenario) -> bool {
    simulate(s, &mut ()).outcome == Outcome::Completed
}

/// How `s` ends: `None` when it completes, else the fall.
fn ending(s: &Scenario) -> Option<String> {
    match simulate(s, &mut ()).outcome {
        Outcome::Completed => None,
        Outcome::Fell { t, fall, .. } => Some(format!("at {t:.3} s: {fall}")),
    }
}

/// Sets `key` of the section `section` of `doc` to `value`, the section's other fields kept
/// (the base's foot force sensors and seed, its other mass factors); the section made if
/// missing.
fn set(doc: &mut toml::Table, section: &str, key: &str, value: toml::Value) {
    if let Some(t) = doc
        .entry(section)
        .or_insert_with(|| table(&[]))
        .as_table_mut()
    {
        t.insert(key.into(), value);
    }
}

fn table(pairs: &[(&str, toml::Value)]) -> toml::Value {
    toml::Value::Table(
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect(),
    )
}

/// Runs `biped robustness`.
pub fn run(args: &RobustnessArgs) -> Result<(), CliError> {
    let (text, file) = crate::sweep::base_scenario(args.scenario.as_ref())?;
    let base = Scenario::from_toml(&text, &file)?;
    for (flag, v, hi) in [
        ("--push-at", args.push_at, base.duration),
        ("--push-duration", args.push_duration, 5.0),
    ] {
        if !(v.is_finite() && v > 0.0 && v <= hi) {
            return Err(CliError::Flag {
                flag,
                value: v.to_string(),
                reason: format!("must be a time in s, 0 < t ≤ {hi}"),
            });
        }
    }
    crate::create_folder(&args.out)?;
    let pushed = |impulse: f64| {
        derived(&text, &file, |doc| {
            let push = table(&[
                ("start", args.push_at.into()),
                ("duration", args.push_duration.into()),
                (
                    "force",
                    toml::Value::Array(vec![(impulse / args.push_duration).into(), 0.0.into()]),
                ),
                ("body", "trunk".into()),
            ]);
            doc.insert("push".into(), toml::Value::Array(vec![push]));
        })
        .is_some_and(|s| walks(&s))
    };
    let (push_forwards, push_backwards) = rayon::join(
        || largest_survived(pushed),
        || largest_survived(|i| pushed(-i)),
    );
    let rates: Vec<(f64, bool)> = [1000.0, 500.0, 250.0, 200.0, 100.0, 50.0]
        .par_iter()
        .map(|&rate| {
            // substeps (and a continuous barrier's rate) as validation asks, as `biped sweep --x
            // rate=…` does
            let s = derived(&text, &file, |doc| {
                crate::sweep::Axis::Rate.apply(doc, rate, args.push_at)
            });
            (rate, s.is_some_and(|s| walks(&s)))
        })
        .collect();
    let starts = random_starts(&base, args.samples as usize, args.seed);
    let endings: Vec<Option<String>> = starts
        .par_iter()
        .map(|start| {
            crate::sweep::starting(&text, &file, start)
                .map_or(Some("refused by the scenario check".into()), |s| ending(&s))
        })
        .collect();
    let sensed = |key: &str, v: toml::Value| {
        derived(&text, &file, |doc| set(doc, "sensor", key, v)).is_some_and(|s| walks(&s))
    };
    let delays: Vec<bool> = DELAYS
        .par_iter()
        .map(|&d| sensed("delay", (d as f64 / base.rate).into()))
        .collect();
    // each factor of `factors` on the plant's `bodies` (their `[plant_error]` mass keys)
    let mass_runs = |factors: &[f64], bodies: &[&str]| -> Vec<(f64, bool)> {
        factors
            .par_iter()
            .map(|&f| {
                let s = derived(&text, &file, |doc| {
                    for body in bodies {
                        set(doc, "plant_error", &format!("{body}_mass"), f.into());
                    }
                });
                (f, s.is_some_and(|s| walks(&s)))
            })
            .collect()
    };
    let trunk_mass = mass_runs(&TRUNK_MASS, &["trunk"]);
    let mass = mass_runs(&MASS, &crate::sweep::BODY_KINDS);
    let floor_step = matches!(base.plant_type, PlantType::Contact(_)).then(|| {
        let runs: Vec<(f64, f64)> = FLOOR_STEPS
            .iter()
            .flat_map(|&h| FLOOR_EDGES.iter().map(move |&x| (h, x)))
            .collect();
        let ok: Vec<bool> = runs
            .par_iter()
            .map(|&(h, x)| {
                derived(&text, &file, |doc| {
                    crate::sweep::Axis::FloorAt.apply(doc, x, args.push_at);
                    crate::sweep::Axis::FloorStep.apply(doc, h, args.push_at);
                })
                .is_some_and(|s| walks(&s))
            })
            .collect();
        let steps = FLOOR_STEPS.iter().zip(ok.chunks(FLOOR_EDGES.len()));
        steps
            .map(|(&h, at)| (h, at.iter().all(|&w| w)))
            .collect::<Vec<_>>()
    });
    let largest = |key: &str, levels: &[f64]| {
        let runs: Vec<(f64, u64)> = levels
            .iter()
            .flat_map(|&n| (0..NOISE_SEEDS).map(move |i| (n, args.seed.wrapping_add(i))))
            .collect();
        let ok: Vec<bool> = runs
            .par_iter()
            .map(|&(n, seed)| {
                derived(&text, &file, |doc| {
                    set(doc, "sensor", key, n.into());
                    // a TOML integer is an i64: the seed's low 63 bits
                    set(
                        doc,
                        "sensor",
                        "seed",
                        ((seed & i64::MAX as u64) as i64).into(),
                    );
                })
                .is_some_and(|s| walks(&s))
            })
            .collect();
        survived(levels, &ok, NOISE_SEEDS as usize)
    };
    let r = Robustness {
        scenario: file.display().to_string(),
        push_forwards,
        push_backwards,
        rates,
        starts_inside: starts.len(),
        starts_completed: endings.iter().filter(|e| e.is_none()).count(),
        starts_drawn: args.samples as usize,
        starts_failed: starts
            .iter()
            .zip(&endings)
            .filter_map(|(s, e)| e.clone().map(|e| (*s, e)))
            .collect(),
        delay_ticks: survived(&DELAYS, &delays, 1),
        angle_noise: largest("angle_noise", &ANGLE_NOISES),
        rate_noise: largest("rate_noise", &RATE_NOISES),
        trunk_mass_range: contiguous(&trunk_mass, 1.0),
        trunk_mass,
        mass_range: contiguous(&mass, 1.0),
        mass,
        floor_step_range: floor_step.as_deref().map(|tried| contiguous(tried, 0.0)),
        floor_step,
    };
    let path = args.out.join("robustness.json");
    let json = serde_json::to_string_pretty(&r).expect("serialisable");
    std::fs::write(&path, json + "\n").map_err(|e| CliError::Write {
        path: path.clone(),
        message: e.to_string(),
    })?;
    crate::say(&text_of(&r));
    crate::say(&format!("wrote {}\n", path.display()));
    Ok(())
}

/// The largest of `levels` (smallest first) that survived: it and every smaller level walked
/// in each of its `runs` runs (`walked`: `runs` per level, in the levels' order).
fn survived<T: Copy>(levels: &[T], walked: &[bool], runs: usize) -> Option<T> {
    levels
        .iter()
        .zip(walked.chunks(runs.max(1)))
        .take_while(|(_, level)| level.iter().all(|&ok| ok))
        .last()
        .map(|(n, _)| *n)
}

/// The widest [lo, hi] around `centre` (the scenario itself, taken to walk: a factor of 1, a
/// level floor) such that every value of `tried` (increasing) inside it walked.
fn contiguous(tried: &[(f64, bool)], centre: f64) -> [f64; 2] {
    let mut lo = centre;
    for &(f, ok) in tried.iter().filter(|(f, _)| *f < centre).rev() {
        if !ok {
            break;
        }
        lo = f;
    }
    let mut hi = centre;
    for &(f, ok) in tried.iter().filter(|(f, _)| *f > centre) {
        if !ok {
            break;
        }
        hi = f;
    }
    [lo, hi]
}

/// The largest impulse (N s, to 0.1) for which `survives` holds, scanning 1 N s steps up to
/// 200 N s and bisecting the last step; `None` when 1 N s already falls.
fn largest_survived(survives: impl Fn(f64) -> bool) -> Option<f64> {
    let mut lo = 0.0;
    let mut hi = None;
    for i in 1..=200 {
        if survives(i as f64) {
            lo = i as f64;
        } else {
            hi = Some(i as f64);
            break;
        }
    }
    let Some(mut hi) = hi else { return Some(lo) };
    while hi - lo > 0.1 + 1e-9 {
        let mid = ((lo + hi) * 0.5 * 10.0).round() / 10.0;
        if mid <= lo || mid >= hi {
            break;
        }
        if survives(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo > 0.0).then_some(lo)
}

/// `samples` standing starts drawn uniformly (pelvis x −0.1…0.2 m, height 0.80…0.95 of the leg,
/// trunk −0.3…0.3 rad, swing ankle x −0.3…0.3 m; splitmix64 of `seed`), kept when the legs can
/// reach and the centre of mass lies inside the footprint.
pub(crate) fn random_starts(base: &Scenario, samples: usize, seed: u64) -> Vec<[f64; 4]> {
    let model = base.model;
    let p = model.parameters();
    let mut state = seed ^ 0x9E37_79B9_7F4A_7C15;
    let mut uniform = |lo: f64, hi: f64| {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    };
    (0..samples)
        .filter_map(|_| {
            let leg = p.leg_length();
            let start = [
                uniform(-0.1, 0.2),
                uniform(0.80, 0.95) * leg,
                uniform(-0.3, 0.3),
                uniform(-0.3, 0.3),
            ];
            let q = controller::standing_pose(model, [start[0], start[1]], start[2], start[3])?;
            let cm = model.centre_of_mass(&controller::Trig::new(&q), &[0.0; controller::DOF]);
            let x = cm.position[0];
            (x >= p.footprint_min && x <= p.footprint_max).then_some(start)
        })
        .collect()
}

/// "0.5 yes, 0.6 no, …" of factors tried.
fn factors(tried: &[(f64, bool)]) -> String {
    tried
        .iter()
        .map(|(f, ok)| format!("{f} {}", if *ok { "yes" } else { "no" }))
        .collect::<Vec<_>>()
        .join(", ")
}

fn text_of(r: &Robustness) -> String {
    let n = |v: Option<f64>, unit: &str| v.map_or("none".into(), |v| format!("{v:.1} {unit}"));
    let lowest = r
        .rates
        .iter()
        .filter(|(_, ok)| *ok)
        .map(|(rate, _)| *rate)
        .fold(f64::INFINITY, f64::min);
    format!(
        "scenario {}\nlargest push at the trunk survived: forwards {}, backwards {}\n\
         controller rates that walk: {} (lowest {} Hz)\n\
         random standing starts with the CM inside the footprint: {} of {} drawn, {} complete\n\
         largest sensor delay survived: {} ticks; largest noise survived: angles {} rad, \
         rates {} rad/s\n\
         plant trunk mass × {}: every factor from {} to {} walks\n\
         plant mass (every body) × {}: every factor from {} to {} walks\n{}",
        r.scenario,
        n(r.push_forwards, "N s"),
        n(r.push_backwards, "N s"),
        r.rates
            .iter()
            .map(|(rate, ok)| format!("{rate} Hz {}", if *ok { "yes" } else { "no" }))
            .collect::<Vec<_>>()
            .join(", "),
        lowest,
        r.starts_inside,
        r.starts_drawn,
        r.starts_completed,
        r.delay_ticks.map_or("none".into(), |d| d.to_string()),
        r.angle_noise.map_or("none".into(), |v| format!("{v}")),
        r.rate_noise.map_or("none".into(), |v| format!("{v}")),
        factors(&r.trunk_mass),
        r.trunk_mass_range[0],
        r.trunk_mass_range[1],
        factors(&r.mass),
        r.mass_range[0],
        r.mass_range[1],
        match (&r.floor_step, r.floor_step_range) {
            (Some(tried), Some([down, up])) => format!(
                "floor step (m, + up, edges at {FLOOR_EDGES:?} m) {}: every step from {down} to \
                 {up} walks\n",
                factors(tried)
            ),
            _ => "floor steps: not tried (the rigid foot stands on the model's floor)\n".into(),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::survived;

    /// A level survives when every run of it and of each smaller level walked: one seed that
    /// falls at a level ends the count there, whatever larger levels did.
    #[test]
    fn a_level_survives_only_when_every_run_of_it_and_below_walked() {
        let levels = [0.0, 1.0, 2.0, 5.0];
        let (t, f) = (true, false);
        assert_eq!(
            survived(&levels, &[t, t, t, t, t, t, t, t, t, t, t, t], 3),
            Some(5.0)
        );
        // the second seed of level 2 falls: 1 survived, though 5 walked in every seed
        assert_eq!(
            survived(&levels, &[t, t, t, t, t, t, t, f, t, t, t, t], 3),
            Some(1.0)
        );
        // the first level's third seed falls: none survived
        assert_eq!(
            survived(&levels, &[t, t, f, t, t, t, t, t, t, t, t, t], 3),
            None
        );
        // one run a level (the delays)
        assert_eq!(survived(&[0usize, 1, 2, 3], &[t, t, f, t], 1), Some(1));
    }
}
