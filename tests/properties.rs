//! Property tests: the control tick (walking, and along a reference) and the capture rule on
//! random finite states and task parameters never panic, and on physically meaningful states
//! the torques are always finite, with every projection (the constraint block's too); the
//! delay predictor and the rate filter return finite states on any finite input.

use controller::Projection;
use controller::TaskParameters;
use controller::models;
use controller::{Controller, ControllerConfig};
use proptest::prelude::*;

fn projection() -> impl Strategy<Value = Projection> {
    prop_oneof![
        Just(Projection::Off),
        Just(Projection::Scale),
        Just(Projection::Perpendicular),
        Just(Projection::Single),
        Just(Projection::SwingProtected),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn tick_is_finite_on_meaningful_states(
        q in prop::array::uniform6(-3.2f64..3.2),
        w in prop::array::uniform6(-30.0f64..30.0),
        step in 0.0f64..0.9,
        speed in 0.05f64..1.5,
        height in 0.5f64..0.99,
        t in 0.0f64..3.0,
        op in prop_oneof![projection(), Just(Projection::Constrained)],
        which in 0usize..2,
    ) {
        let model = models::ALL[which % models::ALL.len()];
        let config = ControllerConfig { projection: op, ..ControllerConfig::default() };
        let task = TaskParameters { step_size: step, speed, pelvis_height: height, swing_height: 0.0 };
        let c = Controller::new(model, config, task, 0.0);
        let tick = c.tick(t, &q, &w);
        prop_assert!(tick.torques.iter().all(|x| x.is_finite()), "{:?}", tick.torques);
        prop_assert!(tick.zmp.dw.iter().all(|x| x.is_finite()));
    }

    /// The late landing (`reach_speed`) past a step's planned end, however late, at any speed
    /// and depth a scenario accepts: finite torques and ω̇* on meaningful states.
    #[test]
    fn the_late_landing_tick_is_finite_however_late(
        q in prop::array::uniform6(-3.2f64..3.2),
        w in prop::array::uniform6(-30.0f64..30.0),
        late in prop_oneof![0.0f64..0.5, 0.5f64..1e6],
        reach_speed in 0.0f64..0.5,
        reach_depth in 0.0f64..0.2,
        op in prop_oneof![projection(), Just(Projection::Constrained)],
    ) {
        let config = ControllerConfig {
            projection: op,
            reach_speed,
            reach_depth,
            ..ControllerConfig::default()
        };
        let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.02 };
        let c = Controller::new(models::ALL[0], config, task, 0.0);
        let tick = c.tick(c.plan().end + late, &q, &w);
        prop_assert!(tick.torques.iter().all(|x| x.is_finite()), "{:?}", tick.torques);
        prop_assert!(tick.zmp.dw.iter().all(|x| x.is_finite()));
    }

    /// The model-error observer on: two ticks (the second differences the first's rates) on
    /// meaningful states with measured foot loads, finite torques and a finite estimate.
    #[test]
    fn tick_with_the_observer_is_finite_on_meaningful_states(
        q in prop::array::uniform6(-3.2f64..3.2),
        w in prop::array::uniform6(-30.0f64..30.0),
        w2 in prop::array::uniform6(-30.0f64..30.0),
        load in 0.0f64..3000.0,
        t in 0.0f64..3.0,
        dt in 1e-4f64..0.02,
    ) {
        let config = ControllerConfig { model_observer: 0.05, ..ControllerConfig::default() };
        let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.02 };
        let mut c = Controller::new(models::ALL[0], config, task, 0.0);
        c.set_foot_loads(Some([load, 0.0]));
        let _ = c.tick(t, &q, &w);
        let tick = c.tick(t + dt, &q, &w2);
        prop_assert!(tick.torques.iter().all(|x| x.is_finite()), "{:?}", tick.torques);
        let e = c.model_error();
        prop_assert!(e.torque.iter().all(|x| x.is_finite()) && e.vertical.is_finite());
    }

    #[test]
    fn tick_never_panics_on_any_finite_state(
        q in prop::array::uniform6(-1e6f64..1e6),
        w in prop::array::uniform6(-1e100f64..1e100),
        t in -1e9f64..1e9,
        op in prop_oneof![projection(), Just(Projection::Constrained)],
    ) {
        let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.05 };
        let config = ControllerConfig { projection: op, model_observer: 0.05, ..ControllerConfig::default() };
        let mut c = Controller::new(models::ALL[0], config, task, 0.0);
        c.set_foot_loads(Some([q[0], w[1]]));
        let _ = c.tick(t, &q, &w);
        let _ = c.tick(t + 1e-3, &q, &w);
    }

    /// The capture rule (controller::CaptureStep) on any finite state, at any time, in a stop
    /// or a walking step, ticks on: no panic, and on meaningful states the plan stays finite
    /// and the tick's torques too.
    #[test]
    fn the_capture_rule_never_panics_and_keeps_the_plan_finite(
        q in prop::array::uniform6(-1e6f64..1e6),
        w in prop::array::uniform6(-1e100f64..1e100),
        near in prop::array::uniform6(-3.2f64..3.2),
        rates in prop::array::uniform6(-30.0f64..30.0),
        t in 0.0f64..3.0,
        step in prop_oneof![Just(0.0), 0.1f64..0.9],
    ) {
        let config = ControllerConfig {
            projection: Projection::Constrained,
            capture: Some(controller::CaptureStep::default()),
            ..ControllerConfig::default()
        };
        let task = TaskParameters { step_size: step, speed: 0.4, pelvis_height: 0.9, swing_height: 0.02 };
        let mut c = Controller::new(models::ALL[0], config, task, 0.0);
        c.replan_capture(t, &q, &w);
        let _ = c.tick(t, &q, &w);
        let mut c = Controller::new(models::ALL[0], config, task, 0.0);
        // a few ticks through the step and into the next, the memory filled
        for k in 0..40 {
            let tk = t + 0.05 * k as f64;
            if c.step_due(tk) {
                c.begin_step(tk);
            }
            c.replan_capture(tk, &near, &rates);
            let plan = c.plan();
            prop_assert!(plan.targets.position.iter().all(|x| x.is_finite()), "{plan:?}");
            prop_assert!(plan.end.is_finite() && plan.end >= plan.start, "{plan:?}");
            let tick = c.tick(tk, &near, &rates);
            prop_assert!(tick.torques.iter().all(|x| x.is_finite()), "{:?}", tick.torques);
        }
    }

    /// The tick along a reference: finite torques on meaningful states and references
    /// (any projection, the constraint block's too), no panic on any finite input.
    #[test]
    fn tracking_tick_is_finite_on_meaningful_states(
        q in prop::array::uniform6(-3.2f64..3.2),
        w in prop::array::uniform6(-30.0f64..30.0),
        position in prop::array::uniform6(-1.0f64..1.0),
        velocity in prop::array::uniform6(-5.0f64..5.0),
        acceleration in prop::array::uniform6(-50.0f64..50.0),
        horizon in 0.01f64..2.0,
        op in prop_oneof![projection(), Just(Projection::Constrained)],
    ) {
        let config = ControllerConfig { projection: op, ..ControllerConfig::default() };
        let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.0 };
        let c = Controller::new(models::ALL[0], config, task, 0.0);
        let r = controller::TaskSample { position, velocity, acceleration };
        let tick = c.track(0.0, &q, &w, &r, horizon);
        prop_assert!(tick.torques.iter().all(|x| x.is_finite()), "{:?}", tick.torques);
    }

    #[test]
    fn tracking_tick_never_panics_on_any_finite_input(
        q in prop::array::uniform6(-1e6f64..1e6),
        w in prop::array::uniform6(-1e100f64..1e100),
        position in prop::array::uniform6(-1e100f64..1e100),
        acceleration in prop::array::uniform6(-1e100f64..1e100),
        horizon in -1e9f64..1e9,
    ) {
        let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.05 };
        let c = Controller::new(models::ALL[0], ControllerConfig::default(), task, 0.0);
        let r = controller::TaskSample { position, velocity: position, acceleration };
        let _ = c.track(0.0, &q, &w, &r, horizon);
    }

    /// The delay predictor on any finite input: delays up to its longest, any period, commands
    /// and torque changes of any size, leg exchanges between them — no panic, and a finite
    /// measurement comes back finite (predicted, or as it was where the prediction overflows).
    #[test]
    fn the_delay_predictor_is_finite_on_any_finite_input(
        ticks in 0usize..=controller::MAX_PREDICTED_TICKS,
        dt in 1e-6f64..1.0,
        commands in prop::collection::vec(prop::array::uniform6(-1.7e308f64..1.7e308), 1..40),
        change in prop::array::uniform6(-1.7e308f64..1.7e308),
        exchange_every in 1usize..10,
        q in prop::array::uniform6(-1e6f64..1e6),
        w in prop::array::uniform6(-1e100f64..1e100),
    ) {
        let mut p = controller::DelayPredictor::new(ticks, dt).expect("a valid delay and period");
        let mass = models::ALL[0].mass_matrix(&controller::Trig::new(&q));
        for (k, dw) in commands.iter().enumerate() {
            if k % 2 == 0 {
                p.commanded(dw);
            } else {
                let applied = controller::applied_accelerations(&mass, dw, &change);
                p.commanded(&applied.unwrap_or([f64::NAN; 6]));
            }
            if k % exchange_every == 0 {
                p.exchange();
            }
            let (qp, wp) = p.predict(&q, &w);
            prop_assert!(qp.iter().chain(&wp).all(|x| x.is_finite()), "{qp:?} {wp:?}");
        }
    }

    /// The rate filter on any finite input: any τ and period, rates and commands of any size,
    /// resets between them — no panic, and finite rates in give finite rates out.
    #[test]
    fn the_rate_filter_is_finite_on_any_finite_input(
        tau in -1.0f64..10.0,
        dt in 1e-6f64..1.0,
        rates in prop::collection::vec(prop::array::uniform6(-1.7e308f64..1.7e308), 1..40),
        commands in prop::collection::vec(prop::array::uniform6(-1.7e308f64..1.7e308), 1..40),
        reset_every in 1usize..10,
    ) {
        let mut f = controller::RateFilter::new(tau);
        for (k, w) in rates.iter().enumerate() {
            let out = f.filter(dt, w);
            prop_assert!(out.iter().all(|x| x.is_finite()), "{out:?}");
            f.commanded(&commands[k % commands.len()]);
            if k % reset_every == 0 {
                f.reset();
            }
        }
    }

    /// The mass estimate on any input: any times (also backwards), forces missing or of any
    /// size, any velocities, time constants and model weights — no panic, and π̂ finite and
    /// within its range.
    #[test]
    fn the_mass_estimate_is_finite_and_in_its_range_on_any_input(
        samples in prop::collection::vec(
            (-1e6f64..1e6, prop::option::of(-1.7e308f64..1.7e308), -1.7e308f64..1.7e308),
            1..60,
        ),
        tau in -1.0f64..10.0,
        mass in -10.0f64..1e6,
    ) {
        let mut e = controller::MassEstimate::default();
        let [lo, hi] = controller::MASS_SCALE_RANGE;
        for (t, force, velocity) in samples {
            let s = e.observe(t, force, velocity, (mass, 9.81), tau);
            prop_assert!(s.is_finite() && (lo..=hi).contains(&s), "{s}");
        }
    }
}
