//! The paper's experiment (sec. 6) end to end: the default scenario, simulated in full.

use controller::simulation::run::{Outcome, simulate};
use controller::simulation::scenario::Scenario;
use controller::simulation::summary::Summary;

#[test]
fn paper_experiment_walks_stops_and_stands() {
    let scenario = Scenario::paper();
    let run = simulate(&scenario, |_| {});
    assert_eq!(run.outcome, Outcome::Completed, "{:?}", run.outcome);
    let last = run.records.last().expect("records");
    assert!((last.t - 13.0).abs() < 1e-9);

    // the ZMP stays in the footprint [-0.05, 0.2] at every tick
    for r in &run.records {
        assert!(
            r.zmp_x >= -0.05 && r.zmp_x <= 0.2,
            "t = {}: zmp_x = {}",
            r.t,
            r.zmp_x
        );
    }
    let summary = Summary::new(&scenario, &run);
    // after the settling step of each walking phase, the mean speeds are within 3 %
    for (phase, speed) in [(0, 0.4), (1, 0.8)] {
        let p = &summary.phases[phase];
        for (what, v) in [("pelvis", p.mean_pelvis_vx), ("CM", p.mean_cm_vx)] {
            let v = v.expect("whole steps after the first");
            assert!(
                (v - speed).abs() < 0.03 * speed,
                "phase {phase}: mean {what} vx {v} vs {speed}"
            );
        }
    }
    // the recorded energy (½ωᵀMω + g m y_cm from the tick's terms) is the generated energy
    for r in run.records.iter().step_by(97) {
        let trig = controller::model::Trig::new(&r.q);
        let e = scenario.plant.energy(&trig, &r.w);
        let total = e.kinetic + e.potential;
        assert!((r.energy - total).abs() < 1e-9 * total.abs(), "t = {}", r.t);
    }
    // 5 + 5 steps of 1 s and the stop step
    assert_eq!(run.touch_downs.len(), 11);
    // the swing foot lands at rest: below 0.01 m/s at every touch-down
    for td in &run.touch_downs {
        assert!(
            td.touch_down.speed() < 0.01,
            "step {} lands at {} m/s",
            td.step,
            td.touch_down.speed()
        );
    }
    // at the end at rest: ω, ω̇ ≈ 0 and the ZMP under the CM (the paper's Fig. 5 after 11 s)
    assert!(
        summary.final_max_abs_w < 1e-6,
        "{}",
        summary.final_max_abs_w
    );
    assert!(
        summary.final_max_abs_dw < 1e-4,
        "{}",
        summary.final_max_abs_dw
    );
    assert!(summary.final_zmp_cm_distance < 1e-3);
}

/// Sec. 5's study: with the projection off (and the robot assumed not to tip) the ZMP leaves
/// the footprint in the paper's scenario; with the projection on, it does not.
#[test]
fn projection_keeps_the_zmp_inside_where_the_free_gait_leaves_it() {
    let text = controller::simulation::scenario::PAPER
        .replace("projection = \"swing-protected\"", "projection = \"off\"")
        .replace("assume_no_tipping = false", "assume_no_tipping = true");
    let off = Scenario::from_toml(&text, std::path::Path::new("off.toml")).unwrap();
    let free = simulate(&off, |_| {});
    let outside = free
        .records
        .iter()
        .filter(|r| !(r.zmp_x >= -0.05 && r.zmp_x <= 0.2))
        .count();
    assert!(
        outside > 0,
        "the free gait should leave the footprint in this scenario"
    );
    let on = simulate(&Scenario::paper(), |_| {});
    assert!(
        on.records
            .iter()
            .all(|r| r.zmp_x >= -0.05 && r.zmp_x <= 0.2)
    );
}

/// A robot that is not the controller's model (the `heavy` plant under the `paper` controller)
/// falls; the run ends cleanly with the time, the reason and the state, and its records up to
/// then.
#[test]
fn model_mismatch_ends_in_a_reported_fall() {
    let text =
        controller::simulation::scenario::PAPER.replace("# plant = \"paper\"", "plant = \"heavy\"");
    let s = Scenario::from_toml(&text, std::path::Path::new("mismatch.toml")).unwrap();
    let run = simulate(&s, |_| {});
    let Outcome::Fell { t, reason, state } = &run.outcome else {
        panic!("expected a fall, got {:?}", run.outcome);
    };
    assert!(*t > 0.5 && *t < 13.0, "{t}");
    assert!(
        reason.contains("lift-off") || reason.contains("tipping") || reason.contains("collapse"),
        "{reason}"
    );
    assert!(state.is_finite());
    assert!((run.records.last().unwrap().t - t).abs() < 2e-3);
    let summary = Summary::new(&s, &run);
    assert!(summary.fell.fell && summary.fell.reason.as_deref() == Some(reason.as_str()));
}

/// The default integrator step is converged: over the whole walk, halving h (two plant steps
/// per 1 ms tick) moves no joint angle by 1e-6 rad, and the touch-downs happen at the same ticks.
#[test]
fn halving_the_integrator_step_changes_the_walk_by_less_than_a_microradian() {
    let base = Scenario::paper();
    assert_eq!(base.substeps, 1, "the default is one plant step per tick");
    let half = Scenario {
        substeps: 2,
        ..base.clone()
    };
    let (a, b) = (simulate(&base, |_| {}), simulate(&half, |_| {}));
    assert_eq!(a.outcome, Outcome::Completed);
    assert_eq!(b.outcome, Outcome::Completed);
    assert_eq!(a.records.len(), b.records.len());
    let ticks = |r: &controller::simulation::run::Run| -> Vec<f64> {
        r.touch_downs.iter().map(|t| t.t).collect()
    };
    assert_eq!(ticks(&a), ticks(&b));
    let worst = a
        .records
        .iter()
        .zip(&b.records)
        .flat_map(|(x, y)| x.q.iter().zip(&y.q).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "max |Δq| = {worst} rad");
    eprintln!("h = 1 ms vs 0.5 ms: max |Δq| = {worst:e} rad");
}
