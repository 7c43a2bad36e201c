//! The dense QP solver (`controller::solve_qp`) against an independent solver (Clarabel, an
//! interior-point method) and against the optimality conditions themselves, on random feasible
//! problems and on degenerate ones.

// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use controller::{
    DOF, Inequalities, MAX_ROWS, QpError, QpSolution, Weight, solve_on_active_set, solve_qp,
};

/// splitmix64: a seeded, dependency-free generator for the random problems.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn vector(&mut self, scale: f64) -> [f64; DOF] {
        core::array::from_fn(|_| scale * self.unit())
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A problem: W, the target x_d and the rows c_i·x ≥ d_i (as given, not normalised).
struct Problem {
    w: [[f64; DOF]; DOF],
    target: [f64; DOF],
    rows: Vec<([f64; DOF], f64)>,
    /// A point at which every row holds with a slack.
    inside: [f64; DOF],
}

impl Problem {
    /// A random problem with a strictly feasible point, W = AᵀA + 0.1 I with A random.
    fn random(rng: &mut Rng) -> Problem {
        let a: [[f64; DOF]; DOF] = core::array::from_fn(|_| rng.vector(1.0));
        let mut w = [[0.0; DOF]; DOF];
        for i in 0..DOF {
            for k in 0..DOF {
                w[i][k] = (0..DOF).map(|p| a[p][i] * a[p][k]).sum::<f64>();
            }
            w[i][i] += 0.1;
        }
        let inside = rng.vector(10.0);
        let m = 1 + rng.below(30);
        let rows = (0..m)
            .map(|_| {
                let c = rng.vector(100.0);
                let d = dot(&c, &inside) - 50.0 * (1.0 + rng.unit());
                (c, d)
            })
            .collect();
        Problem {
            w,
            target: rng.vector(100.0),
            rows,
            inside,
        }
    }

    fn inequalities(&self) -> Inequalities {
        let mut rows = Inequalities::new();
        for (c, d) in &self.rows {
            rows.push(c, *d).expect("within MAX_ROWS");
        }
        rows
    }

    fn solve(&self, hint: u32) -> Result<QpSolution, QpError> {
        let weight = Weight::new(&self.w).expect("positive definite");
        solve_qp(&weight, &self.target, &self.inequalities(), hint)
    }

    /// Clarabel's answer: min ½ xᵀ W x − (W x_d)ᵀ x subject to −C x + s = −d, s ≥ 0.
    fn clarabel(&self) -> (SolverStatus, [f64; DOF]) {
        let (status, x, _) = self.clarabel_with_active();
        (status, x)
    }

