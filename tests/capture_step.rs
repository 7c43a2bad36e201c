//! The capture step (`capture_step` in a scenario, controller::CaptureStep): the closed-form
//! aim against an integrated pendulum, and the rule on the plants — judged by the plant's
//! physics (its ZMP between ticks, the contact forces), not by the controller's plan.

use std::path::Path;

use controller::{CaptureState, CaptureStep, GAIT_SAMPLES, GaitMemory, GaitTargets, REACH_LONGEST};
use simulation::{
    Outcome, Record, Recorded, Scenario, ScenarioError, Statistics, Summary, simulate,
};

mod common;

/// `file` with its text edited by (find, replace) pairs and `extra` appended.
fn scenario(file: &str, edits: &[(&str, &str)], extra: &str) -> Result<Scenario, ScenarioError> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (find, replace) in edits {
        assert!(text.contains(find), "{find:?} not in {file}");
        text = text.replacen(find, replace, 1);
    }
    Scenario::from_toml(&format!("{text}\n{extra}\n"), &path)
}

use common::run;

/// A push at the trunk from `start` for 0.1 s of `impulse` N s (+ forwards).
fn push(start: f64, impulse: f64) -> String {
    format!(
        "[[push]]\nstart = {start}\nduration = 0.1\nforce = [{:.1}, 0.0]",
        impulse / 0.1
    )
}

/// The capture rules keep every limit, judged on the plant's bodies: both knees in front of
/// their ankle–hip lines, every torque within T_max.
fn within_limits(s: &Scenario, rec: &[Record]) {
    let limits = &s.plant.parameters().limits;
    for r in rec {
        assert!(r.knee_offset.iter().all(|k| *k > 0.0), "t = {}: knees", r.t);
        for (k, t) in r.torques.iter().enumerate() {
            assert!(
                t.abs() <= limits.joint(k).torque + 1e-9,
                "t = {}: T{k} = {t}",
                r.t
            );
        }
    }
}

/// [`one_phase`] of `step` m at `speed` m/s for `walk` s with the default rules: it completes
/// and its steps planned for the speed average within 3 % of it; the scenario and the records.
/// The scenario edits that turn the dwell and the posture horizon off (eq. (5) over the step's
/// time left, the paper's) and the leg reach (the paper's pelvis height).
const PAPER_TIME: [(&str, &str); 3] = [
    ("dwell = true", "dwell = false"),
    ("posture_horizon = 1.0", "posture_horizon = 0.0"),
    ("leg_reach = 0.96", "leg_reach = 0.0"),
];

fn walked_at_speed(
    step: f64,
    speed: f64,
    walk: f64,
    edits: &[(&str, &str)],
) -> (Scenario, Vec<Record>) {
    let s = one_phase(step, speed, walk, edits);
    let (mut rec, mut stats) = (Recorded::all(), Statistics::new(&s));
    let result = simulate(&s, &mut (&mut rec, &mut stats));
    assert_eq!(
        result.outcome,
        Outcome::Completed,
        "{step} m at {speed} m/s"
    );
    let summary = Summary::new(&s, &result, &stats);
    let mean = summary.phases[0]
        .mean_pelvis_vx
        .expect("steps at the speed");
    assert!(
        (mean - speed).abs() < 0.03 * speed,
        "{step} m at {speed} m/s: mean pelvis speed {mean}"
    );
    (s, rec.records)
}

fn capture_steps(rec: &[Record]) -> usize {
    let mut steps: Vec<usize> = rec
        .iter()
        .filter(|r| r.capture_step)
        .map(|r| r.step)
        .collect();
    steps.dedup();
    steps.len()
}

/// The linear inverted pendulum ẍ = ω² (x − p), integrated by classical Runge–Kutta in
/// 10 000 steps over `time` s, from (x, ẋ); returns ξ = x + ẋ/ω at the end.
fn integrated_capture_point(x: f64, v: f64, omega: f64, p: f64, time: f64) -> f64 {
    let [x, v] = integrated_pendulum(x, v, omega, p, time);
    x + v / omega
}

