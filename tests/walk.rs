//! The paper's experiment (sec. 6) end to end: the default scenario, simulated in full, judged
//! by the plant's geometry and ground reaction (not the controller's bookkeeping).

use simulation::{Fall, Outcome, Recorded, Run, Scenario, Statistics, Summary, simulate};

/// The footprint [-0.05, 0.2] m of both models.
const FOOTPRINT: [f64; 2] = [-0.05, 0.2];

fn recorded(s: &Scenario) -> (Run, Recorded) {
    let mut rec = Recorded::all();
    let run = simulate(s, &mut rec);
    (run, rec)
}

/// The run, its records and its summary (the statistics observing the same run).
fn summarised(s: &Scenario) -> (Run, Recorded, Summary) {
    let (mut rec, mut stats) = (Recorded::all(), Statistics::new(s));
    let run = simulate(s, &mut (&mut rec, &mut stats));
    let summary = Summary::new(s, &run, &stats);
    (run, rec, summary)
}

fn scenario(replacements: &[(&str, &str)], name: &str) -> Scenario {
    let mut text = simulation::PAPER.to_string();
    for (a, b) in replacements {
        assert!(text.contains(a), "{a}");
        text = text.replace(a, b);
    }
    Scenario::from_toml(&text, std::path::Path::new(name)).unwrap()
}

#[test]
fn paper_experiment_walks_stops_and_stands() {
    let scenario = Scenario::paper();
    let (run, rec, summary) = summarised(&scenario);
    assert_eq!(run.outcome, Outcome::Completed, "{:?}", run.outcome);
    let last = rec.records.last().expect("records");
    assert!((last.t - 13.0).abs() < 1e-9);

    // the plant's ZMP stays in the footprint at every tick and between ticks (every integrator
    // stage with the torques held), and the floor pushes
    for r in &rec.records {
        assert!(
            r.zmp_range[0] >= FOOTPRINT[0] && r.zmp_range[1] <= FOOTPRINT[1],
            "t = {}: ZMP between ticks in [{}, {}]",
            r.t,
            r.zmp_range[0],
            r.zmp_range[1]
        );
        assert!(r.fy_min > 0.0, "t = {}: F_y = {}", r.t, r.fy_min);
    }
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
    for r in rec.records.iter().step_by(97) {
        let trig = controller::Trig::new(&r.q);
        let e = scenario.plant.energy(&trig, &r.w);
        let total = e.kinetic + e.potential;
        assert!((r.energy - total).abs() < 1e-9 * total.abs(), "t = {}", r.t);
    }
    // 5 + 5 steps of 1 s and the stop step
    assert_eq!(run.touch_downs.len(), 11);
    the_limits_hold_on_the_bodies(&scenario, &rec);
    // the swing foot lands at rest and on the floor: slower than 0.01 m/s, its lowest sole
    // point within 0.1 mm of the floor
    for td in &run.touch_downs {
        assert!(
            td.touch_down.speed() < 0.01,
            "step {} lands at {} m/s",
            td.step,
            td.touch_down.speed()
        );
        assert!(
            td.sole_height.abs() < 1e-4,
            "step {} lands with its sole at {} m",
            td.step,
            td.sole_height
        );
    }
    // at the end at rest: ω, ω̇ ≈ 0 and the ZMP under the CM (the paper's Fig. 5 after 11 s)
    assert!(
        summary.final_max_abs_w < 1e-6,
        "{}",
        summary.final_max_abs_w
    );
    assert!(
        summary.final_max_abs_dw.is_some_and(|v| v < 1e-4),
        "{:?}",
        summary.final_max_abs_dw
    );
    assert!(summary.final_zmp_cm_distance < 1e-3);
}

