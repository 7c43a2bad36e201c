//! The drift guard (`zmp_drift_guard`, ControllerConfig::drift_guard): the ZMP check's
//! footprint shrunk by the ZMP's drift over the last tick. At 250 Hz the default experiment
//! tips over the toe between ticks with the fixed 4 mm margin and walks with the guard.

use simulation::{Fall, Outcome, Recorded, Scenario, simulate};

/// paper.toml at 250 Hz (two plant steps a tick, the continuous barrier at half the rate),
/// with or without the guard.
fn at_250_hz(guard: bool) -> Scenario {
    for key in [
        "rate = 1000.0 ",
        "substeps = 1 ",
        "barrier_rate = 200.0 ",
        "zmp_drift_guard = false ",
        "leg_reach = 0.96 ",
        "dt_min_ticks = 5 ",
        "sampled_barriers = true ",
    ] {
        assert!(simulation::PAPER.contains(key), "{key}");
    }
    // the paper's pelvis height and floor and the continuous barrier: with the leg reach the
    // walk completes at 250 Hz unguarded; with the floor in ticks (20 ms here) the guarded walk
    // tips at 6.04 s; with the sampled barrier gains both tip at 7.0 s
    let text = simulation::PAPER
        .replace("sampled_barriers = true ", "sampled_barriers = false ")
        .replace("leg_reach = 0.96 ", "leg_reach = 0.0 ")
        .replace("dt_min_ticks = 5 ", "dt_min_ticks = 0 ")
        .replace("rate = 1000.0 ", "rate = 250.0 ")
        .replace("substeps = 1 ", "substeps = 2 ")
        .replace("barrier_rate = 200.0 ", "barrier_rate = 125.0 ")
        .replace(
            "zmp_drift_guard = false ",
            &format!("zmp_drift_guard = {guard} "),
        );
    Scenario::from_toml(&text, std::path::Path::new("guard.toml")).unwrap()
}

#[test]
fn the_drift_guard_keeps_the_zmp_in_the_footprint_between_ticks_at_250_hz() {
    let plain = simulate(&at_250_hz(false), &mut ());
    assert!(
        matches!(
            plain.outcome,
            Outcome::Fell {
                fall: Fall::Tipping { .. },
                ..
            }
        ),
        "{:?}",
        plain.outcome
    );
    let mut rec = Recorded::all();
    let guarded = simulate(&at_250_hz(true), &mut rec);
    assert_eq!(guarded.outcome, Outcome::Completed, "{:?}", guarded.outcome);
    for r in &rec.records {
        assert!(
            r.zmp_range[0] >= -0.05 - 1e-6 && r.zmp_range[1] <= 0.2 + 1e-6,
            "t = {}: {:?}",
            r.t,
            r.zmp_range
        );
    }
}