/// The pendulum of [`integrated_capture_point`]; returns (x, ẋ) at the end.
fn integrated_pendulum(x: f64, v: f64, omega: f64, p: f64, time: f64) -> [f64; 2] {
    let n = 10_000;
    let h = time / n as f64;
    let f = |s: [f64; 2]| [s[1], omega * omega * (s[0] - p)];
    let mut s = [x, v];
    for _ in 0..n {
        let k1 = f(s);
        let k2 = f([s[0] + 0.5 * h * k1[0], s[1] + 0.5 * h * k1[1]]);
        let k3 = f([s[0] + 0.5 * h * k2[0], s[1] + 0.5 * h * k2[1]]);
        let k4 = f([s[0] + h * k3[0], s[1] + h * k3[1]]);
        for i in 0..2 {
            s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    s
}

fn stop_targets() -> GaitTargets {
    GaitTargets {
        position: [0.0, 0.9, 0.1, 0.0, 0.0, 0.0],
        velocity: [0.0; 6],
        duration: 1.0,
        swing_height: 0.0,
    }
}

/// The aim of a capture step: the swing foot is placed so that the pendulum's ξ, with the
/// ZMP held at the safe point nearest ξ for the time left, ends at the middle of the new
/// footprint — checked against the pendulum integrated numerically, on random states; the
/// stop's pelvis targets are kept and the swing clearance is the rule's. And the walking rule
/// agrees with two pendulums integrated side by side (the gait's and one whose ξ is off by e,
/// its ZMP moved by half the safe length against it): the foot moves by what remains of the
/// deviation at touch-down, once that is more than a quarter of the safe length.
#[test]
fn the_capture_aim_matches_an_integrated_pendulum() {
    let rule = CaptureStep {
        max_step: 10.0,
        ..CaptureStep::default()
    };
    let safe = [-0.046, 0.196];
    let middle = 0.5 * (safe[0] + safe[1]);
    let mut rng = common::Rng(7);
    let (mut aimed, mut held, mut missed) = (0, 0, 0);
    for _ in 0..300 {
        let state = CaptureState {
            cm: [rng.uniform(-0.3, 0.4), rng.uniform(0.7, 1.1)],
            cm_velocity: [rng.uniform(-1.0, 1.5), rng.uniform(-0.1, 0.1)],
            pelvis: 0.0,
            gravity: 9.81,
        };
        let omega = (9.81 / state.cm[1]).sqrt();
        let time = rng.uniform(0.05, 0.8);
        let xi = state.capture_point().unwrap();
        let p = xi.clamp(safe[0], safe[1]);
        let end = integrated_capture_point(state.cm[0], state.cm_velocity[0], omega, p, time);
        let out = rule.targets(&stop_targets(), &state, safe, time).unwrap();
        assert!(
            (out.position[3] - (end - middle)).abs() < 1e-9 * (1.0 + end.abs()),
            "{state:?} over {time} s: aimed at {} m, the pendulum's ξ − middle is {} m",
            out.position[3],
            end - middle
        );
        assert_eq!(out.position[0], 0.0, "the stop's pelvis target is kept");
        assert_eq!(out.swing_height, rule.swing_height);
        aimed += 1;
        // from rest: the extreme ZMPs bound the ξ_T the foot can reach (ξ_T is monotone in
        // the ZMP); the plan's ξ* = pelvis end x + (x_cm − x_pelvis) + ẋ_end/ω
        let planned_step = rng.uniform(0.1, 0.8);
        let plan = GaitTargets {
            position: [0.5 * planned_step, 0.9, 0.1, planned_step, 0.0, 0.0],
            velocity: [rng.uniform(0.0, 1.5), 0.0, 0.0, 0.0, 0.0, 0.0],
            duration: 1.0,
            swing_height: 0.02,
        };
        let ends = [safe[0], safe[1]]
            .map(|p| integrated_capture_point(state.cm[0], state.cm_velocity[0], omega, p, time));
        let (lo, hi) = (ends[0].min(ends[1]), ends[0].max(ends[1]));
        let target = plan.position[0] + (state.cm[0] - state.pelvis) + plan.velocity[0] / omega;
        let shortfall = target.clamp(lo, hi) - target;
        let h = 0.5 * (safe[1] - safe[0]);
        if (shortfall.abs() - h).abs() > 1e-6 {
            let expected = (planned_step + shortfall).clamp(-rule.max_step, rule.max_step);
            let got = rule.toward_plan(&plan, planned_step, &state, safe, time, false);
            match got {
                None => assert!(shortfall.abs() <= h, "ξ* {target} out of [{lo}, {hi}]"),
                Some(got) => {
                    assert!(shortfall.abs() > h, "ξ* {target} in reach [{lo}, {hi}]");
                    assert!((got - expected).abs() < 1e-6, "{got} against {expected}");
                }
            }
        }
        // walking: a deviation e of ξ from the gait's, the ZMP moved by up to h against it:
        // two pendulums integrated side by side, their ξ apart by e at the start
        let step = rng.uniform(0.1, 0.8);
        let e = rng.uniform(-0.3, 0.3);
        let h = 0.5 * (safe[1] - safe[0]);
        let p_ref = rng.uniform(safe[0], safe[1]);
        let (x, v) = (state.cm[0], state.cm_velocity[0]);
        let reference = integrated_capture_point(x, v, omega, p_ref, time);
        let deviated =
            integrated_capture_point(x, v + e * omega, omega, p_ref + h * e.signum(), time);
        let remains = ((deviated - reference) * e.signum()).max(0.0);
        // away from the threshold's edge (1 µm) the closed form and the integration agree
        if (remains - 0.5 * h).abs() > 1e-6 {
            let expected = (step + remains * e.signum()).clamp(-rule.max_step, rule.max_step);
            let got = rule.walking(step, e, &state, safe, time, false);
            if remains <= 0.5 * h {
                assert_eq!(got, None, "e = {e} over {time} s: {remains} m remain");
                held += 1;
            } else {
                let got = got.expect("a capture step");
                assert!(
                    (got - expected).abs() < 1e-6,
                    "e = {e}: {got} against {expected}"
                );
                missed += 1;
            }
            // engaged, the aim always follows (back to the planned step once D = 0)
            let engaged = rule.walking(step, e, &state, safe, time, true).unwrap();
            assert!(
                (engaged - expected).abs() < 1e-6,
                "{engaged} against {expected}"
            );
        }
    }
    assert!(
        aimed == 300 && held > 30 && missed > 30,
        "{held} held, {missed} missed"
    );
    // a step longer than the rule's longest is cut to it, both ways
    let short = CaptureStep::default();
    let fast = CaptureState {
        cm: [0.1, 0.9],
        cm_velocity: [3.0, 0.0],
        pelvis: 0.0,
        gravity: 9.81,
    };
    let back = CaptureState {
        cm_velocity: [-3.0, 0.0],
        ..fast
    };
    let cut = |s: &CaptureState| {
        short
            .targets(&stop_targets(), s, safe, 0.5)
            .unwrap()
            .position[3]
    };
    assert_eq!((cut(&fast), cut(&back)), (short.max_step, -short.max_step));
}

/// The early landing: on random states whose capture point is past the safe toe and random
/// plans, the rule brings the touch-down forward exactly when the pendulum integrated with the
/// ZMP at the toe over the time left passes the plan's touch-down capture point ξ* by more
/// than half the safe length, to the time at which the integrated pendulum's ξ reaches ξ*,
/// with the pelvis aimed at the integrated CM there (less the CM's offset from the pelvis).
/// Landing at the capture point's time without the pelvis aim (the plan's pelvis kept) fell
/// on the map (README, "Robustness"); here aiming at ξ* + h instead fails it.
#[test]
fn the_early_landing_matches_an_integrated_pendulum() {
    let rule = CaptureStep::default();
    let safe = [-0.046, 0.196];
    let (toe, half) = (safe[1], 0.5 * (safe[1] - safe[0]));
    let mut rng = common::Rng(11);
    let (mut early, mut kept) = (0, 0);
    for _ in 0..400 {
        let state = CaptureState {
            cm: [rng.uniform(0.0, 0.3), rng.uniform(0.9, 1.2)],
            cm_velocity: [rng.uniform(-0.1, 0.6), 0.0],
            pelvis: rng.uniform(-0.15, 0.05),
            gravity: 9.81,
        };
        let omega = (9.81 / state.cm[1]).sqrt();
        let step = rng.uniform(0.3, 0.8);
        let plan = GaitTargets {
            position: [0.5 * step, 0.9, -0.2, step, 0.0, 0.0],
            velocity: [rng.uniform(0.1, 1.2), 0.0, 0.0, 0.0, 0.0, 0.0],
            duration: 3.0,
            swing_height: 0.02,
        };
        let left = rng.uniform(0.1, 2.0);
        let offset = state.cm[0] - state.pelvis;
        let planned = plan.position[0] + offset + plan.velocity[0] / omega;
        let (x, v) = (state.cm[0], state.cm_velocity[0]);
        let xi = state.capture_point().unwrap();
        let at_left = integrated_capture_point(x, v, omega, toe, left);
        match rule.early_landing(&plan, &state, safe, left, 0.05) {
            Some(landing) => {
                early += 1;
                assert!(xi > toe && at_left > planned + half, "{state:?} {plan:?}");
                assert!(landing.left < left && landing.left >= 0.05);
                let [xe, ve] = integrated_pendulum(x, v, omega, toe, landing.left);
                if landing.left > 0.05 {
                    let reached = xe + ve / omega;
                    assert!((reached - planned).abs() < 1e-9, "ξ {reached} ξ* {planned}");
                }
                assert!((landing.pelvis[0] - (xe - offset)).abs() < 1e-9);
                assert!((landing.pelvis[1] - ve).abs() < 1e-9);
            }
            None => {
                kept += 1;
                let reaches = xi > toe && planned > xi && at_left > planned + half;
                // a time at the floor or beyond the time left is no landing brought forward
                let tau = ((planned - toe) / (xi - toe)).ln() / omega;
                assert!(
                    !reaches || tau.max(0.05) >= left,
                    "{state:?} {plan:?} {left}"
                );
            }
        }
    }
    assert!(early > 50 && kept > 50, "early {early}, kept {kept}");
}

/// The reach rule: on random states and steps, a step is lengthened exactly when the pendulum
/// integrated with the ZMP at the safe heel over the time left falls short of the speed the
/// plan asks at touch-down (max(1.5 step / T, exchange)), and then to the time at which the
/// pendulum integrated with the ZMP at the reserve point (15 % of the safe length ahead of
/// the heel) reaches the speed asked over the lengthened step. Dropping the exchange speed
/// from the ask fails it.
#[test]
fn the_reach_rule_matches_an_integrated_pendulum() {
    let rule = CaptureStep::default();
    let safe = [-0.046, 0.196];
    let reserve = safe[0] + rule.reach_reserve * (safe[1] - safe[0]);
    let mut rng = common::Rng(13);
    let (mut lengthened, mut kept) = (0, 0);
    for _ in 0..400 {
        let state = CaptureState {
            cm: [rng.uniform(-0.02, 0.12), rng.uniform(0.9, 1.2)],
            cm_velocity: [rng.uniform(0.0, 0.5), 0.0],
            pelvis: 0.0,
            gravity: 9.81,
        };
        let omega = (9.81 / state.cm[1]).sqrt();
        let (step, elapsed) = (rng.uniform(0.1, 0.8), rng.uniform(0.0, 0.1));
        let left = rng.uniform(0.1, 1.0);
        let exchange = if rng.uniform(0.0, 1.0) < 0.3 {
            rng.uniform(0.0, 1.0)
        } else {
            0.0
        };
        let ask = |tau: f64| (1.5 * step / (elapsed + tau)).max(exchange);
        let (x, v) = (state.cm[0], state.cm_velocity[0]);
        let speed = |zmp: f64, tau: f64| integrated_pendulum(x, v, omega, zmp, tau)[1];
        match rule.reachable(&state, safe, left, elapsed, step, exchange) {
            Some(tau) => {
                lengthened += 1;
                assert!(
                    speed(safe[0], left) < ask(left),
                    "{state:?}: in reach already"
                );
                assert!(tau > left && tau <= REACH_LONGEST * left + 1e-9);
                let (reached, asked) = (speed(reserve, tau), ask(tau));
                assert!(
                    (reached - asked).abs() < 1e-4,
                    "{reached} m/s for {asked} m/s"
                );
            }
            None => {
                kept += 1;
                let out_of_reach = speed(safe[0], left) < ask(left) - 1e-9;
                let longest = REACH_LONGEST * left;
                let fixable = speed(reserve, longest) >= ask(longest) + 1e-9;
                assert!(!(out_of_reach && fixable), "{state:?} {step} {left}: kept");
            }
        }
    }
    assert!(
        lengthened > 50 && kept > 50,
        "lengthened {lengthened}, kept {kept}"
    );
}

/// The gait's memory: a deviation is measured against the last step at the same fraction of
/// the step, only if that step was alike (size and duration) and walked by the gait's rules.
#[test]
fn the_gait_memory_compares_like_steps_only() {
    let mut m = GaitMemory::default();
    m.begin(0.4, 1.0, true);
    for k in 0..GAIT_SAMPLES {
        let f = (k as f64 + 0.5) / GAIT_SAMPLES as f64;
        assert_eq!(m.deviation(f, f), None, "no step before");
    }
    m.begin(0.4, 1.0, true);
    let d = m.deviation(0.3, 0.5).unwrap();
    assert!(
        (d - (0.5 - (0.3 * 64.0f64).floor() / 64.0 - 0.5 / 64.0)).abs() < 1e-12,
        "{d}"
    );
    assert_eq!(m.deviation(1.0, 0.1), None, "outside the step");
    assert_eq!(m.deviation(0.3, f64::NAN), None);
    // the step under way was a capture step: the next has no reference
    m.begin(0.4, 1.0, false);
    assert_eq!(m.deviation(0.3, 0.5), None);
    // a step of another size or duration is no reference
    m.begin(0.5, 1.0, true);
    assert_eq!(m.deviation(0.3, 0.5), None);
    m.begin(0.5, 0.9, true);
    assert_eq!(m.deviation(0.3, 0.5), None);
}

/// Standing after the experiment's stop, the biped pushed at the trunk topples by the paper's
/// rule (it holds the stance foot however far the capture point has gone) and, with the
/// capture step, steps and comes to rest again: 20 N s forwards and 40 N s backwards
/// (measured: the paper's stop stands after 10 N s either way and topples from 20 N s
/// forwards, 30 backwards; the capture steps come to rest after up to 30 N s forwards and
/// 60 N s backwards).
#[test]
fn a_standing_biped_pushed_steps_and_stands_again() {
    let longer = ("duration = 13.0", "duration = 16.0");
    for impulse in [20.0, -40.0] {
        let paper = scenario(
            "scenarios/paper.toml",
            &[longer, ("capture_step = true", "capture_step = false")],
            &push(12.0, impulse),
        )
        .unwrap();
        let (outcome, _) = run(&paper);
        assert!(
            matches!(outcome, Outcome::Fell { t, .. } if t > 12.0),
            "{impulse} N s, the paper's stop: {outcome:?}"
        );
        let capture = scenario("scenarios/paper.toml", &[longer], &push(12.0, impulse)).unwrap();
        let (outcome, rec) = run(&capture);
        assert_eq!(
            outcome,
            Outcome::Completed,
            "{impulse} N s with capture steps"
        );
        assert!(capture_steps(&rec) >= 1, "{impulse} N s: no capture step");
        common::at_rest(&rec, &format!("{impulse} N s"));
    }
}

/// Walking at 0.4 m/s, pushed at the trunk for 0.1 s in mid-step (t = 3.5 s): 20 N s forwards
/// makes the paper's walk tip over its toe; with the capture step (a walking step whose
/// capture point left the last step's by more than the ZMP takes back is lengthened) the
/// biped walks on, completes the experiment and stands at rest at its end, every knee in front
/// of its ankle–hip line and every torque within its limit throughout. Measured on the rigid
/// foot (`biped robustness`): 31.0 N s forwards, 68.8 N s backwards (the paper's rules: 14.8
/// and 33.5 N s).
#[test]
fn the_walk_survives_a_20_n_s_push_with_capture_steps() {
    let paper = scenario(
        "scenarios/paper.toml",
        &[("capture_step = true", "capture_step = false")],
        &push(3.5, 20.0),
    )
    .unwrap();
    assert!(matches!(run(&paper).0, Outcome::Fell { .. }));
    for impulse in [20.0, -20.0, -50.0] {
        let s = scenario("scenarios/paper.toml", &[], &push(3.5, impulse)).unwrap();
        let (outcome, rec) = run(&s);
        assert_eq!(outcome, Outcome::Completed, "{impulse} N s");
        common::at_rest(&rec, &format!("{impulse} N s"));
        within_limits(&s, &rec);
        if impulse == 20.0 {
            assert!(capture_steps(&rec) >= 1, "{impulse} N s: no capture step");
        }
    }
}

/// paper.toml with one walking phase of `step` m at `speed` m/s for `walk` s, then a stop for
/// 5 s (a cell of `biped sweep`'s map, whose phase lasts 5 s and stop 3 s; here time to come
/// to rest), with `edits`.
fn one_phase(step: f64, speed: f64, walk: f64, edits: &[(&str, &str)]) -> Scenario {
    common::one_phase(step, speed, walk, 5.0, edits)
}

/// Long, slow steps: 0.8 m at 0.4 m/s (2 s a step). By the paper's rules the centre of mass
/// passes the footprint's toe with much of the step left, the pendulum runs away over it, and
/// the leg exchange at 1.5 × 0.4 m/s lands the capture point behind the new heel: it tips
/// over. With the exchange speed (the pelvis end speed that puts the touch-down capture point
/// on the new heel) and the early landing (the touch-down brought forward when the capture
/// point runs ahead of the plan's) it walks at its speed (the steps planned for it average
/// within 3 %), stops and stands at rest, every knee in front of its ankle–hip line and every
/// torque within its limit. Measured on the map: with the early landing alone it completes
/// off its speed, with the exchange speed alone it falls. The dwell, the posture horizon and
/// the leg reach are off here: with the posture horizon (paper.toml's) the trunk and pelvis height are held
/// through the 2 s steps and the same walk needs no landing brought forward
/// (`tests/posture.rs`).
#[test]
fn a_long_slow_step_lands_before_its_centre_of_mass_runs_away() {
    let paper = one_phase(
        0.8,
        0.4,
        5.0,
        &[
            ("exchange_speed = true", "exchange_speed = false"),
            (
                "capture_step = true ",
                "capture_step = { early_landing = false } ",
            ),
            PAPER_TIME[0],
            PAPER_TIME[1],
            PAPER_TIME[2],
        ],
    );
    let outcome = run(&paper).0;
    assert!(
        matches!(outcome, Outcome::Fell { .. }),
        "the paper's rules: {outcome:?}"
    );
    let (s, rec) = walked_at_speed(0.8, 0.4, 5.0, &PAPER_TIME);
    assert!(capture_steps(&rec) >= 1, "no landing brought forward");
    common::at_rest(&rec, "after the long steps");
    within_limits(&s, &rec);
}

/// Short, fast steps from standing: 0.5 m at 1.1 m/s (0.45 s a step). The paper's first step
/// asks the pelvis to reach 1.65 m/s in 0.45 s, the pendulum gives the CM at most 0.5 m/s
/// with the ZMP at the heel, and the biped tips over in its first step. With the reach rule
/// the first steps are lengthened, their size kept, each as far as the pendulum needs from its
/// own state (the first from the standing state itself); over an 8 s walking phase the walk
/// reaches the commanded speed (the steps planned for it average within 3 % of it; over the
/// map's 5 s, 3.3 % below it: the lengthened start takes its time), stops and stands at rest,
/// every knee in front of its ankle–hip line. The stop
/// takes capture steps, and the stop after them comes to rest where its capture point is
/// (`rest_aim`); held to the paper's pelvis over the ankle it steps on and on.
#[test]
fn a_fast_start_lengthens_its_first_steps_to_the_pendulums_reach() {
    let paper = one_phase(
        0.5,
        1.1,
        8.0,
        &[("capture_step = true ", "capture_step = { reach = false } ")],
    );
    let outcome = run(&paper).0;
    assert!(
        matches!(outcome, Outcome::Fell { t, .. } if t < 1.0),
        "without the reach rule: {outcome:?}"
    );
    let (s, rec) = walked_at_speed(0.5, 1.1, 8.0, &[]);
    within_limits(&s, &rec);
    let first = rec.iter().find(|r| r.step == 1).expect("a second step");
    assert!(first.t > 0.5, "the first step lasted {} s", first.t);
    common::at_rest(&rec, "after the fast steps");
    // the stop from 1.1 m/s takes capture steps; the stop after them holding the pelvis over
    // the ankle (the paper's target) pushes the capture point out again, step after step
    let paper_stop = one_phase(
        0.5,
        1.1,
        8.0,
        &[(
            "capture_step = true ",
            "capture_step = { rest_aim = false } ",
        )],
    );
    let (outcome, rec) = run(&paper_stop);
    assert_eq!(outcome, Outcome::Completed);
    let last = rec.last().unwrap();
    assert!(
        capture_steps(&rec) > 10 && (last.zmp_x - last.cm[0]).abs() > 1e-2,
        "the paper's stop target after capture steps: {} capture steps, ZMP − CM {} m",
        capture_steps(&rec),
        last.zmp_x - last.cm[0]
    );
}

/// Stopped from 1.2 m/s in 0.3 m steps, the capture steps land the capture point inside the
/// new footprint again and again; the stop after them aimed at its capture point but asked to
/// arrive within the last step's 0.3 s (`rest_time = 0`) brakes late, the capture point leaves
/// the toe, and the biped steps on without end; given two of the pendulum's time constants
/// (the default) it comes to rest.
#[test]
fn a_stop_after_capture_steps_takes_the_pendulums_time() {
    let (outcome, rec) = run(&one_phase(0.3, 1.2, 5.0, &[]));
    assert_eq!(outcome, Outcome::Completed);
    common::at_rest(&rec, "0.3 m at 1.2 m/s, stopped");
    let hurried = one_phase(
        0.3,
        1.2,
        5.0,
        &[(
            "capture_step = true ",
            "capture_step = { rest_time = 0.0 } ",
        )],
    );
    let (outcome, rec) = run(&hurried);
    assert_eq!(outcome, Outcome::Completed);
    // not at rest by `biped sweep`'s measure (|x_zmp − x_cm| ≤ 1 mm, every |ω| ≤ 0.01 rad/s)
    let last = rec.last().unwrap();
    let rate = last.w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        (last.zmp_x - last.cm[0]).abs() > 1e-3 || rate > 1e-2,
        "rest_time = 0: ZMP − CM {} m, max |ω| {rate} rad/s at the end",
        last.zmp_x - last.cm[0]
    );
    assert!(
        capture_steps(&rec) > 10,
        "{} capture steps",
        capture_steps(&rec)
    );
}

/// In the paper's experiment neither the capture rule nor the exchange speed acts: the run is
/// the same to the bit with them off.
#[test]
fn the_capture_rule_leaves_the_papers_experiment_alone() {
    let on = scenario("scenarios/paper.toml", &[], "").unwrap();
    let (a, ra) = run(&on);
    assert_eq!(capture_steps(&ra), 0);
    for off in [
        ("capture_step = true", "capture_step = false"),
        ("exchange_speed = true", "exchange_speed = false"),
    ] {
        let (b, rb) = run(&scenario("scenarios/paper.toml", &[off], "").unwrap());
        assert_eq!((&a, ra.len()), (&b, rb.len()), "{off:?}");
        assert!(ra.iter().zip(&rb).all(|(x, y)| x == y), "{off:?}");
    }
}

/// Bad capture settings name the field and the value.
#[test]
fn bad_capture_settings_are_refused_with_the_field() {
    for (line, field, value) in [
        ("capture_step = \"yes\"", "capture_step", "\"yes\""),
        (
            "capture_step = { duration = -1.0 }",
            "capture_step.duration",
            "-1",
        ),
        (
            "capture_step = { max_step = 9.0 }",
            "capture_step.max_step",
            "9",
        ),
        (
            "capture_step = { swing_height = 0.5 }",
            "capture_step.swing_height",
            "0.5",
        ),
        (
            "capture_step = { while_walking = 3 }",
            "capture_step.while_walking",
            "3",
        ),
        (
            "capture_step = { early_landing = 0.5 }",
            "capture_step.early_landing",
            "0.5",
        ),
        ("exchange_speed = 3", "exchange_speed", "3"),
        ("capture_step = { reach = 2 }", "capture_step.reach", "2"),
        (
            "capture_step = { reach_reserve = 1.5 }",
            "capture_step.reach_reserve",
            "1.5",
        ),
        (
            "capture_step = { rest_time = -1.0 }",
            "capture_step.rest_time",
            "-1",
        ),
        (
            "capture_step = { rest_aim = \"x\" }",
            "capture_step.rest_aim",
            "\"x\"",
        ),
        (
            "capture_step = { stride = 0.3 }",
            "capture_step.stride",
            "0.3",
        ),
        ("standing_horizon = -0.1", "standing_horizon", "-0.1"),
        ("standing_horizon = nan", "standing_horizon", "NaN"),
    ] {
        let key = line.split(' ').next().unwrap();
        let old = match key {
            "capture_step" => "capture_step = true",
            "exchange_speed" => "exchange_speed = true",
            _ => "standing_horizon = 0.1",
        };
        let e = scenario("scenarios/paper.toml", &[(old, line)], "")
            .expect_err(line)
            .to_string();
        assert!(e.contains(field) && e.contains(value), "{line}: {e}");
    }
}

/// A standing start with the pelvis 6.5 cm behind the stance ankle and the swing foot 25 cm
/// behind (one of `biped robustness`'s random starts): the paper's first step, planned for
/// 0.4 m/s, lands the foot 0.46 m ahead while the capture point has reached 0.13 m, and the
/// biped tips back over its heel at 1.58 s. With the capture step the first step (from rest,
/// no like step before it) is held to the paper's targets: the foot lands where the capture
/// point can reach, and the experiment completes at rest.
#[test]
fn a_start_from_behind_the_ankle_walks_with_a_shortened_first_step() {
    let initial = "[initial]\npelvis_x = -0.0646\npelvis_y = 0.9201\ntrunk = -0.0090\n\
                   swing_x = -0.2485\n\n# Task parameters";
    let start = (
        "[initial]\npelvis_x = 0.0\npelvis_y = 0.88\ntrunk = 0.05\nswing_x = 0.0\n\n\
                  # Task parameters",
        initial,
    );
    let paper = scenario(
        "scenarios/paper.toml",
        &[start, ("capture_step = true", "capture_step = false")],
        "",
    )
    .unwrap();
    assert!(
        matches!(run(&paper).0, Outcome::Fell { t, .. } if t < 2.0),
        "the paper's rules"
    );
    let s = scenario("scenarios/paper.toml", &[start], "").unwrap();
    let (outcome, rec) = run(&s);
    assert_eq!(outcome, Outcome::Completed);
    assert!(
        rec.iter().any(|r| r.step == 0 && r.capture_step),
        "the first step kept"
    );
    common::at_rest(&rec, "from behind the ankle");
}

/// The stop after 0.7 m steps at 0.2 m/s keeps their 3.5 s duration; its capture point leaves
/// the toe 0.7 s in. A capture step lasting the stop's time left (2.7 s) aimed its foot where
/// the pendulum's ξ would be after e^(ω₀ 2.7) ≈ 7000 times its distance beyond the toe — cut to
/// the longest step — and the centre of mass ran away before the foot arrived (tipping at
/// 9.2 s). Cut to the capture step's duration (0.5 s) it lands in time: the walk stops and
/// comes to rest, every knee in front of its ankle–hip line and every torque within its limit.
#[test]
fn a_stop_from_a_long_slow_step_captures_in_time() {
    let s = common::one_phase(0.7, 0.2, 5.0, 10.0, &[]);
    let (outcome, rec) = run(&s);
    assert_eq!(outcome, Outcome::Completed);
    let capture = rec.iter().filter(|r| r.capture_step).count();
    assert!(
        (1..=600).contains(&capture),
        "{capture} ticks in capture steps"
    );
    within_limits(&s, &rec);
    common::at_rest(&rec, "after the stop");
}
