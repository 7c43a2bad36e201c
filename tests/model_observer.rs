//! The model-error observer (`model_observer` in a scenario, controller::ModelObserver): what
//! the model misses estimated from the measured rates and the feet's measured normal forces —
//! judged against the test's own geometry and on the plant.

use controller::{
    BipedModel, Controller, DOF, ModelObserver, TaskParameters, Trig, absolute, relative,
};
use simulation::{Ldlt, Outcome, Scenario};

mod common;
use common::run;

/// paper.toml with the plant's trunk mass factor and the observer's time constant set, the
/// mass estimate off (it takes up much of a trunk's error before the observer sees it).
fn experiment(trunk: f64, observer: f64) -> Scenario {
    common::paper_with(
        &[
            ("trunk_mass", trunk),
            ("model_observer", observer),
            ("mass_estimate", 0.0),
        ],
        "observer.toml",
    )
}

/// One tick of `dt` (s) of the scenario's plant (its own terms) with `torques` held, by
/// semi-implicit Euler on (q, ω); the vertical reaction at its start, N, as the sole sensor
/// measures it.
fn plant_step(
    s: &Scenario,
    (q, w): (&mut [f64; DOF], &mut [f64; DOF]),
    torques: &[f64; DOF],
    dt: f64,
) -> f64 {
    let terms = s.plant.tick_terms(&Trig::new(q), w);
    let force: [f64; DOF] = core::array::from_fn(|i| terms.forces[i] + torques[i]);
    let a = Ldlt::new(&terms.mass).unwrap().solve(&force).unwrap();
    for i in 0..DOF {
        w[i] += a[i] * dt;
        q[i] += w[i] * dt;
    }
    terms.zmp.vertical_at(&a)
}

/// A biped standing up from the experiment's initial state with a trunk 30 % heavier than its
/// model, simulated here tick by tick (the plant's own terms, the torques held over each 1 ms
/// tick by semi-implicit Euler, its vertical reaction fed back as the sole sensor measures it):
/// at rest after 3 s the estimate d̂ is the generalised force of the extra 15 kg's weight at the
/// trunk's centre of mass, −Δm g ∂y/∂q from the test's own body geometry by central
/// differences, and ΔF_y is that weight, Δm g, both to 1e-6. Without the observer the biped
/// comes to rest too, held by eq. (5)'s feedback against accelerations the plant does not make
/// (|ω̇*| 10.6 rad/s² at rest: the posture off its targets by ω̇* over the law's gain); with it
/// the command at rest is rest.
#[test]
fn a_heavier_trunk_standing_is_estimated_as_its_extra_weight() {
    let stand = |observer: f64| {
        let s = experiment(1.3, observer);
        let task = TaskParameters {
            step_size: 0.0,
            speed: 0.0,
            ..s.task_at(0.0)
        };
        let mut c = Controller::new(s.model, s.controller, task, 0.0);
        let (mut q, mut w) = (s.initial, [0.0; DOF]);
        let mut load = None;
        let dt = 1e-3;
        let mut commanded = [0.0; DOF];
        for k in 0..=3000 {
            let t = k as f64 * dt;
            c.set_foot_loads(load.map(|f| [f, 0.0]));
            let tick = c.tick(t, &q, &w);
            commanded = tick.zmp.dw;
            load = Some(plant_step(&s, (&mut q, &mut w), &tick.torques, dt));
        }
        assert!(w.iter().all(|v| v.abs() < 1e-6), "not at rest: {w:?}");
        let largest = commanded.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        (c.model_error(), q, largest, s)
    };
    let (error, q, commanded, s) = stand(0.05);
    let p = s.model.parameters();
    let extra = 0.3 * p.trunk.mass;
    let trunk_y = |q: &[f64; DOF]| common::bodies(p, q)[3].2[1];
    for k in 0..DOF {
        let h = 1e-6;
        let (mut up, mut down) = (q, q);
        up[k] += h;
        down[k] -= h;
        let weight = -extra * p.gravity * (trunk_y(&up) - trunk_y(&down)) / (2.0 * h);
        assert!(
            (error.torque[k] - weight).abs() < 1e-6 * weight.abs().max(1.0),
            "joint {k}: d̂ {} N m, the extra weight's {weight} N m",
            error.torque[k]
        );
    }
    let weight = extra * p.gravity;
    assert!(
        (error.vertical - weight).abs() < 1e-6 * weight,
        "ΔF_y {} N, Δm g {weight} N",
        error.vertical
    );
    let (without, _, offset, _) = stand(0.0);
    assert_eq!(without, controller::ModelError::default());
    assert!(commanded < 1e-6, "with: |ω̇*| {commanded} rad/s² at rest");
    assert!(offset > 1.0, "without: |ω̇*| {offset} rad/s² at rest");
}