    /// Clarabel's answer polished as OSQP polishes: the rows whose multiplier exceeds their
    /// slack taken as the active set, the equality-constrained QP on them solved exactly (KKT
    /// system by Gaussian elimination), kept only when it is primal and dual feasible — then it
    /// is the unique optimum, whichever path found it. `None` when the guess fails.
    fn polished_clarabel(&self) -> Option<[f64; DOF]> {
        let (status, _, active) = self.clarabel_with_active();
        if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            return None;
        }
        let m = active.len();
        let size = DOF + m;
        // [W  −C_Aᵀ; C_A  0] [x; λ] = [W x_d; d_A]
        let mut k = vec![vec![0.0; size + 1]; size];
        for i in 0..DOF {
            k[i][..DOF].copy_from_slice(&self.w[i]);
            k[i][size] = dot(&self.w[i], &self.target);
        }
        for (a, &r) in active.iter().enumerate() {
            let (c, d) = self.rows[r];
            for i in 0..DOF {
                k[i][DOF + a] = -c[i];
                k[DOF + a][i] = c[i];
            }
            k[DOF + a][size] = d;
        }
        let solution = gauss(k)?;
        let x: [f64; DOF] = core::array::from_fn(|i| solution[i]);
        let scale = 1.0 + norm(&x) + norm(&self.target);
        let feasible = self
            .rows
            .iter()
            .all(|(c, d)| dot(c, &x) - d >= -1e-10 * scale * norm(c));
        let dual_feasible = solution[DOF..].iter().all(|l| *l >= -1e-10 * scale);
        (feasible && dual_feasible).then_some(x)
    }

    fn clarabel_with_active(&self) -> (SolverStatus, [f64; DOF], Vec<usize>) {
        let upper: Vec<[f64; DOF]> = (0..DOF)
            .map(|i| core::array::from_fn(|k| if k >= i { self.w[i][k] } else { 0.0 }))
            .collect();
        let p = CscMatrix::from(&upper);
        let q: Vec<f64> = (0..DOF).map(|i| -dot(&self.w[i], &self.target)).collect();
        let neg: Vec<[f64; DOF]> = self.rows.iter().map(|(c, _)| c.map(|v| -v)).collect();
        let a = CscMatrix::from(&neg);
        let b: Vec<f64> = self.rows.iter().map(|(_, d)| -d).collect();
        let cones = [NonnegativeConeT(self.rows.len())];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .tol_gap_abs(1e-11)
            .tol_gap_rel(1e-11)
            .tol_feas(1e-11)
            .tol_ktratio(1e-9)
            .build()
            .unwrap();
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).unwrap();
        solver.solve();
        let x = core::array::from_fn(|i| solver.solution.x[i]);
        let sol = &solver.solution;
        let active = (0..self.rows.len())
            .filter(|&i| sol.z[i] > sol.s[i])
            .collect();
        (sol.status, x, active)
    }

    /// The largest violation of the optimality (KKT) conditions by `s`, each scaled to the
    /// problem: primal feasibility, stationarity W (x − x_d) = Σ λ_i c_i/‖c_i‖ with λ ≥ 0, and
    /// complementarity (the active rows hold with equality).
    fn kkt_error(&self, s: &QpSolution) -> f64 {
        let scale = 1.0 + norm(&self.target) + norm(&s.x);
        let mut worst = 0.0f64;
        for (c, d) in &self.rows {
            worst = worst.max((d - dot(c, &s.x)) / norm(c) / scale);
        }
        let mut residual: [f64; DOF] =
            core::array::from_fn(|i| dot(&self.w[i], &s.x) - dot(&self.w[i], &self.target));
        for k in 0..s.active_len {
            let (c, d) = self.rows[s.rows[k] as usize];
            let lambda = s.multipliers[k];
            worst = worst.max(-lambda / scale);
            worst = worst.max((dot(&c, &s.x) - d).abs() / norm(&c) / scale);
            for i in 0..DOF {
                residual[i] -= lambda * c[i] / norm(&c);
            }
        }
        let w_scale = (0..DOF).map(|i| norm(&self.w[i])).fold(0.0, f64::max);
        worst.max(norm(&residual) / (w_scale * scale))
    }
}

/// Solves the square system of the augmented matrix `k` (last column: right-hand side) by
/// Gaussian elimination with partial pivoting; `None` when it is singular to 1e-12.
fn gauss(mut k: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let n = k.len();
    let scale = k.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for c in 0..n {
        let p = (c..n).max_by(|&a, &b| k[a][c].abs().total_cmp(&k[b][c].abs()))?;
        if k[p][c].abs() <= 1e-12 * scale {
            return None;
        }
        k.swap(c, p);
        for r in c + 1..n {
            let f = k[r][c] / k[c][c];
            for j in c..=n {
                k[r][j] -= f * k[c][j];
            }
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|j| k[r][j] * x[j]).sum();
        x[r] = (k[r][n] - s) / k[r][r];
    }
    Some(x)
}

fn dot(a: &[f64; DOF], b: &[f64; DOF]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64; DOF]) -> f64 {
    dot(a, a).sqrt()
}

