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

/// Whether task coordinate `i` is an absolute angle, the sum of the joint angles of its
/// [`TASK_COLUMNS`]: the trunk θ3 = q1 + q2 + q3 and the swing foot θ6 = q1 + … + q6. Its row
/// of J is ones over those columns (checked for every generated model by the test
/// `task_jacobian_has_the_block_structure`), so its J ω and J ω̇ are sums, and the blocks on
/// the tick's path ([`forward_kinematics`], [`crate::joint_accelerations`]) add instead of
/// multiplying by J's ones.
#[inline(always)]
pub const fn is_absolute_angle(i: usize) -> bool {
    i == 2 || i == 5
}

/// The sum of the first `n` entries of `v` (J ω̇ of an absolute angle over its `n` columns,
/// in the order a product with J's ones adds them).
#[inline(always)]
pub(crate) fn leading_sum(v: &[f64; DOF], n: usize) -> f64 {
    let mut sum = v[0];
    for x in &v[1..n] {
        sum += x;
    }
    sum
}

/// p and ṗ = J ω from the tick's model terms and the joint rates `w`.
#[inline]
pub fn forward_kinematics(terms: &TickTerms, w: &[f64; DOF]) -> TaskState {
    let mut velocity = [0.0; DOF];
    for i in 0..DOF {
        velocity[i] = if is_absolute_angle(i) {
            leading_sum(w, TASK_COLUMNS[i])
        } else {
            let row = &terms.jacobian[i];
            let mut v = 0.0;
            for c in 0..TASK_COLUMNS[i] {
                v += row[c] * w[c];
            }
            v
        };
    }
    TaskState {
        position: terms.task,
        velocity,
    }
}
