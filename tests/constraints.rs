#![allow(clippy::needless_range_loop)]
//! The constraint block (the generalised non-linear ctrl): its special case is the paper's
//! point B, and at its solution every limit holds when measured independently of the rows
//! (torques by inverse dynamics, the ground reaction and the sole heights by finite differences
//! of the generated centre of mass and body points along the motion).

mod common;

use common::{Rng, models};
use controller::{
    BipedModel, CONSTRAINT_ROWS, ConstraintConfig, ConstraintInputs, ConstraintSet, DOF,
    JointLimits, Projection, StanceLoad, TaskState, TickTerms, Trig, Weighting, constrained_ctrl,
    constraint_rows, forward_kinematics, inverse_dynamics, nonlinear_ctrl, slacks,
};

/// The prepared rows of `config` for `model`.
fn rows_of(model: &dyn BipedModel, config: &ConstraintConfig) -> ConstraintSet {
    ConstraintSet::new(config, model.parameters())
}

/// The state and terms one test case needs.
struct Case {
    q: [f64; DOF],
    w: [f64; DOF],
    terms: TickTerms,
    task: TaskState,
    footprint: [f64; 2],
    /// The stance foot's measured load (`None`: no foot force sensor).
    stance_load: Option<StanceLoad>,
}

impl Case {
    fn new(model: &dyn BipedModel, q: [f64; DOF], w: [f64; DOF]) -> Case {
        let p = model.parameters();
        let terms = model.tick_terms(&Trig::new(&q), &w);
        Case {
            task: forward_kinematics(&terms, &w),
            terms,
            q,
            w,
            footprint: [p.footprint_min, p.footprint_max],
            stance_load: None,
        }
    }

    /// A standing-like random state (knees bent forward, feet near the floor, rates up to
    /// 1 rad/s) and a random request ω̇ of up to 20 rad/s².
    fn standing_like(model: &dyn BipedModel, rng: &mut Rng) -> (Case, [f64; DOF]) {
        let mut q = rng.six(-0.3, 0.3);
        q[1] = rng.uniform(0.2, 1.0);
        q[4] = -rng.uniform(0.2, 1.0);
        let case = Case::new(model, q, rng.six(-1.0, 1.0));
        (case, rng.six(-20.0, 20.0))
    }

    fn inputs<'a>(&'a self, _model: &'a dyn BipedModel) -> ConstraintInputs<'a> {
        ConstraintInputs {
            q: &self.q,
            w: &self.w,
            terms: &self.terms,
            task: &self.task,
            // the swing foot angle's sine and cosine by the standard library, not the tick's Trig
            foot: [self.task.position[5].sin(), self.task.position[5].cos()],
            footprint: self.footprint,
            stance_load: self.stance_load,
            swing_acceleration: None,
        }
    }

    fn solve(
        &self,
        model: &dyn BipedModel,
        config: &ConstraintConfig,
        dw: &[f64; DOF],
    ) -> controller::ConstrainedControl {
        let inputs = self.inputs(model);
        constrained_ctrl(&inputs, &rows_of(model, config), dw, 0)
    }
}

/// Only the ZMP rows (and F_y ≥ 0), W = I: the nearest point of the ZMP half-spaces is the foot
/// of the perpendicular on the violated ZMP-plane — the paper's ω̇*₂ (Fig. 3's point B).
#[test]
fn with_only_the_zmp_rows_and_w_identity_the_solution_is_the_papers_point_b() {
    let config = ConstraintConfig {
        min_vertical: 0.0,
        friction: f64::INFINITY,
        torques: false,
        joint_angles: false,
        floor_clearance: false,
        weighting: Weighting::Joint,
        ..ConstraintConfig::default()
    };
    let mut rng = Rng(41);
    for model in models() {
        let mut compared = 0;
        for _ in 0..3000 {
            let case = Case::new(model, rng.six(-0.5, 0.5), rng.six(-1.0, 1.0));
            let dw = rng.six(-5.0, 5.0);
            let paper = nonlinear_ctrl(
                &case.terms.zmp,
                &dw,
                case.footprint[0],
                case.footprint[1],
                Projection::Perpendicular,
                &case.terms.jacobian,
            );
            // the paper's operator is defined for F_y > 0 on both sides
            if paper.active.is_none() || paper.infeasible || !(paper.zmp_requested.is_finite()) {
                continue;
            }
            let ours = case.solve(model, &config, &dw);
            let scale = 1.0 + dw.iter().map(|v| v.abs()).fold(0.0, f64::max);
            for k in 0..DOF {
                assert!(
                    (ours.dw[k] - paper.dw[k]).abs() < 1e-9 * scale,
                    "{:?} vs {:?}",
                    ours.dw,
                    paper.dw
                );
            }
            assert_eq!(ours.relaxed, 0);
            compared += 1;
        }
        assert!(compared > 300, "only {compared} active projections");
    }
}

