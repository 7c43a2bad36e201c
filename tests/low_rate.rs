//! Eq. (5)'s floor in controller ticks (`dt_min_ticks` in a scenario): at low controller rates
//! the floored law is held for a tick — judged on the plant.

use simulation::{Outcome, Scenario};

mod common;
use common::run;

/// paper.toml at `rate` Hz (substeps keeping the integrator step ≤ 2 ms, the barrier at half
/// the rate, as `biped sweep --x rate=…` sets them) with `dt_min_ticks` set.
fn at(rate: f64, ticks: f64) -> Scenario {
    common::paper_with(
        &[
            ("rate", rate),
            ("substeps", (500.0 / rate).ceil()),
            ("barrier_rate", 0.5 * rate),
            ("dt_min_ticks", ticks),
        ],
        "low_rate.toml",
    )
}

/// At 150 Hz the paper's floor (Δt_min = 0.01 s, 1.5 ticks: a PD of natural frequency
/// √6/Δt_min = 245 rad/s against a 6.7 ms hold) tips the walk over in the 0.8 m/s phase; held to
/// 5 ticks (33 ms) the experiment completes, judged on the plant (every knee in front of its
/// ankle–hip line, F_y > 0 from tick to tick, the plant's ZMP inside the footprint between
/// ticks). At 1 kHz 5 ticks are 5 ms, under dt_min: the floor is dt_min's and the run the same.
#[test]
fn a_floor_of_five_ticks_walks_the_experiment_at_150_hz() {
    let (outcome, _) = run(&at(150.0, 0.0));
    assert!(matches!(outcome, Outcome::Fell { .. }), "{outcome:?}");
    let (outcome, rec) = run(&at(150.0, 5.0));
    assert_eq!(outcome, Outcome::Completed);
    common::physical(&rec);
    assert_eq!(at(1000.0, 5.0).controller, at(1000.0, 0.0).controller);
    assert_eq!(at(150.0, 5.0).controller.dt_min, 5.0 / 150.0);
}

/// A negative, non-finite or over-long floor is refused naming the field and the file.
#[test]
fn a_bad_floor_in_ticks_is_refused_with_the_field() {
    common::refused("dt_min_ticks", "5", &["-1.0", "nan", "101.0"]);
}
