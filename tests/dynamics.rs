#![allow(clippy::needless_range_loop)]
//! The generated dynamics against independent computations: a plain numeric forward kinematics
//! (tests/common), finite differences, the Lagrangian and energy conservation.

mod common;

use common::{Rng, all_models, bodies, kinetic, potential, task};
use controller::{DOF, Trig};
use simulation::{JointState, rkn_step};

fn random_state(rng: &mut Rng) -> ([f64; DOF], [f64; DOF]) {
    (rng.six(-1.2, 1.2), rng.six(-2.0, 2.0))
}

/// M is positive definite. (Its symmetry is structural: the emitter writes each entry of the
/// upper triangle once and uses it on both sides, so comparing M[i][j] with M[j][i] could not
/// fail; `mass_matrix_is_the_hessian_of_kinetic_energy` compares every entry with an
/// independent symmetric matrix instead.)
#[test]
fn mass_matrix_is_positive_definite() {
    let mut rng = Rng(7);
    for model in all_models() {
        for _ in 0..200 {
            let (q, _) = random_state(&mut rng);
            let m = model.mass_matrix(&Trig::new(&q));
            let mm = nalgebra::SMatrix::<f64, 6, 6>::from_fn(|i, j| m[i][j]);
            let eig = mm.symmetric_eigenvalues();
            assert!(
                eig.min() > 0.0,
                "{}: eigenvalues {eig}",
                model.parameters().name
            );
        }
    }
}

/// The equations in absolute angular rates (the plant's) are the joint equations in other
/// speeds: with θ = T q (T_kj = [j ≤ k]), Tᵀ M_θ T = M and Tᵀ f_θ = f, where M and f are
/// checked against the independent oracles below.
#[test]
fn absolute_rate_equations_transform_to_the_joint_equations() {
    let mut rng = Rng(11);
    for model in all_models() {
        for _ in 0..200 {
            let (q, w) = random_state(&mut rng);
            let trig = Trig::new(&q);
            let (ma, fa) = (
                model.absolute_mass_matrix(&trig),
                model.absolute_forces(&trig, &w),
            );
            let (m, f) = (model.mass_matrix(&trig), model.forces(&trig, &w));
            for i in 0..DOF {
                // (Tᵀ X T)_ij = Σ_{k ≥ i, l ≥ j} X_kl; (Tᵀ x)_i = Σ_{k ≥ i} x_k
                let fi: f64 = (i..DOF).map(|k| fa[k]).sum();
                assert!((fi - f[i]).abs() < 1e-9 * (1.0 + f[i].abs()), "f[{i}]");
                for j in 0..DOF {
                    let mij: f64 = (i..DOF)
                        .flat_map(|k| (j..DOF).map(move |l| (k, l)))
                        .map(|(k, l)| ma[k][l])
                        .sum();
                    assert!(
                        (mij - m[i][j]).abs() < 1e-12 * (1.0 + m[i][j].abs()),
                        "M[{i}][{j}]"
                    );
                }
            }
        }
    }
}

/// M is the Hessian of the kinetic energy in ω; the kinetic energy here is summed body by body
/// from finite-difference velocities of an independent forward kinematics.
#[test]
fn mass_matrix_is_the_hessian_of_kinetic_energy() {
    let mut rng = Rng(11);
    for model in all_models() {
        let p = model.parameters();
        for _ in 0..20 {
            let (q, _) = random_state(&mut rng);
            let m = model.mass_matrix(&Trig::new(&q));
            let unit = |i: usize| -> [f64; DOF] { std::array::from_fn(|k| (k == i) as u8 as f64) };
            for i in 0..DOF {
                for j in 0..DOF {
                    let both: [f64; DOF] = std::array::from_fn(|k| unit(i)[k] + unit(j)[k]);
                    let hij = if i == j {
                        2.0 * kinetic(p, &q, &unit(i))
                    } else {
                        kinetic(p, &q, &both) - kinetic(p, &q, &unit(i)) - kinetic(p, &q, &unit(j))
                    };
                    assert!(
                        (m[i][j] - hij).abs() < 1e-7 * (1.0 + m[i][i].abs()),
                        "{} M[{i}][{j}] = {} vs Hessian {hij}",
                        p.name,
                        m[i][j]
                    );
                }
            }
        }
    }
}