/// The default weighting (task space, W = Jᵀ D J): the block's answer satisfies the optimality
/// conditions of that W built here from the generated J, W (ω̇* − ω̇_des) = Σ λ_i c_i over the
/// active rows with λ_i ≥ 0 and each active row at its bound — independent of the structured
/// factor J⁻¹ D^(−1/2) the block solves with.
#[test]
fn the_task_weighting_answer_is_optimal_for_jt_d_j() {
    let config = ConstraintConfig::default();
    let Weighting::Task(d) = config.weighting else {
        panic!("the default weighting is in task space");
    };
    let mut rng = Rng(43);
    for model in models() {
        let mut checked = 0;
        for _ in 0..3000 {
            let (case, dw) = Case::standing_like(model, &mut rng);
            let out = case.solve(model, &config, &dw);
            if out.relaxed != 0 || out.active == 0 {
                continue;
            }
            let j = &case.terms.jacobian;
            let w: Vec<Vec<f64>> = (0..DOF)
                .map(|i| {
                    (0..DOF)
                        .map(|k| (0..DOF).map(|r| j[r][i] * d[r] * j[r][k]).sum())
                        .collect()
                })
                .collect();
            let step: Vec<f64> = (0..DOF).map(|k| out.dw[k] - dw[k]).collect();
            let g: Vec<f64> = (0..DOF)
                .map(|i| (0..DOF).map(|k| w[i][k] * step[k]).sum())
                .collect();
            let rows = constraint_rows(&case.inputs(model), &rows_of(model, &config));
            let active: Vec<usize> = (0..CONSTRAINT_ROWS)
                .filter(|i| out.active & (1 << i) != 0)
                .collect();
            // least squares g = Cᵀ λ by the normal equations (C Cᵀ) λ = C g
            let n = active.len();
            let c = |a: usize| &rows.normal[active[a]];
            let mut system: Vec<Vec<f64>> = (0..n)
                .map(|a| {
                    let mut r: Vec<f64> = (0..n)
                        .map(|b| (0..DOF).map(|k| c(a)[k] * c(b)[k]).sum())
                        .collect();
                    r.push((0..DOF).map(|k| c(a)[k] * g[k]).sum());
                    r
                })
                .collect();
            let Some(lambda) = solve_linear(&mut system) else {
                continue; // dependent active rows: multipliers not unique
            };
            let size = 1.0 + g.iter().map(|v| v.abs()).fold(0.0, f64::max);
            for k in 0..DOF {
                let ct: f64 = (0..n).map(|a| c(a)[k] * lambda[a]).sum();
                assert!(
                    (g[k] - ct).abs() < 1e-6 * size,
                    "stationarity {k}: {} vs {ct}",
                    g[k]
                );
            }
            for a in 0..n {
                let norm = c(a).iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!(
                    lambda[a] * norm >= -1e-6 * size,
                    "λ = {} on row {}",
                    lambda[a],
                    active[a]
                );
                let slack: f64 =
                    (0..DOF).map(|k| c(a)[k] * out.dw[k]).sum::<f64>() - rows.bound[active[a]];
                assert!(slack.abs() < 1e-8 * (norm * (1.0 + size) + rows.bound[active[a]].abs()));
            }
            checked += 1;
        }
        assert!(checked > 300, "only {checked} answers with active rows");
    }
}

/// Gaussian elimination with partial pivoting on an augmented n × (n+1) system; `None` when
/// (nearly) singular.
fn solve_linear(k: &mut [Vec<f64>]) -> Option<Vec<f64>> {
    let n = k.len();
    let scale = k.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for col in 0..n {
        let p = (col..n).max_by(|&a, &b| k[a][col].abs().total_cmp(&k[b][col].abs()))?;
        if k[p][col].abs() <= 1e-10 * scale {
            return None;
        }
        k.swap(col, p);
        for r in col + 1..n {
            let f = k[r][col] / k[col][col];
            for c in col..=n {
                k[r][c] -= f * k[col][c];
            }
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|c| k[r][c] * x[c]).sum();
        x[r] = (k[r][n] - s) / k[r][r];
    }
    Some(x)
}

