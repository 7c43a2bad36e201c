#![allow(clippy::needless_range_loop)]
//! Unit checks of the blocks of Fig. 2 on the generated model.

mod common;

use common::{Rng, models};
use controller::inverse_dynamics;
use controller::{DOF, Trig};
use controller::{Projection, nonlinear_ctrl};
use controller::{TaskJacobianInverse, joint_accelerations};
use simulation::{JointState, forward_dynamics};

/// Each projection operator lands exactly on the ZMP-plane of the violated margin.
#[test]
fn each_projection_lands_on_the_zmp_plane() {
    let mut rng = Rng(23);
    for model in models() {
        let p = model.parameters();
        let mut hits = 0;
        for _ in 0..2000 {
            let q = rng.six(-0.5, 0.5);
            let w = rng.six(-1.0, 1.0);
            let dw = rng.six(-3.0, 3.0);
            let z = model.zmp_coefficients(&Trig::new(&q), &w);
            let jac = model.task_jacobian(&Trig::new(&q));
            for op in [
                Projection::Scale,
                Projection::Perpendicular,
                Projection::Single,
                Projection::SwingProtected,
            ] {
                let out = nonlinear_ctrl(&z, &dw, p.footprint_min, p.footprint_max, op, &jac);
                if out.active.is_none() || out.infeasible {
                    continue;
                }
                hits += 1;
                let target = if out.zmp_requested < p.footprint_min
                    || !(out.zmp_requested.is_finite()) && out.zmp < 0.0
                {
                    p.footprint_min
                } else if out.zmp_requested > p.footprint_max {
                    p.footprint_max
                } else {
                    out.zmp
                };
                let zmp = z.zmp_at(&out.dw).unwrap();
                assert!(
                    (zmp - target).abs() < 1e-9,
                    "{op:?}: zmp {zmp} vs margin {target}"
                );
                if op == Projection::Single {
                    assert!(dw.iter().zip(&out.dw).filter(|(a, b)| a != b).count() <= 1);
                }
                if op == Projection::SwingProtected {
                    // the swing-foot rows of J see no change of acceleration
                    for r in 3..DOF {
                        let d: f64 = (0..DOF).map(|c| jac[r][c] * (out.dw[c] - dw[c])).sum();
                        assert!(
                            d.abs() < 1e-9 * (1.0 + dw.iter().map(|v| v.abs()).sum::<f64>()),
                            "row {r}: {d}"
                        );
                    }
                }
                if op == Projection::Perpendicular {
                    // ω̇ - ω̇* is normal to the plane: parallel to n = A - x C
                    let n: [f64; DOF] =
                        std::array::from_fn(|k| z.moment[k] - target * z.vertical[k]);
                    let d: [f64; DOF] = std::array::from_fn(|k| dw[k] - out.dw[k]);
                    let nn: f64 = n.iter().map(|v| v * v).sum::<f64>().sqrt();
                    let dd: f64 = d.iter().map(|v| v * v).sum::<f64>().sqrt();
                    let cos: f64 = n.iter().zip(&d).map(|(a, b)| a * b).sum::<f64>() / (nn * dd);
                    assert!((cos.abs() - 1.0).abs() < 1e-9);
                }
            }
        }
        assert!(hits > 100, "too few active projections to test: {hits}");
    }
}

/// Inverse dynamics followed by forward dynamics returns ω̇*.
#[test]
fn inverse_then_forward_dynamics_is_the_identity() {
    let mut rng = Rng(29);
    for model in models() {
        for _ in 0..200 {
            let state = JointState {
                q: rng.six(-1.0, 1.0),
                w: rng.six(-2.0, 2.0),
            };
            let dw = rng.six(-10.0, 10.0);
            let trig = Trig::new(&state.q);
            let t = inverse_dynamics(
                &model.mass_matrix(&trig),
                &model.forces(&trig, &state.w),
                &dw,
            );
            let back = forward_dynamics(model, &state, &t).unwrap();
            for k in 0..DOF {
                assert!(
                    (back[k] - dw[k]).abs() < 1e-9 * (1.0 + dw[k].abs()),
                    "{back:?} vs {dw:?}"
                );
            }
        }
    }
}

/// The structure of J that the forward- and inverse-kinematics blocks rely on holds exactly
/// for every generated model — zeros right of each row's columns, the absolute angles' rows
/// ones — and the block's ṗ equals the full product J ω.
#[test]
fn task_jacobian_has_the_block_structure() {
    use controller::{TASK_COLUMNS, forward_kinematics, is_absolute_angle};
    let mut rng = Rng(37);
    for model in models() {
        for _ in 0..200 {
            let (q, w) = (rng.six(-1.5, 1.5), rng.six(-3.0, 3.0));
            let trig = Trig::new(&q);
            let j = model.task_jacobian(&trig);
            for r in 0..DOF {
                for c in TASK_COLUMNS[r]..DOF {
                    assert_eq!(j[r][c], 0.0, "{}: J[{r}][{c}]", model.parameters().name);
                }
                for c in (0..TASK_COLUMNS[r]).filter(|_| is_absolute_angle(r)) {
                    assert_eq!(j[r][c], 1.0, "{}: J[{r}][{c}]", model.parameters().name);
                }
            }
            let terms = model.tick_terms(&trig, &w);
            let v = forward_kinematics(&terms, &w).velocity;
            for r in 0..DOF {
                let full: f64 = (0..DOF).map(|c| j[r][c] * w[c]).sum();
                assert!((v[r] - full).abs() < 1e-12 * (1.0 + full.abs()), "row {r}");
            }
        }
    }
}

