//! Block *forward kinematics* (paper sec. 2): the actual values and rates of the geometric gait
//! parameters from the actual state (q, ω).

use crate::model::{DOF, TickTerms};

/// The task coordinates and their rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskState {
    /// p: pelvis x, y (m), trunk θ3 (rad), swing ankle x, y (m), swing foot θ6 (rad), rel. to O.
    pub position: [f64; DOF],
    /// ṗ = J ω, same order (m/s, rad/s).
    pub velocity: [f64; DOF],
}

/// p and ṗ = J ω from the tick's model terms and the joint rates `w`.
#[inline]
pub fn forward_kinematics(terms: &TickTerms, w: &[f64; DOF]) -> TaskState {
    let mut velocity = [0.0; DOF];
    for i in 0..DOF {
        velocity[i] = crate::model::dot(&terms.jacobian[i], w);
    }
    TaskState {
        position: terms.task,
        velocity,
    }
}