/// Heights of the swing heel and toe at joint angles `q`, from the generated body points.
fn sole_heights(model: &dyn BipedModel, q: &[f64; DOF]) -> [f64; 2] {
    let points = model.body_points(&Trig::new(q));
    [points[5][1], points[6][1]]
}

/// At the solution every row holds, measured without the rows: T = M ω̇* − f against the
/// torque limits; F_x and F_y as m_total (a_cm + g) by a central difference of the generated
/// centre-of-mass velocity along ω(t) = ω + ω̇* t; the sole heights' second derivative by a
/// central difference of the body points along q(t) = q + ω t + ½ ω̇* t².
#[test]
fn every_limit_holds_at_the_solution_measured_independently() {
    let config = ConstraintConfig::default();
    let mut rng = Rng(7);
    for model in models() {
        let p = model.parameters();
        let (mut checked, mut active) = (0, 0);
        for _ in 0..3000 {
            // standing-like states: knees bent forward, feet near the floor
            let (case, dw) = Case::standing_like(model, &mut rng);
            let (q, w) = (case.q, case.w);
            let out = case.solve(model, &config, &dw);
            if out.relaxed != 0 {
                continue; // rows given up: checked by the infeasible test
            }
            checked += 1;
            active += (out.active != 0) as usize;
            let tol = 1e-7;
            // torques
            let t = inverse_dynamics(&case.terms.mass, &case.terms.forces, &out.dw);
            // the block's reported loads are those of ω̇* (the tick applies its torques)
            for k in 0..DOF {
                assert!((out.loads.torques[k] - t[k]).abs() <= 1e-9 * (1.0 + t[k].abs()));
            }
            let vertical = case.terms.zmp.vertical_at(&out.dw);
            assert!((out.loads.vertical - vertical).abs() <= 1e-9 * (1.0 + vertical.abs()));
            for k in 0..DOF {
                assert!(t[k].abs() <= p.limits.joint(k).torque * (1.0 + tol) + tol);
            }
            // ground reaction from the centre of mass
            let h = 1e-5;
            let v = |s: f64| {
                let wq: [f64; DOF] = std::array::from_fn(|k| w[k] + s * out.dw[k]);
                let qq: [f64; DOF] = std::array::from_fn(|k| q[k] + s * w[k]);
                model.centre_of_mass(&Trig::new(&qq), &wq).velocity
            };
            let (a, b) = (v(h), v(-h));
            let fx = p.total_mass * (a[0] - b[0]) / (2.0 * h);
            let fy = p.total_mass * ((a[1] - b[1]) / (2.0 * h) + p.gravity);
            let scale = 1e-5 * p.total_mass * p.gravity;
            assert!(fy >= config.min_vertical * p.total_mass * p.gravity - scale);
            assert!(fx.abs() <= config.friction * fy + scale, "{fx} vs μ {fy}");
            // the ZMP
            let zmp = case.terms.zmp.zmp_at(&out.dw).unwrap();
            assert!(zmp >= case.footprint[0] - 1e-9 && zmp <= case.footprint[1] + 1e-9);
            // joint barriers on the anatomical angles
            let lambda = config.barrier_rate;
            for k in 0..DOF {
                let s = JointLimits::anatomical_sign(k);
                let [lo, hi] = p.limits.joint(k).angle;
                let (an, rate, acc) = (s * q[k], s * w[k], s * out.dw[k]);
                let lo = lo + config.angle_margin;
                let hi = hi - config.angle_margin;
                assert!(acc >= -2.0 * lambda * rate - lambda * lambda * (an - lo) - 1e-7);
                assert!(acc <= -2.0 * lambda * rate + lambda * lambda * (hi - an) + 1e-7);
            }
            // the swing sole's heights
            let d = 1e-5;
            let at = |s: f64| {
                let qq: [f64; DOF] =
                    std::array::from_fn(|k| q[k] + s * w[k] + 0.5 * s * s * out.dw[k]);
                sole_heights(model, &qq)
            };
            let (up, mid, down) = (at(d), at(0.0), at(-d));
            for i in 0..2 {
                let height = mid[i];
                let rate = (up[i] - down[i]) / (2.0 * d);
                let acc = (up[i] - 2.0 * mid[i] + down[i]) / (d * d);
                let bound = -2.0 * lambda * rate - lambda * lambda * height;
                // central differences: O(d²) truncation, O(ε/d²) rounding
                assert!(
                    acc >= bound - 1e-6 * (1.0 + bound.abs()) - 1e-3,
                    "sole point {i}: ḧ = {acc}, h = {height}, ḣ = {rate}"
                );
            }
        }
        assert!(
            checked > 1000 && active > 500,
            "{checked} checked, {active} active"
        );
    }
}

