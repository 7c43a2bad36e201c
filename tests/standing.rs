//! Standing after a stop (`standing_horizon`): eq. (5)'s time to go while the biped stands,
//! judged on the plant (its ZMP from the floor's reaction, its joint rates).

use std::path::Path;

use simulation::{Outcome, Record, Recorded, Scenario, simulate};

mod common;

/// 0.1 m steps at 0.4 m/s for 5 s, stopped; the run ends 3 s after the stop step's planned end
/// (`biped sweep`'s window), with `standing_horizon` set to `horizon` s; with paper.toml's
/// foot force sensors and model-error observer (`sensed`) or without (the paper's controller:
/// joint angles and rates measured, the model alone).
fn short_fast_stop(horizon: f64, sensed: bool) -> (Outcome, Vec<Record>) {
    let text = common::one_phase_text(0.1, 0.4, 5.0, 3.5);
    assert!(text.contains("standing_horizon = 0.1 ") && text.contains("model_observer = 0.2 "));
    let text = text.replacen(
        "standing_horizon = 0.1 ",
        &format!("standing_horizon = {horizon} "),
        1,
    );
    let text = if sensed {
        text
    } else {
        text.replacen("model_observer = 0.2 ", "model_observer = 0.0 ", 1)
            .replacen("mass_estimate = 0.5 ", "mass_estimate = 0.0 ", 1)
            .replacen("foot_force = true ", "foot_force = false ", 1)
    };
    let s = Scenario::from_toml(&text, Path::new("short_fast_stop.toml")).unwrap();
    let mut rec = Recorded::all();
    let outcome = simulate(&s, &mut rec).outcome;
    (outcome, rec.records)
}

/// Ticks after `from` s with the plant's ZMP within 1 cm of the footprint's heel and of its
/// toe ([−0.05, 0.2] m).
fn at_the_edges(rec: &[Record], from: f64) -> [usize; 2] {
    let late = || rec.iter().filter(move |r| r.t > from);
    [
        late().filter(|r| r.zmp_x < -0.04).count(),
        late().filter(|r| r.zmp_x > 0.19).count(),
    ]
}

/// Regression: the paper's standing law (eq. (5) aimed Δt_min = 0.01 s ahead: a PD of
/// 6/Δt_min² = 60 000 /s²) asks more than the footprint gives for any small error, and the
/// ZMP block's answer is bang-bang: stopped from 0.1 m steps at 0.4 m/s the biped rocks from
/// heel to toe, its ZMP at both edges in the last two seconds and still in the last second
/// (measured: at them until 8.2 s of the 8.5 s run; with the continuous barrier gains,
/// `sampled_barriers = false`, until the end, 8 cm from rest). Aimed 0.1 s ahead (paper.toml) the same stop stands still: the ZMP never reaches an
/// edge after the first 1.5 s and the run ends at rest (ZMP under the CM, ω = 0) — on the
/// paper's controller (joint angles and rates measured, the model alone) and with paper.toml's
/// foot force sensors and model-error observer (with which the paper's law does not rock this
/// stop either: measured, 0 / 0 ticks at the edges; the sensors' stance-ankle bound alone
/// stops it).
#[test]
fn the_papers_stiff_standing_law_rocks_a_stopped_biped_heel_to_toe() {
    let (outcome, rec) = short_fast_stop(0.0, false);
    assert_eq!(outcome, Outcome::Completed);
    let [heel, toe] = at_the_edges(&rec, 6.5);
    assert!(
        heel > 100 && toe > 100,
        "standing_horizon 0: {heel} / {toe} ticks at the edges"
    );
    let [heel, toe] = at_the_edges(&rec, 7.5);
    assert!(
        heel > 100 && toe > 100,
        "standing_horizon 0, last second: {heel} / {toe} ticks at the edges"
    );

    for sensed in [false, true] {
        let (outcome, rec) = short_fast_stop(0.1, sensed);
        assert_eq!(outcome, Outcome::Completed);
        assert_eq!(at_the_edges(&rec, 6.5), [0, 0], "sensed {sensed}");
        common::at_rest(&rec, "standing_horizon 0.1");
    }
}