fn max_difference(a: &[f64; DOF], b: &[f64; DOF]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// 10 000 random feasible problems (1–30 rows, W = AᵀA + 0.1 I): our solution satisfies the
/// optimality conditions to rounding and equals Clarabel's polished answer to 1e-9.
#[test]
fn random_feasible_problems_agree_with_clarabel_and_satisfy_kkt() {
    let mut rng = Rng(2026);
    let (mut worst_kkt, mut worst_clarabel, mut active_total) = (0.0f64, 0.0f64, 0);
    let mut compared = 0;
    for n in 0..10_000 {
        let problem = Problem::random(&mut rng);
        let ours = problem
            .solve(0)
            .unwrap_or_else(|e| panic!("problem {n}: {e:?}"));
        worst_kkt = worst_kkt.max(problem.kkt_error(&ours));
        active_total += ours.active_len;
        let Some(theirs) = problem.polished_clarabel() else {
            continue;
        };
        compared += 1;
        let difference = max_difference(&ours.x, &theirs) / (1.0 + norm(&ours.x));
        worst_clarabel = worst_clarabel.max(difference);
    }
    eprintln!(
        "worst KKT error {worst_kkt:e}, worst difference from Clarabel {worst_clarabel:e} \
         ({compared} of 10000 compared), {active_total} active rows"
    );
    assert!(
        worst_kkt < 1e-12,
        "KKT conditions violated by {worst_kkt:e}"
    );
    assert!(
        worst_clarabel < 1e-9,
        "differs from Clarabel by {worst_clarabel:e}"
    );
    assert!(
        compared >= 9_900,
        "only {compared} polished Clarabel answers"
    );
    // the sample exercises the active-set machinery, not only unconstrained minima
    assert!(active_total > 20_000, "{active_total} active rows in all");
}

#[test]
fn the_previous_active_set_as_hint_changes_the_path_not_the_answer() {
    let mut rng = Rng(7);
    for _ in 0..2_000 {
        let problem = Problem::random(&mut rng);
        let cold = problem.solve(0).unwrap();
        let warm = problem.solve(cold.active).unwrap();
        assert!(max_difference(&cold.x, &warm.x) < 1e-9 * (1.0 + norm(&cold.x)));
        assert_eq!(cold.active, warm.active);
        let noise = (rng.next() as u32) & ((1u32 << problem.rows.len()) - 1);
        let misled = problem.solve(noise).unwrap();
        assert!(max_difference(&cold.x, &misled.x) < 1e-9 * (1.0 + norm(&cold.x)));
    }
}

/// The warm start's equality solve: on the solver's active set it gives the solver's answer
/// with multipliers ≥ 0; on that set plus a row inactive at the optimum it is never accepted
/// (a multiplier < 0, or a row violated at its point) — the acceptance rule of the warm start.
#[test]
fn the_equality_solve_on_the_active_set_is_the_answer_and_only_there() {
    let mut rng = Rng(11);
    let (mut on_set, mut refused) = (0, 0);
    for _ in 0..3_000 {
        let problem = Problem::random(&mut rng);
        let weight = Weight::new(&problem.w).unwrap();
        let cold = problem.solve(0).unwrap();
        let active: Vec<usize> = cold.rows[..cold.active_len]
            .iter()
            .map(|&r| r as usize)
            .collect();
        let pick = |rows: &[usize]| -> (Vec<[f64; DOF]>, Vec<f64>) {
            rows.iter().map(|&r| problem.rows[r]).unzip()
        };
        let (normals, bounds) = pick(&active);
        let (x, dual) = solve_on_active_set(&weight, &problem.target, &normals, &bounds).unwrap();
        assert!(dual, "multipliers < 0 on the optimal active set");
        assert!(max_difference(&x, &cold.x) < 1e-9 * (1.0 + norm(&cold.x)));
        on_set += 1;
        let Some(extra) = (0..problem.rows.len()).find(|&r| {
            let (c, d) = problem.rows[r];
            dot(&c, &cold.x) - d > 1e-6 * norm(&c) * (1.0 + norm(&cold.x))
        }) else {
            continue;
        };
        if active.len() == DOF {
            continue;
        }
        let mut more = active.clone();
        more.push(extra);
        let (normals, bounds) = pick(&more);
        if let Some((x, dual)) = solve_on_active_set(&weight, &problem.target, &normals, &bounds) {
            let holds = problem
                .rows
                .iter()
                .all(|(c, d)| dot(c, &x) - d >= -1e-9 * norm(c) * (1.0 + norm(&x)));
            assert!(!(dual && holds), "a non-optimal active set accepted");
        }
        refused += 1;
    }
    assert!(
        on_set > 2_000 && refused > 1_000,
        "{on_set} on the set, {refused} refused"
    );
}

/// A weight given by a factor M of its inverse (W = (M Mᵀ)⁻¹, the constraint block's
/// J⁻¹ D^(−1/2)) gives the answer of the same W given densely.
#[test]
fn a_weight_from_a_factor_of_its_inverse_is_the_same_weight() {
    let mut rng = Rng(19);
    for _ in 0..2_000 {
        let problem = Problem::random(&mut rng);
        let m: [[f64; DOF]; DOF] = core::array::from_fn(|i| {
            let mut row = rng.vector(1.0);
            row[i] += 3.0; // diagonally dominant: invertible
            row
        });
        // W = (M Mᵀ)⁻¹ by Gauss–Jordan on M Mᵀ
        let mmt: [[f64; DOF]; DOF] =
            core::array::from_fn(|i| core::array::from_fn(|k| dot(&m[i], &m[k])));
        let mut w = [[0.0; DOF]; DOF];
        for c in 0..DOF {
            let mut system: Vec<Vec<f64>> = (0..DOF)
                .map(|i| {
                    let mut r = mmt[i].to_vec();
                    r.push(if i == c { 1.0 } else { 0.0 });
                    r
                })
                .collect();
            system.truncate(DOF);
            let x = gauss(system).unwrap();
            for i in 0..DOF {
                w[i][c] = x[i];
            }
        }
        let sym: [[f64; DOF]; DOF] =
            core::array::from_fn(|i| core::array::from_fn(|k| 0.5 * (w[i][k] + w[k][i])));
        let dense = solve_qp(
            &Weight::new(&sym).unwrap(),
            &problem.target,
            &problem.inequalities(),
            0,
        )
        .unwrap();
        let factored = solve_qp(
            &Weight::from_inverse_factor(m).unwrap(),
            &problem.target,
            &problem.inequalities(),
            0,
        )
        .unwrap();
        assert!(
            max_difference(&dense.x, &factored.x) < 1e-8 * (1.0 + norm(&dense.x)),
            "{:?} vs {:?}",
            dense.x,
            factored.x
        );
    }
    let mut bad = [[0.0; DOF]; DOF];
    bad[2][3] = f64::NAN;
    assert_eq!(Weight::from_inverse_factor(bad), None);
}

/// A QP with no violated row returns its target untouched, with no active row.
#[test]
fn a_target_inside_the_rows_is_the_answer() {
    let mut rows = Inequalities::new();
    rows.push(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0], -1.0).unwrap();
    let target = [0.5; DOF];
    let s = solve_qp(&Weight::IDENTITY, &target, &rows, 0).unwrap();
    assert_eq!((s.x, s.active, s.steps), (target, 0, 0));
}