/// With the stance foot's measured normal force F_n the stance ankle's torque, by inverse
/// dynamics at the answer, stays within what that load can carry, x_lo F_n ≤ T_1 ≤ x_hi F_n
/// (loads from 0 to 1.5 m g, the interval the footprint or a random one inside it; at 0 the
/// ankle is free of torque); a load that the unbounded answer already respects changes
/// nothing, and a load that is not finite counts as none.
#[test]
fn the_stance_ankle_carries_no_more_than_its_measured_load() {
    let config = ConstraintConfig::default();
    let mut rng = Rng(11);
    for model in models() {
        let p = model.parameters();
        let weight = p.total_mass * p.gravity;
        let (mut bound, mut unchanged) = (0, 0);
        for n in 0..3000 {
            let (mut case, dw) = Case::standing_like(model, &mut rng);
            let free = case.solve(model, &config, &dw);
            let load = if n % 10 == 0 {
                0.0
            } else {
                rng.uniform(0.0, 1.5 * weight)
            };
            let (lo, hi) = if n % 4 != 0 {
                (case.footprint[0], case.footprint[1])
            } else {
                let a = rng.uniform(case.footprint[0], case.footprint[1]);
                (a, rng.uniform(a, case.footprint[1]))
            };
            let stance = |force| {
                Some(StanceLoad {
                    force,
                    footprint: [lo, hi],
                })
            };
            case.stance_load = stance(load);
            let out = case.solve(model, &config, &dw);
            assert!(out.dw.iter().all(|v| v.is_finite()));
            if out.relaxed != 0 || free.relaxed != 0 {
                continue;
            }
            let t = inverse_dynamics(&case.terms.mass, &case.terms.forces, &out.dw)[0];
            let (lo, hi) = (lo * load, hi * load);
            let tol = 1e-7 * (1.0 + t.abs());
            assert!(
                t >= lo - tol && t <= hi + tol,
                "T_1 {t} outside [{lo}, {hi}]"
            );
            let t_free = free.loads.torques[0];
            if t_free > lo + 1e-6 && t_free < hi - 1e-6 {
                for k in 0..DOF {
                    let scale = 1e-9 * (1.0 + free.dw[k].abs());
                    assert!((out.dw[k] - free.dw[k]).abs() <= scale, "{k}: changed");
                }
                unchanged += 1;
            } else {
                bound += 1;
            }
            case.stance_load = stance(f64::NAN);
            assert_eq!(case.solve(model, &config, &dw).dw, free.dw);
        }
        assert!(
            bound > 300 && unchanged > 300,
            "{bound} bound, {unchanged} unchanged"
        );
    }
}

/// Rows with no common solution: classes are given up in the documented order and the answer
/// stays finite.
#[test]
fn conflicting_limits_are_relaxed_in_order_never_nan() {
    let mut config = ConstraintConfig::default();
    let mut rng = Rng(3);
    for model in models() {
        let p = model.parameters();
        let mut relaxed = 0;
        for n in 0..2000 {
            let q = rng.six(-0.5, 0.5);
            let w = rng.six(-3.0, 3.0);
            let case = Case::new(model, q, w);
            let dw = rng.six(-50.0, 50.0);
            // tiny torque limits and friction at times: no ω̇ can hold a 70 kg body with them
            config.friction = if n % 2 == 0 { 0.6 } else { 0.01 };
            let out = case.solve(model, &config, &dw);
            assert!(out.dw.iter().all(|v| v.is_finite()), "{out:?}");
            relaxed += (out.relaxed > 0) as usize;
            if out.relaxed == 0 {
                let zmp = case.terms.zmp.zmp_at(&out.dw).unwrap();
                assert!(zmp >= p.footprint_min - 1e-9 && zmp <= p.footprint_max + 1e-9);
            }
        }
        assert!(relaxed > 50, "only {relaxed} relaxed problems");
    }
}

