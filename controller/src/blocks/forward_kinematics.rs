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

/// Number of joints each task coordinate depends on: the pelvis on q1, q2; the trunk angle on
/// q1..q3; the swing ankle on q1..q5; the swing-foot angle on q1..q6. J is zero to the right
/// of these columns (the structure [`crate::joint_accelerations`] solves by blocks;
/// checked for every generated model by the test `task_jacobian_has_the_block_structure`).
pub const TASK_COLUMNS: [usize; DOF] = [2, 2, 3, 5, 5, 6];

/// p and ṗ = J ω from the tick's model terms and the joint rates `w`.
#[inline]
pub fn forward_kinematics(terms: &TickTerms, w: &[f64; DOF]) -> TaskState {
    let mut velocity = [0.0; DOF];
    for i in 0..DOF {
        let row = &terms.jacobian[i];
        let mut v = 0.0;
        for c in 0..TASK_COLUMNS[i] {
            v += row[c] * w[c];
        }
        velocity[i] = v;
    }
    TaskState {
        position: terms.task,
        velocity,
    }
}
