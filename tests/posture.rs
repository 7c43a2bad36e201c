//! The posture horizon (`posture_horizon` in a scenario, ControllerConfig::posture_horizon):
//! eq. (5)'s time to go for the pelvis height, trunk and swing-foot angles capped while
//! walking — judged on the plant's trunk, knees, floor force and ZMP.

use std::path::Path;

use simulation::{Outcome, Record, Scenario};

mod common;
use common::run;

/// The posture horizon off: eq. (5) over the step's time left (the paper's).
const OFF: (&str, &str) = ("posture_horizon = 1.0", "posture_horizon = 0.0");
/// The scenario edit to the paper's pelvis height (the leg reach off).
const PAPER_HEIGHT: (&str, &str) = ("leg_reach = 0.96", "leg_reach = 0.0");

/// The trunk's largest distance from its end angle (rad) after the first step.
fn trunk_error(s: &Scenario, rec: &[Record]) -> f64 {
    let target = s.controller.trunk.angle(s.model, 0.9);
    rec.iter()
        .filter(|r| r.step > 0)
        .fold(0.0f64, |m, r| m.max((r.trunk_angle - target).abs()))
}

/// 0.8 m steps at 0.3 m/s (2.7 s a step). Each landing pitches the trunk forwards; with eq. (5)
/// over the step's time left it is brought back by a PD of 6/7.1 /s² and 4/2.7 /s and leans
/// more than 0.15 rad past its angle (0.19 measured). With the posture's time to go at most
/// 1 s its largest error is less than 0.12 rad (0.10) and the walk completes and comes to
/// rest, every knee in front of its ankle–hip line, the floor pushing, the plant's ZMP in the
/// footprint between ticks.
#[test]
fn a_long_steps_trunk_is_held_not_only_reached_at_its_end() {
    let off = common::one_phase(0.8, 0.3, 5.0, 9.0, &[OFF]);
    let (_, rec) = run(&off);
    assert!(
        trunk_error(&off, &rec) > 0.15,
        "{}",
        trunk_error(&off, &rec)
    );

    let on = common::one_phase(0.8, 0.3, 5.0, 9.0, &[]);
    let (outcome, rec) = run(&on);
    assert_eq!(outcome, Outcome::Completed);
    assert!(trunk_error(&on, &rec) < 0.12, "{}", trunk_error(&on, &rec));
    common::physical(&rec);
    common::at_rest(&rec, "after the 0.8 m steps");
}

/// 0.8 m steps at 0.4 m/s (2 s a step) at the paper's pelvis height: without the posture
/// horizon they need the early landing (tests/capture_step.rs); with it they walk with no
/// capture step at all. (With the leg reach, paper.toml's, their landings are brought forward
/// either way.)
#[test]
fn long_steps_with_the_posture_held_need_no_capture_step() {
    let (outcome, rec) = run(&common::one_phase(0.8, 0.4, 5.0, 5.0, &[PAPER_HEIGHT]));
    assert_eq!(outcome, Outcome::Completed);
    assert!(rec.iter().all(|r| !r.capture_step), "a capture step");
    common::physical(&rec);
    let (_, rec) = run(&common::one_phase(0.8, 0.4, 5.0, 5.0, &[OFF, PAPER_HEIGHT]));
    assert!(
        rec.iter().any(|r| r.capture_step),
        "no capture step without it"
    );
}

/// The paper's experiment's steps last 1 s: the horizon at 1 s never acts (the same run to
/// the bit).
#[test]
fn the_posture_horizon_leaves_the_papers_experiment_alone() {
    let experiment = |edit: &str| {
        let text = simulation::PAPER.replacen("posture_horizon = 1.0", edit, 1);
        Scenario::from_toml(&text, Path::new("paper.toml")).unwrap()
    };
    let (outcome, on) = run(&experiment("posture_horizon = 1.0"));
    assert_eq!(outcome, Outcome::Completed);
    assert!(
        on == run(&experiment("posture_horizon = 0.0")).1,
        "it acted"
    );
}

/// A horizon outside [0, 10] s is refused naming the field and the file.
#[test]
fn a_bad_posture_horizon_is_refused_with_the_field() {
    common::refused("posture_horizon", "1.0", &["-1.0", "11.0", "nan"]);
}

/// 0.7 m steps at 1.2 m/s from standing: the reach rule lengthens the first steps to what the
/// pendulum needs, and the posture's change from the standing pose is spread over them as
/// eq. (5) plans it. Capped at 1 s as well it spends the ZMP the start needs, and the walk tips
/// over in its stop (5.8 s); kept, it completes, every knee in front of its ankle–hip line.
#[test]
fn a_lengthened_start_keeps_its_posture_time() {
    let (outcome, rec) = run(&common::one_phase(0.7, 1.2, 5.0, 4.2, &[]));
    assert_eq!(outcome, Outcome::Completed);
    assert!(rec.iter().all(|r| r.knee_offset.iter().all(|k| *k > 0.0)));
}
