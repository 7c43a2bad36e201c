//! The two landing rules of the controller (`ControllerConfig::landing_speed`,
//! `ControllerConfig::push_off_handover`), on the contact plant (scenarios/contact_landing.toml,
//! scenarios/contact.toml with both on): judged on the plant's touch-downs, not on the
//! controller's bookkeeping.

use std::path::Path;

mod common;

use controller::models::paper::Paper;
use controller::{Controller, ControllerConfig, DOF, TaskParameters, push_off_torque};
use simulation::{Outcome, Scenario, simulate};

/// `scenarios/<name>`, with `edits` (find, replace) applied to its text.
fn scenario(name: &str, edits: &[(&str, &str)]) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    let mut text = std::fs::read_to_string(&path).expect("scenario file");
    for (find, replace) in edits {
        assert!(text.contains(find), "{find:?} not in {name}");
        text = text.replace(find, replace);
    }
    Scenario::from_toml(&text, &path).expect("valid scenario")
}

/// A walking step that lifts its foot ends with the swing ankle moving down at the landing
/// speed (eq. (5)'s end velocity of task coordinate 4); a step without clearance, a stop and
/// the default (the paper's rule) end at rest.
#[test]
fn the_landing_speed_is_the_swing_ankles_end_velocity() {
    let walk = TaskParameters {
        step_size: 0.4,
        speed: 0.4,
        pelvis_height: 0.9,
        swing_height: 0.02,
    };
    let end_velocity = |landing_speed: f64, task: TaskParameters| {
        let config = ControllerConfig {
            landing_speed,
            ..ControllerConfig::default()
        };
        let mut c = Controller::new(&Paper, config, task, 0.0);
        c.begin_step(c.plan().end);
        c.plan().targets.velocity[4]
    };
    assert_eq!(end_velocity(0.1, walk), -0.1);
    assert_eq!(end_velocity(0.0, walk), 0.0);
    let sliding = TaskParameters {
        swing_height: 0.0,
        ..walk
    };
    assert_eq!(end_velocity(0.1, sliding), 0.0);
    let stop = TaskParameters {
        step_size: 0.0,
        speed: 0.0,
        ..walk
    };
    assert_eq!(end_velocity(0.1, stop), 0.0);
}

/// A controller of paper.toml's settings with the hand-over on or off, its first step 0.4 m at
/// 0.4 m/s, the stance foot carrying the weight.
fn twin(s: &Scenario, push_off_handover: bool) -> Controller<'static, Paper> {
    let task = TaskParameters {
        step_size: 0.4,
        speed: 0.4,
        pelvis_height: 0.9,
        swing_height: 0.02,
    };
    let config = ControllerConfig {
        push_off_handover,
        ..s.controller
    };
    let mut c = Controller::new(&Paper, config, task, 0.0);
    c.set_foot_loads(Some([700.0, 0.0]));
    c
}

