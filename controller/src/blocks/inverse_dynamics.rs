//! Block *inverse dynamics* (paper sec. 2): the joint torques T = M(q) ω̇* - f(q, ω) of eq. (1).
//!
//! With these torques the robot's accelerations are ω̇*, so *robot* and *inverse dynamics*
//! together are six decoupled double integrators.

use crate::model::{DOF, all_finite};
use crate::qp::{InverseFactor, Weight};

/// T = M ω̇ - f, N m, joints q1..q6.
#[inline]
pub fn inverse_dynamics(
    mass: &[[f64; DOF]; DOF],
    forces: &[f64; DOF],
    dw: &[f64; DOF],
) -> [f64; DOF] {
    let mut t = [0.0; DOF];
    for i in 0..DOF {
        let mut s = -forces[i];
        for k in 0..DOF {
            s += mass[i][k] * dw[k];
        }
        t[i] = s;
    }
    t
}

/// The accelerations (rad/s²) the robot has when the torques of `dw` (its commanded ω̇*,
/// rad/s²) change by `torque_change` ΔT (N m; actuators clipping them): ω̇* + M⁻¹ ΔT, `mass`
/// M(q) (kg m²; its lower triangle read). `dw` itself when nothing changed; `None` when M is
/// not positive definite or the result is not finite.
pub fn applied_accelerations(
    mass: &[[f64; DOF]; DOF],
    dw: &[f64; DOF],
    torque_change: &[f64; DOF],
) -> Option<[f64; DOF]> {
    if torque_change.iter().all(|&t| t == 0.0) {
        return Some(*dw);
    }
    // M⁻¹ = J₀ J₀ᵀ
    let inverse = Weight::new(mass)?;
    let response = inverse.apply(&inverse.apply_transposed(torque_change));
    let out: [f64; DOF] = core::array::from_fn(|k| dw[k] + response[k]);
    all_finite(&out).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A positive definite M of a biped's size (kg m²).
    fn mass() -> [[f64; DOF]; DOF] {
        let mut m = [[0.0; DOF]; DOF];
        for i in 0..DOF {
            for k in 0..DOF {
                m[i][k] = 0.3 * libm::cos((i + 2 * k) as f64) * libm::cos((k + 2 * i) as f64);
            }
            m[i][i] += 4.0 - 0.5 * i as f64;
        }
        m
    }

    /// The accelerations of the changed torques: M (a − ω̇*) = ΔT, so that with the torques
    /// T = M ω̇* − f of eq. (1) the inverse dynamics of a is T + ΔT; ω̇* itself without a
    /// change; none for an M that is not positive definite.
    #[test]
    fn the_applied_accelerations_answer_the_torque_change() {
        let m = mass();
        let (dw, change) = (
            [1.0, -2.0, 0.5, 3.0, -1.0, 0.25],
            [40.0, -25.0, 0.0, 12.0, -300.0, 7.0],
        );
        let forces = [5.0, -3.0, 2.0, 1.0, 0.5, -0.5];
        let a = applied_accelerations(&m, &dw, &change).unwrap();
        let (t, t_changed) = (
            inverse_dynamics(&m, &forces, &dw),
            inverse_dynamics(&m, &forces, &a),
        );
        for i in 0..DOF {
            assert!(
                (t_changed[i] - t[i] - change[i]).abs() < 1e-9,
                "row {i}: {} vs {}",
                t_changed[i] - t[i],
                change[i]
            );
        }
        assert_eq!(applied_accelerations(&m, &dw, &[0.0; DOF]), Some(dw));
        let mut indefinite = m;
        indefinite[2][2] = -1.0;
        assert_eq!(applied_accelerations(&indefinite, &dw, &change), None);
    }
}