/// Kinetic energy ½ ωᵀ M ω and the generated energy against the body-by-body sum.
#[test]
fn kinetic_energy_matches_body_by_body_sum() {
    let mut rng = Rng(5);
    for model in all_models() {
        let p = model.parameters();
        for _ in 0..100 {
            let (q, w) = random_state(&mut rng);
            let trig = Trig::new(&q);
            let m = model.mass_matrix(&trig);
            let mut quad = 0.0;
            for i in 0..DOF {
                for j in 0..DOF {
                    quad += 0.5 * w[i] * m[i][j] * w[j];
                }
            }
            let reference = kinetic(p, &q, &w);
            let e = model.energy(&trig, &w);
            assert!(
                (quad - reference).abs() < 1e-6 * (1.0 + reference),
                "{quad} vs {reference}"
            );
            assert!((e.kinetic - quad).abs() < 1e-9 * (1.0 + quad));
            assert!((e.potential - potential(p, &q)).abs() < 1e-9 * (1.0 + e.potential.abs()));
            // V = g m y_cm (the simulation's records use it)
            let y_cm = model.centre_of_mass(&trig, &w).position[1];
            let v = p.gravity * p.total_mass * y_cm;
            assert!((e.potential - v).abs() < 1e-9 * (1.0 + v.abs()));
        }
    }
}

/// f = ∂L/∂q - Ṁω (Lagrange): with L = T - V, M ω̇ + Ṁ ω - ∂T/∂q + ∂V/∂q = τ, so
/// f = ∂T/∂q - ∂V/∂q - Ṁ ω, each term by central differences of independent energies.
#[test]
fn forces_match_the_lagrangian_by_finite_differences() {
    let mut rng = Rng(3);
    for model in all_models() {
        let p = model.parameters();
        for _ in 0..20 {
            let (q, w) = random_state(&mut rng);
            let f = model.forces(&Trig::new(&q), &w);
            let h = 1e-5;
            let shifted = |i: usize, d: f64| -> [f64; DOF] {
                std::array::from_fn(|k| q[k] + if k == i { d } else { 0.0 })
            };
            // Ṁ ω from the generated M along q + t ω (M itself is checked independently above)
            let qp: [f64; DOF] = std::array::from_fn(|k| q[k] + h * w[k]);
            let qm: [f64; DOF] = std::array::from_fn(|k| q[k] - h * w[k]);
            let (mp, mm) = (
                model.mass_matrix(&Trig::new(&qp)),
                model.mass_matrix(&Trig::new(&qm)),
            );
            for i in 0..DOF {
                let dt_dq = (kinetic_exact(model, &shifted(i, h), &w)
                    - kinetic_exact(model, &shifted(i, -h), &w))
                    / (2.0 * h);
                let dv_dq =
                    (potential(p, &shifted(i, h)) - potential(p, &shifted(i, -h))) / (2.0 * h);
                let mdot_w: f64 = (0..DOF)
                    .map(|k| (mp[i][k] - mm[i][k]) / (2.0 * h) * w[k])
                    .sum();
                let reference = dt_dq - dv_dq - mdot_w;
                assert!(
                    (f[i] - reference).abs() < 1e-5 * (1.0 + reference.abs()),
                    "{} f[{i}] = {} vs Lagrangian {reference}",
                    p.name,
                    f[i]
                );
            }
        }
    }
}

fn kinetic_exact(model: &dyn controller::BipedModel, q: &[f64; DOF], w: &[f64; DOF]) -> f64 {
    let m = model.mass_matrix(&Trig::new(q));
    (0..DOF)
        .map(|i| (0..DOF).map(|j| 0.5 * w[i] * m[i][j] * w[j]).sum::<f64>())
        .sum()
}

