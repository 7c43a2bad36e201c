//! Timing of the control tick, the sensor path's filters, the dynamics terms, forward dynamics
//! and a whole walk.
//! Run: `cargo bench --bench tick` (see benches/README.md).

#[path = "../examples/common/states.rs"]
mod states;

use std::hint::black_box;

use controller::models::paper::Paper;
use controller::{
    AngleFilter, BipedModel, ControllerConfig, DOF, DelayPredictor, Projection, RateFilter, Trig,
    applied_accelerations,
};
use criterion::{Criterion, criterion_group, criterion_main};
use simulation::{JointState, Ldlt, Scenario, forward_dynamics, rkn_step, simulate};

fn bench(c: &mut Criterion) {
    let scenario = Scenario::paper();
    let records = states::walk_records();
    // plans of a step that started at t = 2 (the records were taken in the 0.4 m phase)
    let planned = states::planned;
    let controller = planned(ControllerConfig::default().projection);
    // the default scenario's operator: perpendicular in the null space of the swing foot
    let protected = planned(Projection::SwingProtected);
    let constrained = planned(Projection::Constrained);
    let states::BenchStates {
        free,
        projected,
        limited,
    } = states::bench_states(&records);
    let mut g = c.benchmark_group("control tick");
    for (name, ctl, state) in [
        ("tick, projection inactive", &controller, free),
        ("tick, projection active", &controller, projected),
        (
            "tick, swing-protected projection active",
            &protected,
            projected,
        ),
        ("tick, constrained, no row violated", &constrained, free),
        (
            "tick, constrained, several rows active",
            &constrained,
            limited,
        ),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| ctl.tick(black_box(state.t), black_box(&state.q), black_box(&state.w)))
        });
    }
    g.finish();

    // what sits between a robot's sensors and the tick, per tick (state of the free case)
    let mut g = c.benchmark_group("sensor path");
    let dt = 1e-3;
    let mut angles = AngleFilter::new(0.05);
    angles.filter(dt, &free.q, &free.w);
    g.bench_function("AngleFilter::filter", |b| {
        b.iter(|| angles.filter(dt, black_box(&free.q), black_box(&free.w)))
    });
    let mut rates = RateFilter::new(0.015);
    rates.filter(dt, &free.w);
    g.bench_function("RateFilter::commanded + filter", |b| {
        b.iter(|| {
            rates.commanded(black_box(&[0.0; DOF]));
            rates.filter(dt, black_box(&free.w))
        })
    });
    for ticks in [5, 100] {
        let mut predictor = DelayPredictor::new(ticks, dt).expect("within the ring");
        for _ in 0..ticks {
            predictor.commanded(&[1.0; DOF]);
        }
        g.bench_function(format!("DelayPredictor::predict, {ticks} ticks"), |b| {
            b.iter(|| predictor.predict(black_box(&free.q), black_box(&free.w)))
        });
    }
    let mass = Paper.mass_matrix(&Trig::new(&free.q));
    let clipped = [0.0, 50.0, 0.0, 0.0, -20.0, 0.0];
    g.bench_function("applied_accelerations (a clipped torque)", |b| {
        b.iter(|| applied_accelerations(black_box(&mass), black_box(&free.w), black_box(&clipped)))
    });
    g.finish();

    let free = JointState {
        q: free.q,
        w: free.w,
    };
    let trig = Trig::new(&free.q);
    let w = free.w;
    let mut g = c.benchmark_group("dynamics");
    g.bench_function("Trig::new (6 sin_cos)", |b| {
        b.iter(|| Trig::new(black_box(&free.q)))
    });
    g.bench_function("tick_terms (M, f, J, J̇ω, ZMP plane)", |b| {
        b.iter(|| Paper.tick_terms(black_box(&trig), black_box(&w)))
    });
    g.bench_function("mass_matrix + forces", |b| {
        b.iter(|| {
            (
                Paper.mass_matrix(black_box(&trig)),
                Paper.forces(black_box(&trig), black_box(&w)),
            )
        })
    });
    g.bench_function("mass_matrix", |b| {
        b.iter(|| Paper.mass_matrix(black_box(&trig)))
    });
    g.bench_function("forces", |b| {
        b.iter(|| Paper.forces(black_box(&trig), black_box(&w)))
    });
    g.bench_function("absolute_mass_matrix", |b| {
        b.iter(|| Paper.absolute_mass_matrix(black_box(&trig)))
    });
    g.bench_function("absolute_forces", |b| {
        b.iter(|| Paper.absolute_forces(black_box(&trig), black_box(&w)))
    });
    let m_abs = Paper.absolute_mass_matrix(&trig);
    g.bench_function("LDLᵀ factorisation of M_θ", |b| {
        b.iter(|| Ldlt::new(black_box(&m_abs)))
    });
    let factor = Ldlt::new(&m_abs).expect("positive definite");
    g.bench_function("LDLᵀ solve", |b| b.iter(|| factor.solve(black_box(&w))));
    g.bench_function("task_jacobian", |b| {
        b.iter(|| Paper.task_jacobian(black_box(&trig)))
    });
    g.bench_function("task_bias", |b| {
        b.iter(|| Paper.task_bias(black_box(&trig), black_box(&w)))
    });
    g.bench_function("zmp_coefficients", |b| {
        b.iter(|| Paper.zmp_coefficients(black_box(&trig), black_box(&w)))
    });
    let terms = Paper.tick_terms(&trig, &w);
    g.bench_function("block: forward kinematics (J ω)", |b| {
        b.iter(|| controller::forward_kinematics(black_box(&terms), black_box(&w)))
    });
    let rhs = [0.3, -0.2, 0.5, 1.0, -1.0, 0.2];
    g.bench_function("block: inverse kinematics (accelerations)", |b| {
        b.iter(|| {
            controller::joint_accelerations(black_box(&terms.jacobian), black_box(&rhs), 0.05)
        })
    });
    g.bench_function("block: non-linear ctrl (ZMP check, inactive)", |b| {
        b.iter(|| {
            controller::nonlinear_ctrl(
                black_box(&terms.zmp),
                black_box(&[0.0; DOF]),
                -10.0,
                10.0,
                controller::Projection::Perpendicular,
                &terms.jacobian,
            )
        })
    });
    g.bench_function("block: inverse dynamics", |b| {
        b.iter(|| {
            controller::inverse_dynamics(
                black_box(&terms.mass),
                black_box(&terms.forces),
                black_box(&rhs),
            )
        })
    });
    g.bench_function("block: ctrl, eq. (5) x 6", |b| {
        b.iter(|| {
            let mut a = [0.0; DOF];
            for i in 0..DOF {
                a[i] = controller::time_law(
                    black_box(rhs[i]),
                    black_box(0.1),
                    black_box(0.2),
                    black_box(0.3),
                    black_box(0.5),
                    0.01,
                );
            }
            a
        })
    });
    let torques = [10.0; DOF];
    g.bench_function("forward dynamics (Trig, M, f, LDLᵀ solve)", |b| {
        b.iter(|| forward_dynamics(&Paper, black_box(&free), black_box(&torques)))
    });
    g.bench_function("RKN step (plant integrator)", |b| {
        b.iter(|| rkn_step(&Paper, black_box(&free), black_box(&torques), 2.5e-4))
    });
    g.finish();

    let mut g = c.benchmark_group("walk");
    g.sample_size(20);
    g.bench_function("paper scenario, 13 s simulated", |b| {
        b.iter(|| simulate(black_box(&scenario), &mut ()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
