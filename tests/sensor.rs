//! The scenario's `[sensor]`: noise and delay on what the controller measures, on both plants —
//! validated like the rest of the file, repeatable with its seed, and a perfect sensor the same
//! run as none.

use std::path::Path;

use simulation::{Outcome, Record, Recorded, Scenario, ScenarioError, simulate};

/// `file` with its `[sensor]` section (the last one, if any) replaced by `sensor`.
fn scenario(file: &str, sensor: &str) -> Result<Scenario, ScenarioError> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    with_sensor(&std::fs::read_to_string(&path).unwrap(), &path, sensor)
}

/// The scenario `text` (of file `path`) with its `[sensor]` section replaced by `sensor`.
fn with_sensor(text: &str, path: &Path, sensor: &str) -> Result<Scenario, ScenarioError> {
    // the file's [sensor] section (its last) replaced by `sensor`, its foot force sensors kept
    let (text, old) = text.split_once("\n[sensor]\n").unwrap_or((text, ""));
    let feet = old
        .lines()
        .find(|l| l.starts_with("foot_force"))
        .unwrap_or("");
    Scenario::from_toml(&format!("{text}\n[sensor]\n{feet}\n{sensor}\n"), path)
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

/// The rigid foot's experiment `text` (of file `path`) with `[sensor]` `sensor`: with `off`
/// added (the remedy switched off) it tips over the footprint's edge (the plant's ZMP, the
/// rigid foot's fall check); as it is it completes, at 0.8 m/s ±5 % in the second phase (its
/// settling step, from 6 s, left out, as tests/walk.rs). `what` names the case in failures.
fn tips_over_unless_remedied(text: &str, path: &Path, sensor: &str, off: Option<&str>, what: &str) {
    if let Some(off) = off {
        let raw = with_sensor(text, path, &format!("{sensor}\n{off}"));
        let (outcome, _) = records(&raw.unwrap(), 13.0);
        assert!(
            matches!(
                outcome,
                Outcome::Fell {
                    fall: simulation::Fall::Tipping { .. },
                    ..
                }
            ),
            "{what}, {off}: {outcome:?}"
        );
    }
    let s = with_sensor(text, path, sensor).unwrap();
    let (outcome, rec) = records(&s, s.duration);
    assert_eq!(outcome, Outcome::Completed, "{what}");
    let fast: Vec<&Record> = rec.iter().filter(|r| r.t > 7.0 && r.t < 10.0).collect();
    let speed = fast.iter().map(|r| r.cm[2]).sum::<f64>() / fast.len() as f64;
    assert!((speed / 0.8 - 1.0).abs() < 0.05, "{what}: {speed} m/s");
}

/// scenarios/paper.toml's text and path.
fn paper() -> (String, std::path::PathBuf) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper.toml");
    (std::fs::read_to_string(&path).unwrap(), path)
}