/// The hand-over in the controller's tick: after a leg exchange with the trailing foot loaded,
/// the swing ankle's torque is the blend of −T₁ of the last tick before the exchange and the
/// torque the same controller without the hand-over commands; once the trailing foot has
/// unloaded, exactly the latter.
#[test]
fn the_trailing_ankle_keeps_its_push_off_while_loaded() {
    let s = scenario("paper.toml", &[]);
    let [mut on, mut off] = [true, false].map(|handover| twin(&s, handover));
    let (q, w) = (s.initial, [0.1, -0.2, 0.05, 0.3, -0.1, 0.2]);
    let before = on.tick(0.5, &q, &w);
    assert_eq!(
        before.torques,
        off.tick(0.5, &q, &w).torques,
        "no exchange yet"
    );
    let push = -before.torques[0];
    assert!(push.abs() > 1.0, "a push-off to hand over: {push} N m");
    for c in [&mut on, &mut off] {
        c.begin_step(1.0);
    }
    for (t, loads) in [(1.001, [175.0, 525.0]), (1.002, [350.0, 350.0])] {
        for c in [&mut on, &mut off] {
            c.set_foot_loads(Some(loads));
        }
        let (with, without) = (on.tick(t, &q, &w), off.tick(t, &q, &w));
        let share = loads[1] / (loads[0] + loads[1]);
        let expected = share * push + (1.0 - share) * without.torques[DOF - 1];
        assert!(
            (with.torques[DOF - 1] - expected).abs() < 1e-9,
            "t = {t}: T6 {} against {expected}",
            with.torques[DOF - 1]
        );
        assert_eq!(with.torques[..DOF - 1], without.torques[..DOF - 1]);
        assert_eq!(
            push_off_torque(push, without.torques[DOF - 1], loads),
            Some(with.torques[DOF - 1])
        );
    }
    // unloaded: over, and it stays over when the foot is loaded again in the same step
    for loads in [[700.0, 0.0], [350.0, 350.0]] {
        for c in [&mut on, &mut off] {
            c.set_foot_loads(Some(loads));
        }
        assert_eq!(
            on.tick(1.003, &q, &w).torques,
            off.tick(1.003, &q, &w).torques
        );
    }
}

/// The experiment on the contact plant with both rules: every walking step after the first
/// lands within 5 ms of its planned end (measured 3 ms; both phases' steps last 1 s, and the
/// gait keeps its clock) with the pelvis within 3 % of the paper's exchange speed 1.5 × the
/// walking speed (measured 0.60 and 1.21 m/s). The cause, on contact.toml (both rules off):
/// its feet touch down up to 44 ms early, the pelvis at 0.40 and 1.09 m/s.
#[test]
fn the_contact_plants_steps_end_as_planned_with_the_landing_rules() {
    let timing = |name: &str| {
        let s = scenario(name, &[]);
        let (run, rec) = common::recorded(&s);
        assert_eq!(run.outcome, Outcome::Completed, "{name}: {:?}", run.outcome);
        let mut worst = (0.0f64, 0.0f64);
        for td in run
            .touch_downs
            .iter()
            .filter(|td| td.step >= 1 && td.t < 10.5)
        {
            let early = td.t.round() - td.t;
            let last = rec
                .iter()
                .rev()
                .find(|r| r.t < td.t)
                .expect("a tick before");
            let speed = if td.t < 5.0 { 0.4 } else { 0.8 };
            let miss = (last.pelvis[2] / (1.5 * speed) - 1.0).abs();
            eprintln!(
                "{name}: step {} lands {:.1} ms early, pelvis at {:.3} m/s",
                td.step,
                early * 1e3,
                last.pelvis[2]
            );
            worst = (worst.0.max(early.abs()), worst.1.max(miss));
        }
        worst
    };
    let (early, miss) = timing("contact_landing.toml");
    assert!(early <= 0.005, "a landing {early} s from its plan");
    assert!(miss <= 0.03, "an exchange speed {miss} off the plan's");
    let (early, miss) = timing("contact.toml");
    assert!(
        early > 0.02 && miss > 0.05,
        "contact.toml: {early} s, {miss}"
    );
}

/// One cell of the contact plant's map, 0.6 m steps at 0.8 m/s for 5 s then a stop, walks with
/// both rules and falls with either alone (measured: without the hand-over it topples at
/// 2.5 s, without the landing speed the stance foot slips at 2.0 s, as on contact.toml).
#[test]
fn the_landing_rules_walk_a_long_step_that_each_alone_falls() {
    let cell = |edits: &[(&str, &str)]| {
        let mut edits = edits.to_vec();
        // the map's cell: one walking phase, the stop at 5 s
        edits.extend([
            ("step = 0.4\nspeed = 0.4", "step = 0.6\nspeed = 0.8"),
            (
                "start = 5.0\nstep = 0.8\nspeed = 0.8\npelvis_height = 0.9\nswing_height = 0.02",
                "start = 5.0\nstep = 0.0\nspeed = 0.0\npelvis_height = 0.9\nswing_height = 0.0",
            ),
        ]);
        let s = scenario("contact_landing.toml", &edits);
        simulate(&s, &mut simulation::Recorded::every(1000)).outcome
    };
    assert_eq!(cell(&[]), Outcome::Completed);
    for off in [
        ("push_off_handover = true", "push_off_handover = false"),
        ("landing_speed = 0.1 ", "landing_speed = 0.0 "),
    ] {
        assert!(matches!(cell(&[off]), Outcome::Fell { .. }), "{off:?}");
    }
}

