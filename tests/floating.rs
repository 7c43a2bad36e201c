#![allow(clippy::needless_range_loop)]
//! The floating-base equations (`floating_mass_matrix`, `floating_forces`) against this
//! test's own body-by-body kinematics (tests/common) and the conservation laws of a free body
//! system, and against the fixed-stance equations they contain.

mod common;

use common::{Rng, all_models, floating_bodies, velocities};
use controller::{BipedModel, DOF, FLOATING_DOF, ModelParameters, Trig, relative, sin_cos_n};

const N: usize = FLOATING_DOF;

/// The generated M and f at state (x, u).
fn equations(model: &dyn BipedModel, x: &[f64; N], u: &[f64; N]) -> ([[f64; N]; N], [f64; N]) {
    let theta: [f64; DOF] = core::array::from_fn(|k| x[3 + k]);
    let (sin, cos) = sin_cos_n(&theta);
    let trig = Trig {
        sin,
        cos,
        angle: theta,
    };
    let foot = [x[2].sin(), x[2].cos()];
    let rates: [f64; 7] = core::array::from_fn(|k| u[2 + k]);
    (
        model.floating_mass_matrix(&trig, &foot),
        model.floating_forces(&trig, &foot, &rates),
    )
}

fn random_state(rng: &mut Rng) -> ([f64; N], [f64; N]) {
    let mut x = [0.0; N];
    let mut u = [0.0; N];
    for i in 0..N {
        x[i] = rng.uniform(-0.8, 0.8);
        u[i] = rng.uniform(-2.0, 2.0);
    }
    (x, u)
}

/// ½ uᵀ M u is the kinetic energy Σ ½ m |v|² + ½ I θ̇² of the bodies, for random states and
/// speeds (a quadratic form equal for all u is the same symmetric M).
#[test]
fn the_floating_mass_matrix_is_the_bodies_kinetic_energy() {
    let mut rng = Rng(0x5eed_f10a);
    for model in all_models() {
        let p = model.parameters();
        for _ in 0..300 {
            let (x, u) = random_state(&mut rng);
            let (m, _) = equations(model, &x, &u);
            let quad: f64 = (0..N)
                .map(|i| (0..N).map(|k| 0.5 * u[i] * m[i][k] * u[k]).sum::<f64>())
                .sum();
            let kinetic: f64 = floating_bodies(p, &x)
                .iter()
                .zip(velocities(p, &x, &u))
                .map(|(b, (v, r))| 0.5 * b.0 * (v[0] * v[0] + v[1] * v[1]) + 0.5 * b.1 * r * r)
                .sum();
            assert!(
                (quad - kinetic).abs() < 1e-7 * (1.0 + kinetic),
                "{}: ½uᵀMu = {quad}, bodies {kinetic}",
                p.name
            );
            for i in 0..N {
                for k in 0..N {
                    assert_eq!(m[i][k], m[k][i]);
                }
            }
        }
    }
}

/// With the stance foot held (x_O, y_O, θ0 and their rates zero), the floating equations'
/// rows and columns θ1..θ6 are the fixed-stance equations in the absolute rates.
#[test]
fn holding_the_stance_foot_gives_the_fixed_stance_equations() {
    let mut rng = Rng(17);
    for model in all_models() {
        for _ in 0..300 {
            let (mut x, mut u) = random_state(&mut rng);
            (x[0], x[1], x[2], u[0], u[1], u[2]) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            let (m, f) = equations(model, &x, &u);
            let theta: [f64; DOF] = core::array::from_fn(|k| x[3 + k]);
            let rates: [f64; DOF] = core::array::from_fn(|k| u[3 + k]);
            let trig = Trig::new(&relative(&theta));
            let w = relative(&rates);
            let (mt, ft) = (
                model.absolute_mass_matrix(&trig),
                model.absolute_forces(&trig, &w),
            );
            for i in 0..DOF {
                assert!(
                    (f[3 + i] - ft[i]).abs() < 1e-9 * (1.0 + ft[i].abs()),
                    "f_{i}"
                );
                for k in 0..DOF {
                    assert!((m[3 + i][3 + k] - mt[i][k]).abs() < 1e-12 * (1.0 + mt[i][k].abs()));
                }
            }
        }
    }
}