/// Degenerate rows: duplicates, scaled copies, more rows through the optimum than unknowns,
/// an equality written as two inequalities (empty interior), and zero rows.
#[test]
fn degenerate_problems_agree_with_clarabel() {
    let mut rng = Rng(99);
    for n in 0..2_000 {
        let mut problem = Problem::random(&mut rng);
        let (c, d) = problem.rows[0];
        match n % 4 {
            // the same row twice and a scaled copy
            0 => {
                problem.rows.push((c, d));
                problem.rows.push((c.map(|v| 3.0 * v), 3.0 * d));
            }
            // an equality through a feasible point: c·x ≥ e and −c·x ≥ −e (no interior)
            1 => {
                let e = dot(&c, &problem.inside);
                problem.rows[0].1 = e;
                problem.rows.push((c.map(|v| -v), -e));
            }
            // eight rows through one point, the point outside the target's reach
            2 => {
                problem.rows.truncate(2);
                let point = problem.inside; // the two kept rows hold there
                let away: [f64; DOF] = core::array::from_fn(|i| problem.target[i] - point[i]);
                for _ in 0..8 {
                    // normals pointing against the target, so that they bind at `point`
                    let mut c = rng.vector(1.0);
                    let a = dot(&c, &away);
                    if a > 0.0 {
                        c = c.map(|v| -v);
                    }
                    problem.rows.push((c, dot(&c, &point)));
                }
            }
            // a zero row that holds
            _ => problem.rows.push(([0.0; DOF], -1.0)),
        }
        if problem.rows.len() > MAX_ROWS {
            continue;
        }
        let ours = problem
            .solve(0)
            .unwrap_or_else(|e| panic!("problem {n}: {e:?}"));
        assert!(problem.kkt_error(&ours) < 1e-12, "problem {n}");
        // degenerate active sets make the polished KKT system singular: compare where it is not
        if let Some(theirs) = problem.polished_clarabel() {
            let scale = 1.0 + norm(&ours.x);
            assert!(
                max_difference(&ours.x, &theirs) / scale < 1e-9,
                "problem {n} (case {}): {:?} vs {:?}",
                n % 4,
                ours.x,
                theirs
            );
        }
    }
}