/// `tick_with_terms_mut` corrects the caller's terms in place for the tick and leaves them as
/// given, bit for bit, and its tick is `tick_with_terms`'s (which corrects a copy): two
/// controllers alike, one through each, on the plant of the standing test above (a trunk 30 %
/// heavier, so that the estimate and its correction are far from zero), 500 ticks.
#[test]
fn the_in_place_correction_leaves_the_terms_as_given() {
    let s = experiment(1.3, 0.05);
    let task = TaskParameters {
        step_size: 0.0,
        speed: 0.0,
        ..s.task_at(0.0)
    };
    let mut copying = Controller::new(s.model, s.controller, task, 0.0);
    let mut in_place = Controller::new(s.model, s.controller, task, 0.0);
    let (mut q, mut w) = (s.initial, [0.0; DOF]);
    let mut load = None;
    let dt = 1e-3;
    for k in 0..500 {
        let t = k as f64 * dt;
        copying.set_foot_loads(load.map(|f| [f, 0.0]));
        in_place.set_foot_loads(load.map(|f| [f, 0.0]));
        let trig = Trig::new(&q);
        let given = s.model.tick_terms(&trig, &w);
        let mut terms = given;
        let tick = copying.tick_with_terms(t, &q, &trig, &given, &w);
        assert_eq!(
            in_place.tick_with_terms_mut(t, &q, &trig, &mut terms, &w),
            tick
        );
        assert_eq!(terms, given, "t = {t}");
        let bits = |x: &controller::TickTerms| {
            let mut b = x.forces.map(f64::to_bits).to_vec();
            b.extend([x.zmp.moment0.to_bits(), x.zmp.vertical0.to_bits()]);
            b
        };
        assert_eq!(bits(&terms), bits(&given), "t = {t}");
        load = Some(plant_step(&s, (&mut q, &mut w), &tick.torques, dt));
    }
    let error = in_place.model_error();
    assert!(
        error.vertical > 10.0,
        "the correction hardly acted: {error:?}"
    );
}

/// The paper's experiment with the plant's trunk 30 % lighter and 50 % heavier than the model:
/// with the observer (paper.toml's 0.2 s) both complete, judged on the plant (every knee in front of its ankle–hip
/// line, F_y > 0 from tick to tick, the plant's ZMP inside the footprint between ticks);
/// without it both fall.
#[test]
fn trunks_far_from_the_model_walk_the_experiment() {
    for trunk in [0.7, 1.5] {
        let (outcome, rec) = run(&experiment(trunk, 0.2));
        assert_eq!(outcome, Outcome::Completed, "trunk ×{trunk}");
        common::physical(&rec);
        let (outcome, _) = run(&experiment(trunk, 0.0));
        assert!(
            matches!(outcome, Outcome::Fell { .. }),
            "trunk ×{trunk} without: {outcome:?}"
        );
    }
}

/// The observer needs the vertical reaction: without `[sensor] foot_force` it is refused,
/// naming the field and the file; so are negative, non-finite and over-long time constants.
#[test]
fn an_observer_without_its_sensor_or_with_a_bad_time_is_refused() {
    common::refused_without_foot_force(simulation::PAPER, "model_observer");
    common::refused("model_observer", "0.2", &["-0.1", "nan", "11.0", "inf"]);
}