/// The tick's quick check (`slacks`, from M_O, F_y, F_x, T and the barriers) and the QP's rows
/// (`constraint_rows`) are two writings of the same 31 inequalities: equal slacks.
#[test]
fn the_quick_check_and_the_rows_agree() {
    let config = ConstraintConfig::default();
    let mut rng = Rng(11);
    for model in models() {
        for _ in 0..2000 {
            let case = Case::new(model, rng.six(-0.5, 0.5), rng.six(-2.0, 2.0));
            let dw = rng.six(-20.0, 20.0);
            let inputs = case.inputs(model);
            let (quick, _) = slacks(&inputs, &rows_of(model, &config), &dw);
            let rows = constraint_rows(&inputs, &rows_of(model, &config));
            for i in 0..CONSTRAINT_ROWS {
                let c = &rows.normal[i];
                let slack: f64 = (0..DOF).map(|k| c[k] * dw[k]).sum::<f64>() - rows.bound[i];
                let scale =
                    1.0 + rows.bound[i].abs() + c.iter().map(|v| v.abs()).sum::<f64>() * 20.0;
                assert!(
                    (quick[i] - slack).abs() < 1e-9 * scale,
                    "row {i}: {} vs {slack}",
                    quick[i]
                );
            }
        }
    }
}

/// The warm start (the previous tick's active set solved as equalities, kept when its
/// multipliers are ≥ 0 and every row holds) gives the cold solve's answer; a wrong hint falls
/// back to the full solve and gives it too.
#[test]
fn the_warm_start_gives_the_cold_answer() {
    let config = ConstraintConfig::default();
    let mut rng = Rng(13);
    for model in models() {
        let (mut warm_hits, mut sole_hits) = (0, 0);
        for _ in 0..3000 {
            let (case, dw) = Case::standing_like(model, &mut rng);
            let inputs = case.inputs(model);
            let cold = constrained_ctrl(&inputs, &rows_of(model, &config), &dw, 0);
            if cold.relaxed != 0 || cold.active == 0 {
                continue;
            }
            let scale = 1.0
                + dw.iter()
                    .chain(&cold.dw)
                    .map(|v| v.abs())
                    .fold(0.0, f64::max);
            let wrong = (rng.uniform(0.0, 1.0) * (1u64 << 31) as f64) as u32;
            // the inactive row nearest to binding: made an equality, it is feasible but pulls
            // ω̇ with a negative multiplier (the warm start must see it is not optimal)
            let rows = constraint_rows(&inputs, &rows_of(model, &config));
            let nearest = (0..CONSTRAINT_ROWS)
                .filter(|i| cold.active & (1 << i) == 0)
                .min_by(|&a, &b| {
                    let slack = |i: usize| {
                        let c = &rows.normal[i];
                        let n = c.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
                        ((0..DOF).map(|k| c[k] * cold.dw[k]).sum::<f64>() - rows.bound[i]) / n
                    };
                    slack(a).total_cmp(&slack(b))
                })
                .unwrap();
            for hint in [cold.active, wrong, cold.active | 1 << nearest] {
                let warm = constrained_ctrl(&inputs, &rows_of(model, &config), &dw, hint);
                warm_hits += usize::from(hint == cold.active);
                sole_hits += usize::from(hint == cold.active && hint & (0b11 << 29) != 0);
                for k in 0..DOF {
                    assert!(
                        (warm.dw[k] - cold.dw[k]).abs() < 1e-9 * scale,
                        "hint {hint:#b}: {:?} vs {:?}",
                        warm.dw,
                        cold.dw
                    );
                }
            }
        }
        assert!(warm_hits > 300, "{warm_hits} warm starts");
        assert!(sole_hits > 300, "{sole_hits} warm starts on a sole row");
    }
}

