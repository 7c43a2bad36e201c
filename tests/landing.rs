//! The rigid-foot plant's landing rule (`touch_down_height`, `touch_down_max_delay`,
//! simulation::TouchDownRule): a foot lands only on the floor — judged on the plant's bodies.

use simulation::{Outcome, Scenario};

mod common;
use common::recorded;

/// 0.6 m steps at 1.2 m/s for 5 s, then a stop (as `biped sweep` runs them), with
/// `touch_down_height` set.
fn fast_steps(height: f64) -> Scenario {
    let edit = format!("touch_down_height = {height} ");
    common::one_phase(
        0.6,
        1.2,
        5.0,
        4.0,
        &[("touch_down_height = 0.001 ", edit.as_str())],
    )
}

/// Regression: the capture rules bring a step's end forward while its swing foot is still
/// in the air, and the landing rule exchanged the legs at most `touch_down_max_delay` later
/// wherever the foot was: 0.6 m steps at 1.2 m/s landed a foot 8.8 mm above the floor, the
/// chain re-rooted there, and the other foot stood 8.5 mm inside the floor. A foot now lands
/// only with its lowest sole point within `touch_down_height` (1 mm) of the floor: every
/// touch-down of that walk is within 1 mm, no sole goes more than that (measured: 1.0013 mm)
/// into the floor, and the walk completes judged on the plant.
#[test]
fn a_foot_lands_only_on_the_floor() {
    let (run, rec) = recorded(&fast_steps(0.1));
    let highest = run
        .touch_downs
        .iter()
        .map(|t| t.sole_height)
        .fold(0.0, f64::max);
    let deepest = rec
        .iter()
        .map(|r| r.swing_sole)
        .fold(f64::INFINITY, f64::min);
    assert!(
        highest > 5e-3 && deepest < -5e-3,
        "10 cm allowed: landed {highest} m up, a sole {deepest} m deep"
    );

    let (run, rec) = recorded(&fast_steps(0.001));
    assert_eq!(run.outcome, Outcome::Completed, "{:?}", run.outcome);
    common::physical(&rec);
    for td in &run.touch_downs {
        assert!(
            td.sole_height <= 1e-3,
            "step {} landed {} m up",
            td.step,
            td.sole_height
        );
    }
    // re-rooted at a foot up to 1 mm above the floor, the other foot is that far into it
    for r in &rec {
        assert!(
            r.swing_sole >= -1.01e-3,
            "t = {}: sole {} m",
            r.t,
            r.swing_sole
        );
    }
}

/// A landing height outside [0, 0.1] m or not a number is refused naming the field and file.
#[test]
fn a_bad_landing_height_is_refused_with_the_field() {
    common::refused("touch_down_height", "0.001", &["-0.001", "nan", "0.2"]);
}