/// Bad values name the field and the value: negative noise, a delay beyond the sensor's
/// history or not a whole number of ticks, a filter's time constant out of [0, 1] s.
#[test]
fn bad_sensor_settings_are_refused_with_the_field() {
    for (sensor, field, value) in [
        ("angle_noise = -0.1", "sensor.angle_noise", "-0.1"),
        ("rate_noise = 50.0", "sensor.rate_noise", "50"),
        ("delay = 0.5", "sensor.delay", "0.5"),
        ("delay = 0.0015", "sensor.delay", "0.0015"),
        ("angle_filter = -0.01", "sensor.angle_filter", "-0.01"),
        ("angle_filter = 5.0", "sensor.angle_filter", "5"),
        ("rate_filter = -0.01", "sensor.rate_filter", "-0.01"),
        ("rate_filter = 5.0", "sensor.rate_filter", "5"),
        (
            "delay_prediction = -0.001",
            "sensor.delay_prediction",
            "-0.001",
        ),
        (
            "delay_prediction = 0.0025",
            "sensor.delay_prediction",
            "0.0025",
        ),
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
/// experiment on the rigid-foot plant still completes with the measurement as it arrives
/// (`delay_prediction = 0`; measured: 2 ms tips it over the toe at 5.9 s, see README).
#[test]
fn a_one_tick_delay_still_walks_on_the_rigid_foot_unpredicted() {
    let s = scenario(
        "scenarios/paper.toml",
        "delay = 0.001\ndelay_prediction = 0.0",
    )
    .unwrap();
    let (outcome, rec) = records(&s, s.duration);
    assert_eq!(outcome, Outcome::Completed, "{outcome:?}");
    assert_eq!(rec.len(), s.ticks() + 1);
}

/// Rate noise of 0.02 rad/s (differenced encoders) with 1 mrad on the angles: the default
/// experiment on the rigid foot tips over the toe with the rates as measured
/// (`rate_filter = 0`, every seed tried) and completes through the controller's rate filter
/// (the default τ) at 0.8 m/s ±5 %.
#[test]
fn rate_noise_of_20_mrad_per_s_tips_the_walk_over_unless_the_rates_are_filtered() {
    let (text, path) = paper();
    for seed in 1..=3 {
        let noisy = format!("angle_noise = 0.001\nrate_noise = 0.02\nseed = {seed}");
        let off = Some("rate_filter = 0.0");
        tips_over_unless_remedied(&text, &path, &noisy, off, &format!("seed {seed}"));
    }
}

/// A sensor delay of 5 ms: the default experiment on the rigid foot tips over the toe with the
/// measurement as it arrives (`delay_prediction = 0`), and with the controller's delay
/// predictor (the default: over the sensor's delay) completes at 0.8 m/s ±5 % — also where the
/// plant is not the controller's model, a trunk 20 % lighter or heavier than the model file,
/// where the commanded accelerations the prediction uses are not the robot's (the mass
/// estimate off, which would take up most of that error); and with 20 ms on the nominal robot.
#[test]
fn a_sensor_delay_of_5_ms_tips_the_walk_over_unless_the_state_is_predicted() {
    let (text, path) = paper();
    for (trunk, delay) in [(1.0, 0.005), (0.8, 0.005), (1.2, 0.005), (1.0, 0.02)] {
        let text = text
            .replacen(
                "\ntrunk_mass = 1.0 ",
                &format!("\ntrunk_mass = {trunk} "),
                1,
            )
            .replacen("\nmass_estimate = 0.5 ", "\nmass_estimate = 0.0 ", 1);
        assert!(text.contains("\nmass_estimate = 0.0 "));
        assert!(text.contains(&format!("\ntrunk_mass = {trunk} ")));
        let off = (delay == 0.005).then_some("delay_prediction = 0.0");
        let what = format!("trunk ×{trunk}, {delay} s");
        tips_over_unless_remedied(&text, &path, &format!("delay = {delay}"), off, &what);
    }
}

/// Angle noise of 2 mrad, an IMU's: the default experiment on the rigid foot tips over the
/// footprint's edge with the angles as measured (`angle_filter = 0`, every seed tried) and
/// completes through the controller's angle filter (the default τ), the plant's ZMP inside the
/// footprint at every tick (the rigid foot's fall check) and the walk's speed kept.
#[test]
fn angle_noise_of_2_mrad_tips_the_walk_over_unless_the_angles_are_filtered() {
    let (text, path) = paper();
    for seed in 1..=3 {
        let noisy = format!("angle_noise = 0.002\nseed = {seed}");
        let off = Some("angle_filter = 0.0");
        tips_over_unless_remedied(&text, &path, &noisy, off, &format!("seed {seed}"));
    }
}

/// Regression: on the contact plant with 5 ms of delay and no foot force sensors the
/// constraint block gives the torque rows up (their ω̇* beyond the actuators, 10⁴–10⁶ rad/s²)
/// and the plant saturates the torques; carried into the prediction as commanded, those
/// accelerations ran it away (rates of 10³⁵ rad/s) and the controller's torques were NaN at
/// 2.003 s. The predictor is told what the saturated torques do: the run ends as the robot
/// does (it slips), never in non-finite torques.
#[test]
fn saturated_torques_do_not_run_the_prediction_away() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/contact.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replacen("\nfoot_force = true", "\nfoot_force = false", 1);
    let s = with_sensor(&text, &path, "delay = 0.005").unwrap();
    assert!(!s.sensor.foot_force);
    assert!(s.saturate_torques);
    let (outcome, rec) = records(&s, 2.5);
    assert!(
        !matches!(
            outcome,
            Outcome::Fell {
                fall: simulation::Fall::NonFiniteTorques,
                ..
            }
        ),
        "{outcome:?}"
    );
    assert!(
        rec.iter()
            .all(|r| r.q.iter().chain(&r.w).all(|v| v.abs() < 1e3))
    );
}