/// Regression: a swing foot at rest on the floor (sole height and rate 0, a requested sole
/// acceleration of rounding size) is no violation — the quick check's negative slack is
/// confirmed on its row at the solver's tolerance — so the block runs no QP. Before, 870 of
/// the default walk's ticks ran one for nothing, most of them standing.
#[test]
fn a_swing_foot_at_rest_on_the_floor_is_no_violation() {
    let config = ConstraintConfig::default();
    let model: &dyn BipedModel = &controller::models::paper::Paper;
    let mut rng = Rng(17);
    let mut flagged = 0;
    for _ in 0..200 {
        let x = rng.uniform(-0.05, 0.05);
        let Some(q) = controller::standing_pose(model, [x, 0.88], 0.05, 0.0) else {
            continue;
        };
        let case = Case::new(model, q, [0.0; DOF]);
        // the accelerations that hold the robot still, to rounding: a tiny random ω̇
        let dw = rng.six(-1e-13, 1e-13);
        let (quick, _) = slacks(&case.inputs(model), &rows_of(model, &config), &dw);
        flagged += usize::from(quick[29] < 0.0 || quick[30] < 0.0);
        let out = constrained_ctrl(&case.inputs(model), &rows_of(model, &config), &dw, 0);
        assert_eq!(out.violated & (0b11 << 29), 0, "{:?}", &quick[29..]);
    }
    assert!(
        flagged > 20,
        "only {flagged} states with a negative sole slack"
    );
}

/// Regression for the floor-clearance rows' sin θ6, cos θ6 taken from the tick's `Trig` and
/// their ÿ_a, θ̈6 taken from eq. (5)'s task accelerations (the block computes neither): the
/// controller's tick and the block fed with the standard library's sine and cosine of the
/// task's foot angle and no accelerations (J ω̇ + J̇ω) agree, on random states where the sole
/// rows are violated; and where the acceleration solve was exact, eq. (5)'s accelerations are
/// those of the requested ω̇ (J ω̇ + J̇ω, here summed afresh). Handing the block another angle's
/// (`trig.sin[4]`) or another task coordinate's acceleration (p̈*₃ for p̈*₄) fails it.
#[test]
fn the_tick_hands_the_block_the_swing_foot_angle() {
    use controller::{Controller, ControllerConfig, TaskParameters};
    let config = ControllerConfig {
        projection: Projection::Constrained,
        ..ControllerConfig::default()
    };
    let task = TaskParameters {
        step_size: 0.4,
        speed: 0.4,
        pelvis_height: 0.9,
        swing_height: 0.0,
    };
    let mut rng = Rng(19);
    for model in models() {
        let p = model.parameters();
        let set = rows_of(model, &config.constraints);
        let (mut sole_rows, mut exact) = (0, 0);
        for _ in 0..500 {
            let (mut case, _) = Case::standing_like(model, &mut rng);
            case.footprint = [
                p.footprint_min + config.zmp_margin,
                p.footprint_max - config.zmp_margin,
            ];
            let controller = Controller::new(model, config, task, 0.0);
            let tick = controller.tick(0.0, &case.q, &case.w);
            let oracle = constrained_ctrl(&case.inputs(model), &set, &tick.requested, 0);
            sole_rows += usize::from(oracle.violated & (0b11 << 29) != 0);
            if !tick.ik_damped {
                exact += 1;
                for i in 0..DOF {
                    let row = &case.terms.jacobian[i];
                    let of_request: f64 = (0..DOF).map(|k| row[k] * tick.requested[k]).sum();
                    let p_dd = of_request + case.terms.task_bias[i];
                    let scale = 1.0
                        + (0..DOF)
                            .map(|k| (row[k] * tick.requested[k]).abs())
                            .sum::<f64>();
                    assert!(
                        (tick.task_acceleration[i] - p_dd).abs() < 1e-12 * scale,
                        "coordinate {i}: eq. (5) {} vs J ω̇ + J̇ω {p_dd}",
                        tick.task_acceleration[i]
                    );
                }
            }
            assert_eq!(tick.constraints.violated, oracle.violated);
            let scale = 1.0 + oracle.dw.iter().map(|v| v.abs()).fold(0.0, f64::max);
            for k in 0..DOF {
                assert!(
                    (tick.constraints.dw[k] - oracle.dw[k]).abs() < 1e-9 * scale,
                    "{:?} vs {:?}",
                    tick.constraints.dw,
                    oracle.dw
                );
            }
        }
        assert!(
            sole_rows > 50,
            "the sole rows violated in {sole_rows} states"
        );
        assert!(
            exact > 250,
            "the acceleration solve exact in {exact} states"
        );
    }
}
