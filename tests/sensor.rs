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
/// history or not a whole number of ticks.
#[test]
fn bad_sensor_settings_are_refused_with_the_field() {
    for (sensor, field, value) in [
        ("angle_noise = -0.1", "sensor.angle_noise", "-0.1"),
        ("rate_noise = 50.0", "sensor.rate_noise", "50"),
        ("delay = 0.5", "sensor.delay", "0.5"),
        ("delay = 0.0015", "sensor.delay", "0.0015"),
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