/// Gaussian elimination with partial pivoting: M a = b.
fn solve(m: &[[f64; N]; N], b: &[f64; N]) -> [f64; N] {
    let mut a = *m;
    let mut x = *b;
    for c in 0..N {
        let p = (c..N)
            .max_by(|&i, &k| a[i][c].abs().total_cmp(&a[k][c].abs()))
            .unwrap();
        a.swap(c, p);
        x.swap(c, p);
        for r in c + 1..N {
            let f = a[r][c] / a[c][c];
            for k in c..N {
                a[r][k] -= f * a[c][k];
            }
            x[r] -= f * x[c];
        }
    }
    for r in (0..N).rev() {
        let s: f64 = (r + 1..N).map(|k| a[r][k] * x[k]).sum();
        x[r] = (x[r] - s) / a[r][r];
    }
    x
}

/// Energy, linear momentum and angular momentum about the centre of mass of the bodies,
/// computed body by body from this test's geometry.
fn invariants(p: &ModelParameters, x: &[f64; N], u: &[f64; N]) -> (f64, [f64; 2], f64) {
    let b = floating_bodies(p, x);
    let v = velocities(p, x, u);
    let mass: f64 = b.iter().map(|b| b.0).sum();
    let cm = [0, 1].map(|k| b.iter().map(|b| b.0 * b.2[k]).sum::<f64>() / mass);
    let momentum = [0, 1].map(|k| b.iter().zip(&v).map(|(b, v)| b.0 * v.0[k]).sum::<f64>());
    let vcm = momentum.map(|m| m / mass);
    let mut energy = 0.0;
    let mut angular = 0.0;
    for (b, (vb, r)) in b.iter().zip(&v) {
        energy += 0.5 * b.0 * (vb[0] * vb[0] + vb[1] * vb[1]) + 0.5 * b.1 * r * r;
        energy += b.0 * p.gravity * b.2[1];
        let (rx, ry) = (b.2[0] - cm[0], b.2[1] - cm[1]);
        let (ux, uy) = (vb[0] - vcm[0], vb[1] - vcm[1]);
        angular += b.0 * (rx * uy - ry * ux) + b.1 * r;
    }
    (energy, momentum, angular)
}

/// The free biped (no torques, no floor) under gravity, integrated with M u̇ = f by classical
/// Runge–Kutta for 0.5 s: its energy, horizontal momentum and angular momentum about the
/// centre of mass stay constant, its vertical momentum falls at m g — measured body by body.
/// A wrong velocity-product or gravity term in f breaks at least one of them.
#[test]
fn the_free_floating_biped_conserves_energy_and_momentum() {
    let mut rng = Rng(99);
    for model in all_models() {
        let p = model.parameters();
        for _ in 0..3 {
            let (mut x, mut u) = random_state(&mut rng);
            let (e0, p0, l0) = invariants(p, &x, &u);
            let accel = |x: &[f64; N], u: &[f64; N]| {
                let (m, f) = equations(model, x, u);
                solve(&m, &f)
            };
            let h = 2e-4;
            let steps = 2500;
            for _ in 0..steps {
                let k1 = (u, accel(&x, &u));
                let at = |k: &([f64; N], [f64; N]), s: f64| {
                    (
                        core::array::from_fn::<f64, N, _>(|i| x[i] + s * k.0[i]),
                        core::array::from_fn::<f64, N, _>(|i| u[i] + s * k.1[i]),
                    )
                };
                let (x2, u2) = at(&k1, 0.5 * h);
                let k2 = (u2, accel(&x2, &u2));
                let (x3, u3) = at(&k2, 0.5 * h);
                let k3 = (u3, accel(&x3, &u3));
                let (x4, u4) = at(&k3, h);
                let k4 = (u4, accel(&x4, &u4));
                for i in 0..N {
                    x[i] += h / 6.0 * (k1.0[i] + 2.0 * k2.0[i] + 2.0 * k3.0[i] + k4.0[i]);
                    u[i] += h / 6.0 * (k1.1[i] + 2.0 * k2.1[i] + 2.0 * k3.1[i] + k4.1[i]);
                }
            }
            let t = h * steps as f64;
            let (e1, p1, l1) = invariants(p, &x, &u);
            let weight = p.total_mass * p.gravity;
            let scale = 1.0 + e0.abs();
            assert!(
                (e1 - e0).abs() < 1e-6 * scale,
                "{}: energy {e0} → {e1}",
                p.name
            );
            assert!(
                (p1[0] - p0[0]).abs() < 1e-6 * scale,
                "momentum x {} → {}",
                p0[0],
                p1[0]
            );
            let fallen = p0[1] - weight * t;
            assert!(
                (p1[1] - fallen).abs() < 1e-6 * scale,
                "momentum y {fallen} vs {}",
                p1[1]
            );
            assert!(
                (l1 - l0).abs() < 1e-6 * scale,
                "angular momentum {l0} → {l1}"
            );
        }
    }
}