#[test]
fn an_infeasible_problem_names_the_row_that_cannot_hold() {
    let mut rows = Inequalities::new();
    let e0 = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    rows.push(&e0, 1.0).unwrap(); // x0 ≥ 1
    rows.push(&e0.map(|v| -v), 0.0).unwrap(); // x0 ≤ 0
    let e = solve_qp(&Weight::IDENTITY, &[0.5; DOF], &rows, 0).unwrap_err();
    assert!(matches!(e, QpError::Infeasible { .. }), "{e:?}");
    // a zero row with a positive bound can never hold
    let mut zero = Inequalities::new();
    zero.push(&[0.0; DOF], 1.0).unwrap();
    assert_eq!(
        solve_qp(&Weight::IDENTITY, &[0.0; DOF], &zero, 0),
        Err(QpError::Infeasible { row: 0, active: 0 })
    );
}

#[test]
fn random_infeasible_problems_are_reported_as_clarabel_finds_them() {
    let mut rng = Rng(5);
    let mut infeasible = 0;
    for _ in 0..2_000 {
        // rows with no common point in general: bounds pushed outwards at random
        let mut problem = Problem::random(&mut rng);
        for (c, d) in problem.rows.iter_mut() {
            *d += 200.0 * rng.unit().abs() * norm(c);
        }
        let (status, _) = problem.clarabel();
        match problem.solve(0) {
            Ok(s) => {
                assert_ne!(status, SolverStatus::PrimalInfeasible);
                assert!(problem.kkt_error(&s) < 1e-10);
            }
            Err(QpError::Infeasible { .. }) => {
                infeasible += 1;
                assert!(
                    matches!(
                        status,
                        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
                    ),
                    "{status:?}"
                );
            }
            Err(e) => panic!("{e:?}"),
        }
    }
    assert!(infeasible > 100, "only {infeasible} infeasible problems");
}

#[test]
fn a_weight_that_is_not_positive_definite_is_refused() {
    let mut w = [[0.0; DOF]; DOF];
    for i in 0..DOF {
        w[i][i] = 1.0;
    }
    w[5][5] = 0.0;
    assert_eq!(Weight::new(&w), None);
    w[5][5] = f64::NAN;
    assert_eq!(Weight::new(&w), None);
}
