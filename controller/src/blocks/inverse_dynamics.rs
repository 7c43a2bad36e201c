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
