//! The task ramp (`task_ramp`, controller::TaskChange::Ramp): a change of the walking speed
//! spread over several steps. From standing to 1 m/s with 0.5 m steps the paper's rule (the
//! whole speed at the first step) tips the biped over; the ramp walks it there, at the
//! commanded speed once reached, and stops it.

use simulation::{Outcome, Record, Recorded, Scenario, Statistics, Summary, simulate};

mod common;

/// paper.toml with one walking phase of 0.5 m at 1.0 m/s for 10 s, then a stop for 8 s,
/// and `task_ramp` (m/s per step; 0: the paper's rule).
fn scenario(ramp: f64) -> Scenario {
    let text = common::one_phase_text(0.5, 1.0, 10.0, 8.0)
        .replace("task_ramp = 0.0 ", &format!("task_ramp = {ramp} "))
        // the paper's rules: without the ramp, no capture step either
        .replace(
            "capture_step = true ",
            &format!("capture_step = {} ", ramp > 0.0),
        );
    Scenario::from_toml(&text, std::path::Path::new("ramp.toml")).unwrap()
}

fn run(s: &Scenario) -> (Outcome, Vec<Record>, Summary) {
    let (mut rec, mut stats) = (Recorded::all(), Statistics::new(s));
    let run = simulate(s, &mut (&mut rec, &mut stats));
    let summary = Summary::new(s, &run, &stats);
    (run.outcome, rec.records, summary)
}

#[test]
fn a_standing_start_to_one_metre_per_second_needs_the_ramp() {
    let (outcome, _, _) = run(&scenario(0.0));
    assert!(
        matches!(outcome, Outcome::Fell { t, .. } if t < 2.0),
        "the paper's rule: {outcome:?}"
    );
    let (outcome, records, summary) = run(&scenario(0.1));
    assert_eq!(outcome, Outcome::Completed, "ramped: {outcome:?}");
    // each step's planned speed differs from the last one's by at most 0.1 m/s, up to the
    // commanded 1.0 and down to the stop
    let mut planned = vec![records[0].planned_speed];
    for w in records.windows(2) {
        if w[1].step != w[0].step {
            planned.push(w[1].planned_speed);
        }
    }
    assert!((planned[0] - 0.1).abs() < 1e-12, "{planned:?}");
    for p in planned.windows(2) {
        assert!((p[1] - p[0]).abs() <= 0.1 + 1e-12, "{planned:?}");
    }
    assert!(planned.contains(&1.0), "{planned:?}");
    assert_eq!(*planned.last().unwrap(), 0.0, "{planned:?}");
    // at speed once there: the steps planned for 1.0 m/s average within 3 % of it
    let mean = summary.phases[0]
        .mean_pelvis_vx
        .expect("steps at the commanded speed");
    assert!((mean - 1.0).abs() < 0.03, "mean pelvis speed {mean}");
    // and at rest at the end of the stop
    assert!(
        summary.final_max_abs_w < 1e-3,
        "{}",
        summary.final_max_abs_w
    );
    assert!(summary.final_zmp_cm_distance < 1e-3);
}