/// The limits of the model file and of the scenario's `[constraints]`, judged on the plant's
/// bodies and ground reaction at every tick: no knee past straight (the knee in front of the
/// ankle–hip line, and the anatomical flexion above its limit), F_y ≥ F_min, |F_x| ≤ μ F_y,
/// |T_i| ≤ T_max,i and every joint inside its range.
fn the_limits_hold_on_the_bodies(scenario: &Scenario, rec: &Recorded) {
    let p = scenario.model.parameters();
    let c = &scenario.controller.constraints;
    let weight = p.total_mass * p.gravity;
    for r in &rec.records {
        for (leg, offset) in ["stance", "swing"].iter().zip(r.knee_offset) {
            assert!(offset > 0.0, "t = {}: {leg} knee {offset} m behind", r.t);
        }
        for k in 0..controller::DOF {
            let a = controller::JointLimits::anatomical_sign(k) * r.q[k];
            let limit = p.limits.joint(k);
            assert!(
                a >= limit.angle[0] && a <= limit.angle[1],
                "t = {}: joint {} at {a} rad outside {:?}",
                r.t,
                k + 1,
                limit.angle
            );
            assert!(
                r.torques[k].abs() <= limit.torque * (1.0 + 1e-9),
                "t = {}: T{} = {} N m",
                r.t,
                k + 1,
                r.torques[k]
            );
        }
        assert!(
            r.fy >= c.min_vertical * weight * (1.0 - 1e-9),
            "t = {}: F_y = {}",
            r.t,
            r.fy
        );
        assert!(
            r.fx.abs() <= c.friction * r.fy * (1.0 + 1e-6),
            "t = {}: |F_x| = {} > μ F_y = {}",
            r.t,
            r.fx.abs(),
            c.friction * r.fy
        );
    }
}

/// The swing foot never goes below the floor while it swings: its lowest sole point (heel or
/// toe, from the plant's geometry) is no deeper than the landing foot's height at the exchange
/// (plus 1 µm) within 50 ms of each leg exchange, and after that no deeper than 2 µm. The
/// exchange puts the landed foot level on the floor, which moves the old stance foot down by
/// the landing's height and tilt (measured: 4.5 µm below after a landing at 4.8 µm, lifted out
/// by the sole barrier within about 20 ms; the contact plant, `plant_type = "contact"`, has no
/// relabelling). The barrier holds ḧ ≥ −2λ ḣ − λ² h at each tick while the torques are held
/// over it: on the model alone a sole sliding on the floor (the stop step's swing height 0)
/// settles below it by the tick's change of its acceleration over λ², a depth that halves
/// with the tick (measured: 1.10 / 0.55 / 0.27 µm at 1 / 2 / 4 kHz; with paper.toml's model-error
/// observer 0.91 µm: its 0.2 s estimate takes out little of the held torques' error, a 0.05 s one
/// leaves 0.17 µm, a 1 s one 1.07 µm).
#[test]
fn the_swing_foot_stays_above_the_floor() {
    let at = |rate: f64, observer: bool| {
        let mut text = simulation::PAPER.replacen("rate = 1000.0 ", &format!("rate = {rate} "), 1);
        if !observer {
            text = text.replacen("model_observer = 0.2 ", "model_observer = 0.0 ", 1);
        }
        assert!(text.contains(&format!("rate = {rate} ")) && text.contains("model_observer"));
        lowest_sole(&Scenario::from_toml(&text, std::path::Path::new("rate.toml")).unwrap())
    };
    let paper = at(1000.0, true);
    eprintln!(
        "lowest swing sole point: {:e} m within 50 ms of an exchange, {:e} m after",
        paper[0], paper[1]
    );
    assert!(paper[1] >= -2e-6, "{paper:?}");
    let (fine, coarse) = (at(2000.0, false), at(1000.0, false));
    assert!(coarse[1] >= -2e-6, "the model alone: {coarse:?}");
    assert!(
        fine[1] >= 0.6 * coarse[1] - 1e-8,
        "not a discretisation error: {fine:?} at 2 kHz, {coarse:?} at 1 kHz"
    );
}

