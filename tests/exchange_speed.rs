//! The exchange speed (`exchange_speed` in a scenario, controller::exchange_speed): the pelvis
//! end speed that puts the capture point at touch-down on the new footprint's heel, checked
//! against the centre of mass moved along the pelvis path by the geometric inverse kinematics
//! (finite differences), not through the Jacobian the rule uses.

use controller::models::paper::Paper;
use controller::{
    BipedModel, DOF, GaitTargets, TaskParameters, exchange_speed, geometric_parameters, task_pose,
};

mod common;

use common::Rng;

/// The CM (x, y) of the pose with the task coordinates `position`, m ([`common::pose_cm`]).
fn cm(position: &[f64; DOF]) -> Option<[f64; 2]> {
    common::pose_cm(position)
}

/// ξ = x_cm + ẋ_cm/ω₀ at the end of `targets` with the pelvis moving at `speed` and every
/// other task coordinate at rest: ẋ_cm by central differences of the CM along the pelvis x.
fn capture_point(targets: &GaitTargets, speed: f64) -> Option<f64> {
    let h = 1e-6;
    let along = |dx: f64| {
        let mut p = targets.position;
        p[0] += dx;
        cm(&p)
    };
    let (at, ahead, behind) = (along(0.0)?, along(h)?, along(-h)?);
    let per_metre = (ahead[0] - behind[0]) / (2.0 * h);
    let omega = (Paper.parameters().gravity / at[1]).sqrt();
    Some(at[0] + per_metre * speed / omega)
}

/// On random steps, speeds, pelvis heights and trunk angles: where the rule raises the
/// paper's 1.5 × speed, the capture point at touch-down lies on the new footprint's heel
/// (to 1 µm); where it keeps it, the capture point is at or ahead of the heel already.
/// Taking the CM's speed equal to the pelvis's (no ratio) fails it.
#[test]
fn the_exchange_speed_puts_the_touch_down_capture_point_on_the_new_heel() {
    let heel = Paper.parameters().footprint_min + 0.004;
    let mut rng = Rng(7);
    let (mut raised, mut kept) = (0, 0);
    for _ in 0..2000 {
        let task = TaskParameters {
            step_size: rng.uniform(0.1, 0.8),
            speed: rng.uniform(0.05, 1.2),
            pelvis_height: rng.uniform(0.8, 0.95),
            swing_height: 0.0,
        };
        let targets = geometric_parameters(&task, rng.uniform(-0.3, 0.3), 1.0);
        let Some(v) = exchange_speed(&Paper, &targets, heel) else {
            // no end pose: a leg cannot reach it
            assert!(task_pose(&Paper, &targets.position).is_none(), "{task:?}");
            continue;
        };
        let new_heel = task.step_size + heel;
        let xi = capture_point(&targets, v).expect("the end pose");
        if v > 1.5 * task.speed {
            raised += 1;
            assert!(
                (xi - new_heel).abs() < 1e-6,
                "{task:?}: ξ {xi} heel {new_heel}"
            );
        } else {
            kept += 1;
            assert_eq!(v, 1.5 * task.speed);
            assert!(xi >= new_heel - 1e-9, "{task:?}: ξ {xi} heel {new_heel}");
        }
    }
    assert!(raised > 300 && kept > 300, "raised {raised}, kept {kept}");
}

/// The paper's experiment's steps (0.4 m at 0.4 m/s, 0.8 m at 0.8 m/s, trunk −0.23 rad,
/// pelvis 0.9 m) keep the paper's 1.5 × speed: the rule leaves its run alone.
#[test]
fn the_papers_steps_keep_their_end_speed() {
    let heel = Paper.parameters().footprint_min + 0.004;
    for (step, speed) in [(0.4, 0.4), (0.8, 0.8)] {
        let task = TaskParameters {
            step_size: step,
            speed,
            pelvis_height: 0.9,
            swing_height: 0.02,
        };
        let targets = geometric_parameters(&task, -0.23, 1.0);
        assert_eq!(exchange_speed(&Paper, &targets, heel), Some(1.5 * speed));
    }
}
