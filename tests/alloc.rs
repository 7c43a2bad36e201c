//! The control tick allocates nothing: a counting global allocator (per thread) around ticks
//! taken along the paper's walk, with the projection both inactive and active, and the tick
//! along a reference (`biped track`).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

mod common;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Begins the replayed controller's steps up to record `r`'s, as the simulation did at its
/// touch-downs (`step`: the steps begun so far).
fn catch_up(
    controller: &mut controller::Controller<'static, dyn controller::BipedModel>,
    scenario: &simulation::Scenario,
    step: &mut usize,
    r: &simulation::Record,
) {
    while *step < r.step {
        controller.set_task(scenario.task_at(r.t));
        controller.begin_step(r.t);
        *step += 1;
    }
}

/// A fresh controller for replaying `scenario`'s records, as the simulation started it.
fn replay_controller(
    scenario: &simulation::Scenario,
) -> controller::Controller<'static, dyn controller::BipedModel> {
    controller::Controller::new(
        scenario.model,
        scenario.controller,
        scenario.task_at(0.0),
        0.0,
    )
}

/// The foot loads the rigid-foot simulation passed before record `r`'s tick (`prev` the
/// record before it): the welded stance foot's vertical reaction over the last tick, none at
/// the first tick and after a leg exchange; none without the scenario's foot force sensors.
fn measured_loads(
    scenario: &simulation::Scenario,
    prev: Option<&simulation::Record>,
    r: &simulation::Record,
) -> Option<[f64; 2]> {
    prev.filter(|p| scenario.sensor.foot_force && p.step == r.step)
        .map(|p| [p.fy, 0.0])
}

/// paper.toml with `extra` appended, or with its phases replaced by one walking phase of
/// `(step, speed)` for `walk` s and a stop for 5 s.
fn paper_with(extra: &str, phase: Option<(f64, f64, f64)>) -> ScenarioText {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper.toml");
    let text = match phase {
        Some((step, speed, walk)) => common::one_phase_text(step, speed, walk, 5.0),
        None => std::fs::read_to_string(&path).unwrap(),
    };
    ScenarioText(format!("{text}\n{extra}\n"), path)
}

/// A scenario's text and the path it is named by, parsed by [`ScenarioText::parse`].
struct ScenarioText(String, std::path::PathBuf);

impl ScenarioText {
    /// The text with its first `find` replaced by `with`.
    fn replace(self, find: &str, with: &str) -> ScenarioText {
        assert!(self.0.contains(find), "{find:?}");
        ScenarioText(self.0.replacen(find, with, 1), self.1)
    }

    fn parse(&self) -> simulation::Scenario {
        simulation::Scenario::from_toml(&self.0, &self.1).unwrap()
    }
}

/// The capture rules between ticks allocate nothing either: walks that take capture steps —
/// pushed 20 N s forwards; 0.8 m steps at 0.4 m/s without the posture horizon (early
/// landings, the exchange speed);
/// 0.5 m steps at 1.1 m/s from standing (steps lengthened to the pendulum's reach, a stop at
/// the capture point) — replayed through a fresh controller, the rules and the tick counted,
/// reproduce the recorded torques.
#[test]
fn the_capture_rule_allocates_nothing() {
    use simulation::{Recorded, simulate};
    let push = "[[push]]\nstart = 3.5\nduration = 0.1\nforce = [200.0, 0.0]";
    for scenario in [
        paper_with(push, None),
        paper_with("", Some((0.8, 0.4, 5.0)))
            .replace("posture_horizon = 1.0", "posture_horizon = 0.0"),
        paper_with("", Some((0.5, 1.1, 8.0))),
    ] {
        let scenario = scenario.parse();
        let mut run = Recorded::all();
        simulate(&scenario, &mut run);
        assert!(
            run.records.iter().any(|r| r.capture_step),
            "no capture step"
        );
        let mut controller = replay_controller(&scenario);
        let mut step = 0;
        let mut prev = None;
        for r in &run.records {
            catch_up(&mut controller, &scenario, &mut step, r);
            controller.set_task(scenario.task_at(r.t));
            controller.set_foot_loads(measured_loads(&scenario, prev, r));
            prev = Some(r);
            let trig = controller::Trig::new(&r.q);
            let terms = scenario.model.tick_terms(&trig, &r.w);
            let before = ALLOCATIONS.with(Cell::get);
            controller.replan_capture_with_terms(r.t, &trig, &terms, &r.w);
            let tick = controller.tick_with_terms(r.t, &r.q, &trig, &terms, &r.w);
            let after = ALLOCATIONS.with(Cell::get);
            assert_eq!(
                after, before,
                "the rule or the tick at t = {} allocated",
                r.t
            );
            assert_eq!(
                controller.plan().capture.is_some(),
                r.capture_step,
                "t = {}",
                r.t
            );
            for j in 0..6 {
                let (a, b) = (tick.torques[j], r.torques[j]);
                assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "t = {}: T{j}", r.t);
            }
        }
    }
}

