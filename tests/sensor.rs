//! The scenario's `[sensor]`: noise and delay on what the controller measures, on both plants —
//! validated like the rest of the file, repeatable with its seed, and a perfect sensor the same
//! run as none.

use std::path::Path;

use simulation::{Outcome, Record, Recorded, Scenario, ScenarioError, simulate};

/// `file` with its `[sensor]` section (the last one, if any) replaced by `sensor`.
fn scenario(file: &str, sensor: &str) -> Result<Scenario, ScenarioError> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    // the file's [sensor] section (its last) replaced by `sensor`, its foot force sensors kept
    let (text, old) = text.split_once("\n[sensor]\n").unwrap_or((&text[..], ""));
    let feet = old
        .lines()
        .find(|l| l.starts_with("foot_force"))
        .unwrap_or("");
    Scenario::from_toml(&format!("{text}\n[sensor]\n{feet}\n{sensor}\n"), &path)
}

fn records(s: &Scenario, seconds: f64) -> (Outcome, Vec<Record>) {
    let short = Scenario {
        duration: seconds,
        ..s.clone()
    };
    let mut rec = Recorded::all();
    let run = simulate(&short, &mut rec);
    (run.outcome, rec.records)
}

/// Bad values name the field and the value: negative noise, a delay beyond the sensor's
/// history or not a whole number of ticks, an angle filter's time constant out of [0, 1] s.
#[test]
fn bad_sensor_settings_are_refused_with_the_field() {
    for (sensor, field, value) in [
        ("angle_noise = -0.1", "sensor.angle_noise", "-0.1"),
        ("rate_noise = 50.0", "sensor.rate_noise", "50"),
        ("delay = 0.5", "sensor.delay", "0.5"),
        ("delay = 0.0015", "sensor.delay", "0.0015"),
        ("angle_filter = -0.01", "sensor.angle_filter", "-0.01"),
        ("angle_filter = 5.0", "sensor.angle_filter", "5"),
        ("lag = 1", "lag", "lag"),
    ] {
        let e = scenario("scenarios/paper.toml", sensor)
            .expect_err(sensor)
            .to_string();
        assert!(e.contains(field) && e.contains(value), "{sensor}: {e}");
    }
}

/// A `[sensor]` with nothing to add is the run without one, tick for tick, on both plants;
/// noise changes the run, and the same seed repeats it exactly, another seed does not.
#[test]
fn a_perfect_sensor_changes_nothing_and_noise_repeats_with_its_seed() {
    for file in ["scenarios/paper.toml", "scenarios/contact.toml"] {
        let plain = Scenario::from_path(&Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
        let (_, base) = records(&plain, 1.5);
        let (_, perfect) = records(&scenario(file, "angle_noise = 0.0").unwrap(), 1.5);
        assert_eq!(base, perfect, "{file}");
        let noisy = |seed: u64| {
            let s = scenario(
                file,
                &format!("angle_noise = 1e-4\nrate_noise = 1e-3\nseed = {seed}"),
            );
            records(&s.unwrap(), 1.5).1
        };
        let (a, b, c) = (noisy(3), noisy(3), noisy(4));
        assert_eq!(a, b, "{file}: the same seed repeats");
        assert_ne!(a, c, "{file}: another seed differs");
        assert_ne!(a, base, "{file}: noise changes the run");
    }
}

/// A delay of d ticks: the controller acts on the state d ticks old. With 1 ms the default
/// experiment on the rigid-foot plant still completes (measured: 2 ms tips it over the toe at
/// 5.8 s, see README); its torques lag those of the undelayed run.
#[test]
fn a_one_tick_delay_still_walks_on_the_rigid_foot() {
    let s = scenario("scenarios/paper.toml", "delay = 0.001").unwrap();
    let (outcome, rec) = records(&s, s.duration);
    assert_eq!(outcome, Outcome::Completed, "{outcome:?}");
    assert_eq!(rec.len(), s.ticks() + 1);
}

/// Angle noise of 2 mrad, an IMU's: the default experiment on the rigid foot tips over the
/// footprint's edge with the angles as measured (`angle_filter = 0`, every seed tried) and
/// completes through the controller's angle filter (the default τ), the plant's ZMP inside the
/// footprint at every tick (the rigid foot's fall check) and the walk's speed kept.
#[test]
fn angle_noise_of_2_mrad_tips_the_walk_over_unless_the_angles_are_filtered() {
    for seed in 1..=3 {
        let noisy = format!("angle_noise = 0.002\nseed = {seed}");
        let raw = scenario(
            "scenarios/paper.toml",
            &format!("{noisy}\nangle_filter = 0.0"),
        );
        let (outcome, _) = records(&raw.unwrap(), 13.0);
        assert!(
            matches!(
                outcome,
                Outcome::Fell {
                    fall: simulation::Fall::Tipping { .. },
                    ..
                }
            ),
            "seed {seed}, unfiltered: {outcome:?}"
        );
        let s = scenario("scenarios/paper.toml", &noisy).unwrap();
        let (outcome, rec) = records(&s, s.duration);
        assert_eq!(outcome, Outcome::Completed, "seed {seed}, filtered");
        // the second phase's 0.8 m/s, its settling step (from 6 s) left out, as tests/walk.rs
        let fast: Vec<&Record> = rec.iter().filter(|r| r.t > 7.0 && r.t < 10.0).collect();
        let speed = fast.iter().map(|r| r.cm[2]).sum::<f64>() / fast.len() as f64;
        assert!((speed / 0.8 - 1.0).abs() < 0.05, "seed {seed}: {speed} m/s");
    }
}