/// The structured acceleration solve equals J⁻¹ b where the legs are well-conditioned, and
/// stays finite and bounded at a straight knee.
#[test]
fn acceleration_inverse_kinematics_solves_and_stays_bounded_at_singularity() {
    let mut rng = Rng(31);
    for model in models() {
        for _ in 0..200 {
            let mut q = rng.six(-0.8, 0.8);
            q[1] = rng.uniform(0.3, 1.2); // stance knee bent
            q[4] = -rng.uniform(0.3, 1.2); // swing knee bent
            let j = model.task_jacobian(&Trig::new(&q));
            let b = rng.six(-5.0, 5.0);
            let ik = joint_accelerations(&j, &b, 1e-3);
            assert!(!ik.damped);
            for r in 0..DOF {
                let jr: f64 = (0..DOF).map(|c| j[r][c] * ik.dw[c]).sum();
                assert!((jr - b[r]).abs() < 1e-9, "row {r}: {jr} vs {}", b[r]);
            }
        }
        // straight knees: J singular
        let q = [0.1, 0.0, -0.1, 0.2, 0.0, -0.2];
        let j = model.task_jacobian(&Trig::new(&q));
        let ik = joint_accelerations(&j, &[1.0, 1.0, 0.0, 1.0, 1.0, 0.0], 0.02);
        assert!(ik.damped);
        assert!(
            ik.dw.iter().all(|v| v.is_finite() && v.abs() < 1e3),
            "{:?}",
            ik.dw
        );
    }
}

/// J⁻¹ by the block structure (the constraint block's weight): J x = r and Jᵀ y = c with J
/// the finite-difference Jacobian of this test's own body-by-body task coordinates, J⁻¹ J = I
/// with the generated J; and no inverse at a straight knee.
#[test]
fn the_structured_jacobian_inverse_inverts_the_finite_difference_jacobian() {
    let mut rng = Rng(37);
    for model in models() {
        let p = model.parameters();
        for _ in 0..200 {
            let mut q = rng.six(-0.8, 0.8);
            q[1] = rng.uniform(0.2, 1.2);
            q[4] = -rng.uniform(0.2, 1.2);
            let h = 1e-6;
            let mut fd = [[0.0; DOF]; DOF];
            for c in 0..DOF {
                let (mut a, mut b) = (q, q);
                a[c] += h;
                b[c] -= h;
                let (ta, tb) = (common::task(p, &a), common::task(p, &b));
                for r in 0..DOF {
                    fd[r][c] = (ta[r] - tb[r]) / (2.0 * h);
                }
            }
            let j = model.task_jacobian(&Trig::new(&q));
            let inverse = TaskJacobianInverse::new(&j).expect("bent knees");
            let (r, c) = (rng.six(-5.0, 5.0), rng.six(-5.0, 5.0));
            let (x, y) = (inverse.solve(&r), inverse.solve_transposed(&c));
            for i in 0..DOF {
                let jx: f64 = (0..DOF).map(|k| fd[i][k] * x[k]).sum();
                let jty: f64 = (0..DOF).map(|k| fd[k][i] * y[k]).sum();
                let scale = 1.0 + x.iter().chain(&y).map(|v| v.abs()).fold(0.0, f64::max);
                assert!(
                    (jx - r[i]).abs() < 1e-7 * scale,
                    "J x row {i}: {jx} vs {}",
                    r[i]
                );
                assert!(
                    (jty - c[i]).abs() < 1e-7 * scale,
                    "Jᵀ y row {i}: {jty} vs {}",
                    c[i]
                );
            }
            let m = inverse.matrix();
            for i in 0..DOF {
                for k in 0..DOF {
                    let v: f64 = (0..DOF).map(|l| m[i][l] * j[l][k]).sum();
                    let want = if i == k { 1.0 } else { 0.0 };
                    assert!((v - want).abs() < 1e-10, "(J⁻¹J)[{i}][{k}] = {v}");
                }
            }
        }
        let straight = [0.1, 0.0, -0.1, 0.2, 0.0, -0.2];
        let j = model.task_jacobian(&Trig::new(&straight));
        assert!(TaskJacobianInverse::new(&j).is_none());
    }
}