#[test]
fn the_control_tick_allocates_nothing() {
    use simulation::{Recorded, Scenario, simulate};
    // the counter sees allocations (so that the check below can fail)
    let before = ALLOCATIONS.with(Cell::get);
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(ALLOCATIONS.with(Cell::get) > before && v.len() == 16);
    let scenario = Scenario::paper();
    let mut run = Recorded::all();
    simulate(&scenario, &mut run);
    assert!(scenario.controller.model_observer > 0.0 && scenario.sensor.foot_force);
    let mut controller = replay_controller(&scenario);
    let mut projected = 0;
    let mut step = 0;
    let mut sensed = replay_controller(&scenario);
    let mut sensed_step = 0;
    let mut prev = None;
    for r in &run.records {
        catch_up(&mut controller, &scenario, &mut step, r);
        controller.set_foot_loads(measured_loads(&scenario, prev, r));
        prev = Some(r);
        let before = ALLOCATIONS.with(Cell::get);
        let tick = controller.tick(r.t, &r.q, &r.w);
        let after = ALLOCATIONS.with(Cell::get);
        assert_eq!(after, before, "the tick at t = {} allocated", r.t);
        // and the tick along a reference (`biped track`): the recorded state as its own
        // reference, commanding the recorded accelerations (at the same time: the observer's
        // estimate as the tick left it)
        let before = ALLOCATIONS.with(Cell::get);
        let along = controller.track(r.t, &r.q, &r.w, &r.task, controller::TRACKING_HORIZON);
        let after = ALLOCATIONS.with(Cell::get);
        assert_eq!(after, before, "the tracking tick at t = {} allocated", r.t);
        // and with the feet's loads measured in double support (the stance ankle's bound), on
        // a second controller (its warm start must not change the replay's)
        catch_up(&mut sensed, &scenario, &mut sensed_step, r);
        sensed.set_foot_loads(Some([0.3 * r.fy, 0.7 * r.fy]));
        let before = ALLOCATIONS.with(Cell::get);
        let bounded = sensed.tick(r.t, &r.q, &r.w);
        let after = ALLOCATIONS.with(Cell::get);
        assert_eq!(
            after, before,
            "the tick with foot loads at t = {} allocated",
            r.t
        );
        assert!(bounded.torques.iter().all(|t| t.is_finite()));
        for j in 0..6 {
            let scale = 1e-9 * (1.0 + tick.torques[j].abs());
            assert!(
                (along.torques[j] - tick.torques[j]).abs() < scale,
                "t = {}",
                r.t
            );
        }
        // the replayed controller reproduces the recorded torques
        for j in 0..6 {
            assert!((tick.torques[j] - r.torques[j]).abs() < 1e-9 * (1.0 + r.torques[j].abs()));
        }
        projected += usize::from(tick.zmp.active.is_some());
    }
    assert!(
        projected > 100,
        "ticks with the projection active: {projected}"
    );
}
