//! The dwell (`dwell` in a scenario, controller::dwell_horizon): a long slow step walked by
//! stop-and-go — judged on the plant's pelvis, knees, floor force and ZMP.

use std::path::Path;

use controller::models::paper::Paper;
use controller::{BipedModel, TaskParameters, dwell_point, geometric_parameters};
use simulation::{Outcome, Record, Scenario};

mod common;
use common::{Rng, run};

/// 0.8 m steps at 0.2 m/s (4 s a step) from standing, then a stop: the sweep's cell.
fn long_slow(edits: &[(&str, &str)]) -> Scenario {
    common::one_phase(0.8, 0.2, 5.0, 11.0, edits)
}

/// The first step's records.
fn first_step(rec: &[Record]) -> impl Iterator<Item = &Record> {
    rec.iter().take_while(|r| r.step == 0)
}

/// 0.8 m steps at 0.2 m/s from standing. The step must end with the pelvis at about 0.9 m/s
/// (the exchange speed) and lasts 4 s: eq. (5)'s cubic over the whole step runs the pelvis
/// backwards first (at up to 0.6 m/s), the centre of mass leaves the heel, and the biped tips
/// over it in its first step. With the dwell the pelvis never runs backwards, stands over the
/// stance foot for more than 2 s of the first step and then goes: the walk completes and comes
/// to rest, every knee in front of its ankle–hip line, the floor pushing, the plant's ZMP in the
/// footprint between ticks.
#[test]
fn a_long_slow_step_stands_before_it_goes() {
    let (outcome, paper) = run(&long_slow(&[("dwell = true", "dwell = false")]));
    assert!(
        matches!(outcome, Outcome::Fell { t, .. } if t < 4.0),
        "the paper's cubic: {outcome:?}"
    );
    let backwards = first_step(&paper).fold(0.0f64, |m, r| m.min(r.pelvis[2]));
    assert!(backwards < -0.3, "the paper's cubic: {backwards} m/s");

    let (outcome, dwelt) = run(&long_slow(&[]));
    assert_eq!(outcome, Outcome::Completed);
    let backwards = first_step(&dwelt).fold(0.0f64, |m, r| m.min(r.pelvis[2]));
    assert!(backwards > -0.011, "the dwell: {backwards} m/s");
    let still = first_step(&dwelt)
        .filter(|r| r.pelvis[2].abs() < 0.01)
        .count();
    assert!(still > 2000, "stood {still} ticks");
    common::physical(&dwelt);
    common::at_rest(&dwelt, "after the long slow steps");
}

/// The paper's experiment has no step whose cubic reverses: the dwell never acts (the same run
/// to the bit, the posture horizon off in both).
#[test]
fn the_dwell_leaves_the_papers_experiment_alone() {
    let experiment = |dwell: &str| {
        let text = simulation::PAPER
            .replacen("dwell = true", dwell, 1)
            .replacen("posture_horizon = 1.0", "posture_horizon = 0.0", 1);
        Scenario::from_toml(&text, Path::new("paper.toml")).unwrap()
    };
    let (outcome, on) = run(&experiment("dwell = true"));
    assert_eq!(outcome, Outcome::Completed);
    assert!(on == run(&experiment("dwell = false")).1, "the dwell acted");
}

/// A dwell that is not a boolean is refused naming the field and the file.
#[test]
fn a_bad_dwell_is_refused_with_the_field() {
    let text = simulation::PAPER.replacen("dwell = true", "dwell = 1", 1);
    let e = Scenario::from_toml(&text, Path::new("bad.toml"))
        .expect_err("dwell = 1")
        .to_string();
    assert!(e.contains("dwell") && e.contains("bad.toml"), "{e}");
}

/// On random step targets (step, speed, pelvis height, trunk angle, apex height) the dwell
/// point puts the centre of mass — from the test's own body geometry, not the generated one —
/// over the footprint's middle to 1 mm, the pelvis at its end height, the swing ankle under
/// the hip at the apex. One correction instead of three fails it.
#[test]
fn the_dwell_point_puts_the_centre_of_mass_over_the_footprints_middle() {
    let p = Paper.parameters();
    let middle = 0.5 * (p.footprint_min + p.footprint_max);
    let mut rng = Rng(11);
    let mut found = 0;
    for _ in 0..500 {
        let task = TaskParameters {
            step_size: rng.uniform(0.1, 0.8),
            speed: rng.uniform(0.05, 1.2),
            pelvis_height: rng.uniform(0.8, 0.95),
            swing_height: rng.uniform(0.0, 0.05),
        };
        let trunk = rng.uniform(-0.3, 0.3);
        let targets = geometric_parameters(&task, trunk, 1.0);
        let Some(x) = dwell_point(&Paper, &targets, middle) else {
            continue;
        };
        let pose = [x, task.pelvis_height, trunk, x, task.swing_height, 0.0];
        let cm = common::pose_cm(&pose).expect("the dwell pose");
        assert!((cm[0] - middle).abs() < 1e-3, "{task:?} {trunk}: {}", cm[0]);
        found += 1;
    }
    assert!(found > 450, "{found}");
}