/// Regression: the trunk equilibrium angle of sec. 5 balances the standing biped (x_cm = 0).
#[test]
fn equilibrium_trunk_angle_balances_the_standing_biped() {
    use controller::{equilibrium_trunk_angle, standing_pose};
    for model in models() {
        let a = equilibrium_trunk_angle(model, 0.9).unwrap();
        let q = standing_pose(model, [0.0, 0.9], a, 0.0).unwrap();
        let cm = model.centre_of_mass(&Trig::new(&q), &[0.0; DOF]).position[0];
        assert!(
            cm.abs() < 1e-12,
            "{}: x_cm = {cm} at θ3 = {a}",
            model.parameters().name
        );
        let pose = model.task_coordinates(&Trig::new(&q));
        assert!(pose[0].abs() < 1e-12 && (pose[1] - 0.9).abs() < 1e-12 && pose[3].abs() < 1e-12);
    }
}

/// Swapped-leg symmetry: when the swing foot lands at rest, exchanging the legs describes the
/// same bodies in the same places with the same kinetic energy.
#[test]
fn leg_exchange_preserves_geometry_and_energy() {
    use controller::standing_pose;
    use simulation::touch_down;
    for model in models() {
        let q = standing_pose(model, [0.1, 0.88], -0.1, 0.3).unwrap();
        // a motion with the swing foot at rest: rates in the null space of its Jacobian rows
        let j = model.task_jacobian(&Trig::new(&q));
        let jc = nalgebra::SMatrix::<f64, 3, 6>::from_fn(|r, c| j[3 + r][c]);
        let z = nalgebra::SVector::<f64, 6>::from_column_slice(&[0.3, -0.2, 0.4, 0.1, -0.5, 0.2]);
        let g = (jc * jc.transpose()).try_inverse().unwrap();
        let wz = z - jc.transpose() * (g * (jc * z));
        let w: [f64; DOF] = std::array::from_fn(|k| wz[k]);
        let before = JointState { q, w };
        let td = touch_down(model, &before).unwrap();
        assert!(td.speed() < 1e-12 && td.energy_loss.abs() < 1e-9, "{td:?}");
        let e0 = model.energy(&Trig::new(&q), &w).kinetic;
        let e1 = model.energy(&Trig::new(&td.state.q), &td.state.w).kinetic;
        assert!((e0 - e1).abs() < 1e-9 * (1.0 + e0));
        // the hip, seen from the new stance ankle, is where it was
        let old = model.task_coordinates(&Trig::new(&q));
        let new = model.task_coordinates(&Trig::new(&td.state.q));
        assert!(
            (new[0] - (old[0] - old[3])).abs() < 1e-12
                && (new[1] - (old[1] - old[4])).abs() < 1e-12
        );
        // the new swing ankle is the old stance ankle
        assert!((new[3] + old[3]).abs() < 1e-12 && (new[4] + old[4]).abs() < 1e-12);
    }
}

/// Fig. 3's ω̇*₁: the scale operator changes only the length of ω̇ — ω̇* = s ω̇ for one
/// scalar s — and lands on the ZMP-plane.
#[test]
fn scale_projection_keeps_the_direction_of_the_accelerations() {
    let mut rng = Rng(29);
    let mut scaled = 0;
    for model in models() {
        let p = model.parameters();
        for _ in 0..2000 {
            let q = rng.six(-0.5, 0.5);
            let w = rng.six(-1.0, 1.0);
            let dw = rng.six(-3.0, 3.0);
            let trig = Trig::new(&q);
            let z = model.zmp_coefficients(&trig, &w);
            let jac = model.task_jacobian(&trig);
            let out = nonlinear_ctrl(
                &z,
                &dw,
                p.footprint_min,
                p.footprint_max,
                Projection::Scale,
                &jac,
            );
            if out.active.is_none() || out.infeasible {
                continue;
            }
            // s from the largest component, then every component must follow
            let k = (0..DOF)
                .max_by(|&a, &b| dw[a].abs().total_cmp(&dw[b].abs()))
                .unwrap();
            let s = out.dw[k] / dw[k];
            let parallel = (0..DOF)
                .all(|i| (out.dw[i] - s * dw[i]).abs() < 1e-9 * (1.0 + dw[i].abs() * s.abs()));
            if parallel {
                scaled += 1;
            } else {
                // the documented fallback: ω̇ (nearly) parallel to the plane, no scale reaches it
                let n: [f64; DOF] = std::array::from_fn(|i| z.moment[i] - out.zmp * z.vertical[i]);
                let nd: f64 = (0..DOF).map(|i| n[i] * dw[i]).sum();
                let nn: f64 = n.iter().map(|v| v * v).sum();
                let dd: f64 = dw.iter().map(|v| v * v).sum();
                assert!(
                    nd.abs() <= 1e-9 * nn.sqrt() * (1.0 + dd.sqrt()),
                    "not parallel: {dw:?} → {:?}",
                    out.dw
                );
            }
        }
    }
    assert!(scaled > 100, "scaled projections checked: {scaled}");
}