#[test]
fn jacobian_and_bias_match_finite_differences() {
    let mut rng = Rng(13);
    for model in all_models() {
        let p = model.parameters();
        for _ in 0..50 {
            let (q, w) = random_state(&mut rng);
            let trig = Trig::new(&q);
            let pos = model.task_coordinates(&trig);
            let reference = task(p, &q);
            for i in 0..DOF {
                assert!((pos[i] - reference[i]).abs() < 1e-12);
            }
            let j = model.task_jacobian(&trig);
            let h = 1e-6;
            for c in 0..DOF {
                let qp: [f64; DOF] = std::array::from_fn(|k| q[k] + if k == c { h } else { 0.0 });
                let qm: [f64; DOF] = std::array::from_fn(|k| q[k] - if k == c { h } else { 0.0 });
                let (a, b) = (task(p, &qp), task(p, &qm));
                for r in 0..DOF {
                    let fd = (a[r] - b[r]) / (2.0 * h);
                    assert!(
                        (j[r][c] - fd).abs() < 1e-8,
                        "J[{r}][{c}] = {} vs {fd}",
                        j[r][c]
                    );
                }
            }
            // J̇ω = d²p/dt² along q(t) = q + t ω (ω̇ = 0)
            let bias = model.task_bias(&trig, &w);
            let hh = 1e-4;
            let at = |t: f64| task(p, &std::array::from_fn(|k| q[k] + t * w[k]));
            let (a, b, c) = (at(hh), at(0.0), at(-hh));
            for r in 0..DOF {
                let fd = (a[r] - 2.0 * b[r] + c[r]) / (hh * hh);
                assert!(
                    (bias[r] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                    "J̇ω[{r}] = {} vs {fd}",
                    bias[r]
                );
            }
        }
    }
}

/// With T = 0 the chain is conservative: total energy is constant over 2 s of the plant's integrator (h = 0.1 ms).
#[test]
fn energy_is_conserved_without_torques() {
    for model in all_models() {
        let mut s = JointState {
            q: [0.1, 0.3, -0.4, 0.5, -0.6, 0.2],
            w: [0.5, -0.3, 0.2, 0.0, 0.4, -0.1],
        };
        let energy = |s: &JointState| {
            let e = model.energy(&Trig::new(&s.q), &s.w);
            e.kinetic + e.potential
        };
        let e0 = energy(&s);
        let mut worst: f64 = 0.0;
        for _ in 0..20_000 {
            s = rkn_step(model, &s, &[0.0; DOF], 1e-4).expect("finite").0;
            worst = worst.max((energy(&s) - e0).abs());
        }
        assert!(
            worst < 1e-6 * e0.abs().max(1.0),
            "{}: energy drift {worst} J of {e0} J",
            model.parameters().name
        );
    }
}

/// The plant's integrator is of order four on the biped itself (velocity-dependent, strongly
/// coupled): halving h divides the error after 0.3 s by about 16. The reference is the same
/// method at h = 1/64 ms, so this checks the order, not the method against itself at one h.
#[test]
fn plant_integrator_is_fourth_order() {
    for model in all_models() {
        let s0 = JointState {
            q: [0.1, 0.3, -0.4, 0.5, -0.6, 0.2],
            w: [0.8, -0.5, 0.4, -0.3, 0.6, -0.2],
        };
        let torques = [3.0, -2.0, 5.0, 1.0, -1.0, 0.5];
        let run = |h: f64| {
            let mut s = s0;
            for _ in 0..(0.3 / h).round() as usize {
                s = rkn_step(model, &s, &torques, h).expect("finite").0;
            }
            s
        };
        let reference = run(1e-3 / 64.0);
        let error = |h: f64| {
            let s = run(h);
            (0..DOF)
                .map(|i| {
                    (s.q[i] - reference.q[i])
                        .abs()
                        .max((s.w[i] - reference.w[i]).abs())
                })
                .fold(0.0, f64::max)
        };
        let e: Vec<f64> = [4e-3, 2e-3, 1e-3].iter().map(|&h| error(h)).collect();
        for k in 0..2 {
            let order = (e[k] / e[k + 1]).log2();
            assert!(
                (3.6..4.4).contains(&order),
                "{}: errors {e:?}, observed order {order}",
                model.parameters().name
            );
        }
    }
}

/// A standing, motionless biped (ω = 0, ω̇ = 0) has its ZMP under its centre of mass.
#[test]
fn zmp_of_a_motionless_biped_is_under_the_centre_of_mass() {
    let mut rng = Rng(17);
    for model in all_models() {
        for _ in 0..50 {
            let (q, _) = random_state(&mut rng);
            let trig = Trig::new(&q);
            let zmp = model
                .zmp_coefficients(&trig, &[0.0; DOF])
                .zmp_at(&[0.0; DOF])
                .unwrap();
            let p = model.parameters();
            let cm: f64 = bodies(p, &q).iter().map(|b| b.0 * b.2[0]).sum::<f64>() / p.total_mass;
            assert!((zmp - cm).abs() < 1e-12, "zmp {zmp} vs cm {cm}");
            let com = model.centre_of_mass(&trig, &[0.0; DOF]);
            assert!((com.position[0] - cm).abs() < 1e-12);
        }
    }
}

/// Joint positions of the chain at q, written plainly from the conventions: stance ankle O,
/// stance knee, hip, swing knee, swing ankle.
fn joints(p: &controller::ModelParameters, q: &[f64; DOF]) -> [[f64; 2]; 5] {
    let th = controller::absolute(q);
    let e = |a: f64| [-a.sin(), a.cos()];
    let add = |a: [f64; 2], b: [f64; 2], k: f64| [a[0] + k * b[0], a[1] + k * b[1]];
    let knee = add([0.0, 0.0], e(th[0]), p.shank.length);
    let hip = add(knee, e(th[1]), p.thigh.length);
    let knee2 = add(hip, e(th[3]), -p.thigh.length);
    let ankle2 = add(knee2, e(th[4]), -p.shank.length);
    [[0.0, 0.0], knee, hip, knee2, ankle2]
}

/// z-component of a × b.
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Newton–Euler body by body, from the free ends to the stance ankle, with each body's own
/// acceleration (finite differences of the independent kinematics of tests/common): the joint
/// torques T_1..T_6 and the ground reaction on the welded stance foot (M_O about O, F_x, F_y).
/// Independent of the generated code and of its derivation: no whole-system sum, no Kane.
fn newton_euler(
    p: &controller::ModelParameters,
    q: &[f64; DOF],
    w: &[f64; DOF],
    dw: &[f64; DOF],
) -> ([f64; DOF], f64, [f64; 2]) {
    let h = 1e-4;
    let at = |t: f64| std::array::from_fn(|k| q[k] + w[k] * t + 0.5 * dw[k] * t * t);
    let (qa, qb, qc): ([f64; DOF], [f64; DOF], [f64; DOF]) = (at(h), at(0.0), at(-h));
    let (a, b, c) = (bodies(p, &qa), bodies(p, &qb), bodies(p, &qc));
    let acc = |i: usize| -> [f64; 2] {
        std::array::from_fn(|k| (a[i].2[k] - 2.0 * b[i].2[k] + c[i].2[k]) / (h * h))
    };
    let alpha = |i: usize| -> f64 {
        match (a[i].3, b[i].3, c[i].3) {
            (Some(x), Some(y), Some(z)) => (x - 2.0 * y + z) / (h * h),
            _ => 0.0,
        }
    };
    let j = joints(p, &qb);
    let g = [0.0, -p.gravity];
    // body i (1..6 of tests/common: stance shank, stance thigh, trunk, swing thigh, swing
    // shank, swing foot): its proximal joint and its children (body, joint position)
    let proximal = [j[0], j[1], j[2], j[2], j[3], j[4]];
    let children: [&[usize]; DOF] = [&[2], &[3], &[4], &[5], &[6], &[]];
    // force and torque on body i from its parent, at its proximal joint
    let mut force = [[0.0; 2]; 7];
    let mut torque = [0.0; 7];
    for i in (1..=DOF).rev() {
        let (m, inertia, com) = (b[i].0, b[i].1, b[i].2);
        let ai = acc(i);
        let mut f = [m * (ai[0] - g[0]), m * (ai[1] - g[1])];
        let mut tau = inertia * alpha(i);
        for &k in children[i - 1] {
            let fk = force[k];
            f = [f[0] + fk[0], f[1] + fk[1]];
            let rk = proximal[k - 1];
            tau += torque[k] + cross([rk[0] - com[0], rk[1] - com[1]], fk);
        }
        let rp = proximal[i - 1];
        tau -= cross([rp[0] - com[0], rp[1] - com[1]], f);
        force[i] = f;
        torque[i] = tau;
    }
    // the stance foot at rest: ground + (−F_1, −T_1 from the shank) + weight = 0
    let (mf, cf) = (b[0].0, b[0].2);
    let ground = [force[1][0] - mf * g[0], force[1][1] - mf * g[1]];
    let moment = torque[1] - cross(cf, [mf * g[0], mf * g[1]]);
    (std::array::from_fn(|k| torque[k + 1]), moment, ground)
}

/// The generated ground-reaction coefficients and Kane's equations against a plain
/// Newton–Euler body by body ([`newton_euler`]): M_O, F_x, F_y, and the joint torques
/// T = M ω̇ − f; and the welded foot's moment balance the plant uses between ticks,
/// M_O = T_1 + m_f g x_f (`simulation::stance_moment`).
#[test]
fn ground_reaction_and_torques_match_newton_euler_body_by_body() {
    let mut rng = Rng(19);
    for model in all_models() {
        let p = model.parameters();
        for _ in 0..20 {
            let (q, w) = random_state(&mut rng);
            let dw = rng.six(-5.0, 5.0);
            let trig = Trig::new(&q);
            let z = model.zmp_coefficients(&trig, &w);
            let (torques, moment, ground) = newton_euler(p, &q, &w, &dw);
            let tol = |v: f64| 1e-4 * (1.0 + v.abs());
            let close = |a: f64, b: f64, what: &str| {
                assert!((a - b).abs() < tol(b), "{what}: {a} vs Newton–Euler {b}")
            };
            close(z.moment_at(&dw), moment, "M_O");
            close(z.vertical_at(&dw), ground[1], "F_y");
            close(z.horizontal_at(&dw), ground[0], "F_x");
            let t = controller::inverse_dynamics(
                &model.mass_matrix(&trig),
                &model.forces(&trig, &w),
                &dw,
            );
            for k in 0..DOF {
                close(t[k], torques[k], &format!("T{}", k + 1));
            }
            let balance = simulation::stance_moment(model, t[0]);
            assert!((balance - z.moment_at(&dw)).abs() < 1e-9 * (1.0 + balance.abs()));
            // and F_y in the absolute accelerations, as the plant's stages evaluate it
            let fy = model
                .absolute_vertical_reaction(&trig, &w)
                .at(&controller::absolute(&dw));
            assert!((fy - z.vertical_at(&dw)).abs() < 1e-9 * (1.0 + fy.abs()));
        }
    }
}

/// The integrator's stage trigonometry, advanced by angle addition, equals a fresh evaluation.
#[test]
fn advanced_trig_equals_a_fresh_evaluation() {
    let mut rng = Rng(41);
    for _ in 0..2000 {
        let q = rng.six(-3.0, 3.0);
        let small = rng.six(-0.02, 0.02); // absolute increments up to 0.12 < 1/8: polynomials
        let big = rng.six(-1.0, 1.0); // beyond 1/8: the fallback
        for dq in [small, big] {
            let a = Trig::new(&q).advanced(&q, &dq);
            let b = Trig::new(&std::array::from_fn(|i| q[i] + dq[i]));
            // the fresh evaluation rounds q + dq and its prefix sums θ_k at the scale of the
            // largest |θ_j|: both sides are exact to a few ulp of (1 + max |θ_j|)
            let scale = b.angle.iter().fold(1.0f64, |m, a| m.max(1.0 + a.abs()));
            for k in 0..DOF {
                let tol = 4.0 * f64::EPSILON * scale;
                assert!((a.sin[k] - b.sin[k]).abs() < tol, "{a:?} vs {b:?}");
                assert!((a.cos[k] - b.cos[k]).abs() < tol, "{a:?} vs {b:?}");
                assert!((a.angle[k] - b.angle[k]).abs() < tol);
            }
        }
    }
}