/// contact_landing.toml's experiment on a robot whose trunk is 15…25 % heavier than the
/// controller's model (`[plant_error] trunk_mass` ×1.15…×1.25 by 0.01): at least 9 of the 11
/// runs complete, every knee of each in front of its ankle–hip line at every tick. Measured
/// 2026-12-22: 10 of 11 complete, with the posture horizon off 9 (11 and 11 on the rounding
/// before the LDLᵀ's pivots were reassociated, 10 and 10 before the warm start's sole rows in
/// closed form); contact.toml, without the two rules, completes 4 of 11, 3 without the posture
/// horizon, its falls mostly slips after a heel scuff taken as a landing (README *Status*).
/// Over a range of factors, not one: single factors walk or fall from one hundredth to the
/// next on contact.toml, and a change of rounding at 1e-12 moves them.
#[test]
fn heavier_trunks_on_the_contact_floor_walk_with_the_landing_rules() {
    let completed = (15..=25)
        .filter(|percent| {
            let table = format!("\n[plant_error]\ntrunk_mass = 1.{percent}\n\n[constraints]");
            let s = scenario("contact_landing.toml", &[("\n[constraints]", &table)]);
            let (outcome, rec) = common::run(&s);
            let walked = outcome == Outcome::Completed;
            if walked {
                let bent = rec.iter().all(|r| r.knee_offset.iter().all(|k| *k > 0.0));
                assert!(
                    bent,
                    "trunk x1.{percent}: a knee on or behind its ankle-hip line"
                );
            }
            walked
        })
        .count();
    assert!(completed >= 9, "{completed} of 11 completed");
}

/// The settings are checked: a landing speed outside [0, 0.5] m/s or not finite is refused, and
/// the hand-over without the soles' force sensors it reads, naming the field and the file.
#[test]
fn bad_landing_settings_are_refused() {
    common::refused("landing_speed", "0.0", &["-0.1", "nan", "0.6", "inf"]);
    let text = simulation::PAPER
        .replacen("push_off_handover = false ", "push_off_handover = true ", 1)
        .replacen("model_observer = 0.2 ", "model_observer = 0.0 ", 1);
    common::refused_without_foot_force(&text, "push_off_handover");
}

/// The hand-over lasts at most `HANDOVER_TICKS` ticks: a trailing foot that stays loaded keeps
/// the blend for exactly that many ticks, then the model's torque alone.
#[test]
fn a_hand_over_ends_after_its_ticks() {
    let s = scenario("paper.toml", &[]);
    let [mut on, mut off] = [true, false].map(|handover| twin(&s, handover));
    let (q, w) = (s.initial, [0.1, -0.2, 0.05, 0.3, -0.1, 0.2]);
    on.tick(0.5, &q, &w);
    off.tick(0.5, &q, &w);
    for c in [&mut on, &mut off] {
        c.begin_step(1.0);
        c.set_foot_loads(Some([350.0, 350.0]));
    }
    let blended = (1..=2 * controller::HANDOVER_TICKS)
        .map(|k| {
            let t = 1.0 + 1e-3 * f64::from(k);
            on.tick(t, &q, &w).torques != off.tick(t, &q, &w).torques
        })
        .collect::<Vec<bool>>();
    let ticks = controller::HANDOVER_TICKS as usize;
    assert!(blended[..ticks].iter().all(|&b| b), "{blended:?}");
    assert!(blended[ticks..].iter().all(|&b| !b), "{blended:?}");
}