/// The generalised force, joints q1..q6 (N m), of a horizontal force `fx` (N) at the trunk's
/// centre of mass and a torque `tau` (N m) on the trunk at joint angles `q`: virtual work by
/// central differences of the test's own body geometry (`common::bodies`, body 3 the trunk).
fn trunk_load(model: &dyn BipedModel, q: &[f64; DOF], fx: f64, tau: f64) -> [f64; DOF] {
    let p = model.parameters();
    let trunk = |q: &[f64; DOF]| {
        let b = common::bodies(p, q)[3];
        (b.2[0], b.3.unwrap())
    };
    core::array::from_fn(|k| {
        let h = 1e-6;
        let (mut up, mut down) = (*q, *q);
        up[k] += h;
        down[k] -= h;
        let ((x1, a1), (x0, a0)) = (trunk(&up), trunk(&down));
        (fx * (x1 - x0) + tau * (a1 - a0)) / (2.0 * h)
    })
}

/// A push on the trunk is the same push after a leg exchange: an observer whose estimate d̂ is
/// a horizontal force at the trunk's centre of mass and a torque on it, in random poses, holds
/// after the relabelling (the chain from the other foot: absolute angles θ5, θ4, θ3, θ2, θ1, 0)
/// the generalised force of the same load in the new chain, both from the test's own geometry,
/// to 1e-6 — where the estimate kept joint by joint is off by N m.
#[test]
fn a_push_on_the_trunk_is_the_same_push_after_the_leg_exchange() {
    let mut rng = common::Rng(7);
    let model = common::models()[0];
    let (zero, dt) = ([0.0; DOF], 1e-3);
    let terms = |q: &[f64; DOF]| {
        let mut t = model.tick_terms(&Trig::new(q), &zero);
        // M = I and a time constant of 0: one tick's missed acceleration is the estimate
        t.mass = core::array::from_fn(|i| core::array::from_fn(|k| f64::from(u8::from(i == k))));
        t
    };
    let mut moved = 0.0f64;
    for _ in 0..100 {
        let q = rng.six(-0.6, 0.6);
        let a = absolute(&q);
        let next = relative(&[a[4], a[3], a[2], a[1], a[0], 0.0]);
        let (fx, tau) = (rng.uniform(-300.0, 300.0), rng.uniform(-50.0, 50.0));
        let (before, after) = (
            trunk_load(model, &q, fx, tau),
            trunk_load(model, &next, fx, tau),
        );
        let mut o = ModelObserver::default();
        o.observe(0.0, &zero, &terms(&q), None, 0.0);
        o.commanded(0.0, &zero, &zero, 0.0);
        o.observe(dt, &before.map(|d| d * dt), &terms(&q), None, 0.0);
        let set = o.error().torque;
        for (k, (got, want)) in set.iter().zip(&before).enumerate() {
            assert!((got - want).abs() < 1e-6 * fx.abs(), "set: {k}");
        }
        o.relabel();
        o.observe(2.0 * dt, &zero, &terms(&next), None, 0.0);
        let mapped = o.error().torque;
        for k in 0..DOF {
            let (got, want) = (mapped[k], after[k]);
            assert!(
                (got - want).abs() < 1e-6 * fx.abs().max(1.0),
                "q {q:?}, joint {k}: d̂ {got} N m, the load's {want} N m"
            );
            moved = moved.max((before[k] - want).abs());
        }
    }
    assert!(moved > 10.0, "by position would do: {moved} N m");
}

/// Pushes late in a step (+20 and +30 N s at the trunk for 0.1 s from 3.9 s and 7.8 s, the
/// exchanges at 4.0 and 8.0 s): the biped walks on, judged on the plant. With d̂ kept joint
/// by joint across the exchange all four fell (+20 N s at 3.9 s on the next step's first tick,
/// the plant's ZMP 9 mm past the command; README "Robustness").
#[test]
fn a_push_late_in_a_step_walks_on_after_the_exchange() {
    for start in [3.9, 7.8] {
        for impulse in [20.0, 30.0] {
            let push = format!(
                "start = {start}\nduration = 0.1\nforce = [{:.1}, 0.0]",
                impulse / 0.1
            );
            let s = common::with_push("scenarios/paper.toml", &push).unwrap();
            let (outcome, rec) = run(&s);
            assert_eq!(outcome, Outcome::Completed, "{impulse} N s at {start} s");
            common::physical(&rec);
        }
    }
}
