//! Block *inverse dynamics* (paper sec. 2): the joint torques T = M(q) ω̇* - f(q, ω) of eq. (1).
//!
//! With these torques the robot's accelerations are ω̇*, so *robot* and *inverse dynamics*
//! together are six decoupled double integrators.

use crate::model::DOF;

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