/// The lowest swing sole point of a run within 50 ms of a leg exchange and after it, m,
/// asserting the first: no deeper than the landing foot's height at the exchange plus 1 µm.
fn lowest_sole(s: &Scenario) -> [f64; 2] {
    let (run, rec) = recorded(s);
    assert_eq!(run.outcome, simulation::Outcome::Completed);
    let mut worst = [0.0f64; 2];
    for r in &rec.records {
        let last = run.touch_downs.iter().rev().find(|td| td.t <= r.t + 1e-9);
        let since = last.map_or(f64::INFINITY, |td| r.t - td.t);
        let settled = since >= 0.050;
        if let Some(td) = last.filter(|_| !settled) {
            assert!(
                r.swing_sole >= -(td.sole_height.abs() + 1e-6),
                "t = {}: swing sole {} m ({since} s after the exchange)",
                r.t,
                r.swing_sole
            );
        }
        let w = &mut worst[settled as usize];
        *w = w.min(r.swing_sole);
    }
    worst
}

/// Sec. 5's study: with the projection off (and the robot assumed not to tip) the ZMP leaves
/// the footprint in the paper's scenario; with the projection on, it does not.
#[test]
fn projection_keeps_the_zmp_inside_where_the_free_gait_leaves_it() {
    let off = scenario(
        &[
            ("projection = \"constrained\"", "projection = \"off\""),
            ("assume_no_tipping = false", "assume_no_tipping = true"),
        ],
        "off.toml",
    );
    let (_, free) = recorded(&off);
    let outside = free
        .records
        .iter()
        .filter(|r| !(r.zmp_x >= FOOTPRINT[0] && r.zmp_x <= FOOTPRINT[1]))
        .count();
    assert!(
        outside > 0,
        "the free gait should leave the footprint in this scenario"
    );
}

/// The paper's own configuration: the perpendicular projection (Fig. 3's point B, no limits),
/// the legs exchanged at the planned end of the step (no landing rule) and no swing-foot apex.
/// It walks the experiment with the ZMP inside the footprint between ticks too; its
/// touch-downs are faster than with the constraint block and landing rule: measured 0.041 m/s
/// at most (README), asserted between 0.02 and 0.06 m/s. Its knees pass straight (measured on
/// the bodies), which the constraint block prevents.
#[test]
fn the_papers_configuration_walks_and_lands_faster() {
    let paper = scenario(
        &[
            (
                "projection = \"constrained\"",
                "projection = \"perpendicular\"",
            ),
            ("touch_down_max_delay = 0.01", "touch_down_max_delay = 0.0"),
            ("swing_height = 0.02", "swing_height = 0.0"),
        ],
        "paper-configuration.toml",
    );
    let (run, rec) = recorded(&paper);
    assert_eq!(run.outcome, Outcome::Completed, "{:?}", run.outcome);
    assert!(
        rec.records
            .iter()
            .all(|r| r.zmp_range[0] >= FOOTPRINT[0] && r.zmp_range[1] <= FOOTPRINT[1])
    );
    let fastest = run
        .touch_downs
        .iter()
        .map(|t| t.touch_down.speed())
        .fold(0.0, f64::max);
    assert!(
        (0.02..0.06).contains(&fastest),
        "fastest touch-down {fastest} m/s"
    );
    let backwards = rec
        .records
        .iter()
        .map(|r| r.knee_offset[0].min(r.knee_offset[1]))
        .fold(f64::INFINITY, f64::min);
    assert!(backwards < -0.1, "knee offset {backwards} m");
}

