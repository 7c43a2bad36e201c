//! The states and controllers the tick benchmarks run on, shared by `benches/tick.rs` and
//! `examples/tick_cost.rs` (included by path): the default walk's records in its 0.4 m phase
//! (t in 2..3 s) and controllers planned as in a step that started at t = 2.

use controller::models::paper::Paper;
use controller::{Controller, ControllerConfig, Projection, TaskParameters};
use simulation::{Record, Recorded, Scenario, simulate};

/// The default walk's records with t in (2, 3) s.
pub fn walk_records() -> Vec<Record> {
    let mut run = Recorded::all();
    simulate(&Scenario::paper(), &mut run);
    run.records
        .into_iter()
        .filter(|r| r.t > 2.0 && r.t < 3.0)
        .collect()
}

/// The default scenario's controller settings (trunk rule, IK threshold) with `projection`.
pub fn config(projection: Projection) -> ControllerConfig {
    let scenario = Scenario::paper();
    ControllerConfig {
        trunk: scenario.controller.trunk,
        ik_epsilon: scenario.controller.ik_epsilon,
        projection,
        ..ControllerConfig::default()
    }
}

/// A controller with `projection` whose third step (0.4 m at 0.4 m/s) began at t = 2 s.
pub fn planned(projection: Projection) -> Controller<'static, Paper> {
    let task = TaskParameters {
        step_size: 0.4,
        speed: 0.4,
        pelvis_height: 0.9,
        swing_height: 0.0,
    };
    let mut c = Controller::new(&Paper, config(projection), task, 0.0);
    for k in 1..=2 {
        c.begin_step(k as f64);
    }
    c
}

/// The benchmarks' three states among `records` (of [`walk_records`]), the first of each kind.
pub struct BenchStates<'r> {
    /// Neither the paper's ZMP check nor the constraint block acts.
    pub free: &'r Record,
    /// The perpendicular and the swing-protected projections both act.
    pub projected: &'r Record,
    /// Two or more rows of the constraint block are active.
    pub limited: &'r Record,
}

/// The states of [`BenchStates`], each chosen by running the controllers of [`planned`] on the
/// recorded states.
pub fn bench_states(records: &[Record]) -> BenchStates<'_> {
    let paper = planned(ControllerConfig::default().projection);
    let protected = planned(Projection::SwingProtected);
    let constrained = planned(Projection::Constrained);
    let acts = |c: &Controller<'_, Paper>, r: &Record| c.tick(r.t, &r.q, &r.w).zmp.active.is_some();
    let first = |pick: &dyn Fn(&Record) -> bool| {
        records
            .iter()
            .find(|r| pick(r))
            .expect("a tick of this kind")
    };
    BenchStates {
        free: first(&|r| !acts(&paper, r) && !acts(&constrained, r)),
        projected: first(&|r| acts(&paper, r) && acts(&protected, r)),
        limited: first(&|r| {
            constrained
                .tick(r.t, &r.q, &r.w)
                .constraints
                .active
                .count_ones()
                >= 2
        }),
    }
}
