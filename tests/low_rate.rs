//! Low controller rates — judged on the plant: the barriers' gains for an answer held over a
//! tick (`sampled_barriers`), the landing within `touch_down_max_delay`, and eq. (5)'s floor
//! in controller ticks (`dt_min_ticks`).

use simulation::{Outcome, Scenario};

mod common;
use common::run;

/// paper.toml at `rate` Hz (substeps keeping the integrator step ≤ 2 ms, as `biped sweep
/// --x rate=…` sets them) with the fields of `edits` (TOML text) set.
fn at(rate: f64, edits: &[(&str, &str)]) -> Scenario {
    let (rate, substeps) = (rate.to_string(), (500.0 / rate).ceil().to_string());
    let mut fields = vec![("rate", rate.as_str()), ("substeps", substeps.as_str())];
    fields.extend_from_slice(edits);
    common::paper_set(&fields, "low_rate.toml")
}

/// The experiment at 100 Hz with the defaults completes: every knee in front of its ankle–hip
/// line, F_y > 0 from tick to tick, the plant's ZMP inside the footprint between ticks. Each
/// of the two rules it needs taken out, it tips over: the continuous barrier gains 2λ, λ²
/// (which held over 10 ms are stable only to λ = 100 /s: here 50, half the rate) tip it at
/// 10.15 s; the landing allowed 50 ms past the step's end (the foot waits for 5 mm/s while the
/// pelvis runs on, up to three ticks a step) at 10.8 s.
#[test]
fn the_experiment_walks_at_100_hz() {
    let (outcome, rec) = run(&at(100.0, &[]));
    assert_eq!(outcome, Outcome::Completed);
    common::physical(&rec);
    for edits in [
        &[("sampled_barriers", "false"), ("barrier_rate", "50.0")][..],
        &[("touch_down_max_delay", "0.05")],
    ] {
        let (outcome, _) = run(&at(100.0, edits));
        assert!(
            matches!(outcome, Outcome::Fell { t, .. } if t > 5.0),
            "{edits:?}: {outcome:?}"
        );
    }
}

/// A long slow step at 75 Hz (0.8 m at 0.3 m/s, 2.7 s a step, as `biped sweep` runs it): with
/// the paper's floor (Δt_min = 0.01 s, under a tick: a PD of natural frequency √6/Δt_min =
/// 245 rad/s against a 13 ms hold) it tips over; held to 5 ticks (67 ms) it completes, judged
/// on the plant. At 1 kHz 5 ticks are 5 ms, under dt_min: the floor is dt_min's and the
/// configuration the same.
#[test]
fn a_floor_of_five_ticks_walks_a_long_slow_step_at_75_hz() {
    let slow = |ticks: &str| {
        common::one_phase(
            0.8,
            0.3,
            5.0,
            8.4,
            &[
                ("rate = 1000.0 ", "rate = 75.0 "),
                ("substeps = 1 ", "substeps = 7 "),
                ("dt_min_ticks = 5 ", &format!("dt_min_ticks = {ticks} ")),
            ],
        )
    };
    let (outcome, _) = run(&slow("0"));
    assert!(matches!(outcome, Outcome::Fell { .. }), "{outcome:?}");
    let (outcome, rec) = run(&slow("5"));
    assert_eq!(outcome, Outcome::Completed);
    common::physical(&rec);
    let at_1k = |ticks| common::paper_with(&[("dt_min_ticks", ticks)], "low_rate.toml");
    assert_eq!(at_1k(5.0).controller, at_1k(0.0).controller);
    assert_eq!(slow("5").controller.dt_min, 5.0 / 75.0);
}

/// A negative, non-finite or over-long floor is refused naming the field and the file; so is
/// a barrier rate beyond half the controller rate with the continuous gains (`sampled_barriers
/// = false`), or beyond 1e4 /s.
#[test]
fn bad_low_rate_settings_are_refused_with_the_field() {
    common::refused("dt_min_ticks", "5", &["-1.0", "nan", "101.0"]);
    common::refused("barrier_rate", "200.0", &["0.0", "2e4", "nan"]);
    let text =
        simulation::PAPER.replacen("sampled_barriers = true ", "sampled_barriers = false ", 1);
    let text = text
        .replacen("rate = 1000.0 ", "rate = 360.0 ", 1)
        .replacen("substeps = 1 ", "substeps = 2 ", 1);
    let e = Scenario::from_toml(&text, std::path::Path::new("bad.toml"))
        .expect_err("λ = 200 /s at 360 Hz, continuous")
        .to_string();
    assert!(e.contains("barrier_rate") && e.contains("bad.toml"), "{e}");
}
