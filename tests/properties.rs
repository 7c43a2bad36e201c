//! Property tests: the control tick on random finite states and task parameters never panics,
//! and on physically meaningful states it always returns finite torques.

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
        op in projection(),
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

    #[test]
    fn tick_never_panics_on_any_finite_state(
        q in prop::array::uniform6(-1e6f64..1e6),
        w in prop::array::uniform6(-1e100f64..1e100),
        t in -1e9f64..1e9,
        op in projection(),
    ) {
        let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.05 };
        let config = ControllerConfig { projection: op, ..ControllerConfig::default() };
        let c = Controller::new(models::ALL[0], config, task, 0.0);
        let _ = c.tick(t, &q, &w);
    }
}