/// A robot that is not the controller's model (the `heavy` plant under the `paper` controller)
/// falls; the run ends cleanly with the time, a physical fall variant and the state.
#[test]
fn model_mismatch_ends_in_a_reported_fall() {
    let s = scenario(
        &[("# plant = \"paper\"", "plant = \"heavy\"")],
        "mismatch.toml",
    );
    let (run, rec, summary) = summarised(&s);
    let Outcome::Fell { t, fall, state } = &run.outcome else {
        panic!("expected a fall, got {:?}", run.outcome);
    };
    assert!(*t > 0.1 && *t < 13.0, "{t}");
    assert!(
        matches!(
            fall,
            Fall::LiftOff { .. } | Fall::Tipping { .. } | Fall::Collapse { .. }
        ),
        "{fall:?}"
    );
    assert!(state.is_finite());
    assert!((rec.records.last().unwrap().t - t).abs() < 2e-3);
    assert!(summary.fell.fell && summary.fell.kind == Some(fall.kind()));
    assert_eq!(summary.fell.reason, Some(fall.to_string()));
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
    let ((a, ra), (b, rb)) = (recorded(&base), recorded(&half));
    assert_eq!(a.outcome, Outcome::Completed);
    assert_eq!(b.outcome, Outcome::Completed);
    assert_eq!(ra.records.len(), rb.records.len());
    let ticks = |r: &Run| -> Vec<f64> { r.touch_downs.iter().map(|t| t.t).collect() };
    assert_eq!(ticks(&a), ticks(&b));
    let worst = ra
        .records
        .iter()
        .zip(&rb.records)
        .flat_map(|(x, y)| x.q.iter().zip(&y.q).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "max |Δq| = {worst} rad");
    eprintln!("h = 1 ms vs 0.5 ms: max |Δq| = {worst:e} rad");
}

/// The summary is computed while the run streams: its means equal the means over the kept
/// records of the same steps.
#[test]
fn streamed_summary_equals_the_summary_of_the_records() {
    let scenario = Scenario::paper();
    let (run, rec, summary) = summarised(&scenario);
    // phase 1: whole steps after its first
    let steps: Vec<usize> = {
        let mut s: Vec<usize> = rec
            .records
            .iter()
            .filter(|r| r.phase == 1)
            .map(|r| r.step)
            .collect();
        s.dedup();
        s
    };
    let settled: Vec<_> = rec
        .records
        .iter()
        .filter(|r| {
            steps[1..].contains(&r.step) && run.touch_downs.iter().any(|t| t.step == r.step)
        })
        .collect();
    let mean = settled.iter().map(|r| r.pelvis[2]).sum::<f64>() / settled.len() as f64;
    let streamed = summary.phases[1].mean_pelvis_vx.unwrap();
    assert!((mean - streamed).abs() < 1e-12, "{mean} vs {streamed}");
    assert_eq!(summary.phases[1].steps, steps.len());
}

/// Observing a run does not change it: without an observer (no records built) the outcome and
/// the touch-downs are those of a recorded run — for the walk and for a fall.
#[test]
fn observing_does_not_change_the_run() {
    let mismatch = scenario(
        &[("# plant = \"paper\"", "plant = \"heavy\"")],
        "mismatch.toml",
    );
    for s in [Scenario::paper(), mismatch] {
        let bare = simulate(&s, &mut ());
        let (seen, rec) = recorded(&s);
        assert_eq!(bare.outcome, seen.outcome);
        assert_eq!(bare.touch_downs, seen.touch_downs);
        assert_eq!(bare.ticks, rec.records.len());
    }
}

/// The default experiment at half the controller rate (torques held 2 ms) still walks, stops
/// and keeps every limit: the barrier rate (200 /s) and the ZMP margin (4 mm) are chosen so
/// (with a 2 mm margin it tips over the toe between ticks at t = 6.03 s).
#[test]
fn the_default_experiment_walks_at_500_hz_too() {
    let s = scenario(&[("rate = 1000.0", "rate = 500.0")], "500hz.toml");
    assert_eq!(s.rate, 500.0);
    let (run, rec) = recorded(&s);
    assert_eq!(run.outcome, Outcome::Completed, "{:?}", run.outcome);
    for r in &rec.records {
        assert!(r.zmp_range[0] >= FOOTPRINT[0] && r.zmp_range[1] <= FOOTPRINT[1]);
    }
    the_limits_hold_on_the_bodies(&s, &rec);
}
