//! Block *geometric parameters* (paper sec. 5): from the task parameters (step size, walking
//! speed, pelvis height) the end-of-step values of the six task coordinates.
//!
//! The paper's rules, all relative to the stance ankle O at the end of the step:
//! pelvis end x = step/2, end y = pelvis height, end vx = 1.5 × speed (end vy = 0);
//! trunk end orientation = the static-equilibrium angle (the paper's 0.23 rad for its figure);
//! swing foot end x = step, end y = 0, end velocities 0, and the swing foot level (θ6 = 0).
//! Step duration = step / speed (the last duration is kept when the biped stops, step = 0).
//!
//! One addition, off by default in the rules but set by the scenario: an optional swing-foot
//! apex height at mid-step (the paper's rule leaves the swing ankle at floor height throughout,
//! sliding without contact; a clearance is what a real foot needs).

use crate::model::{BipedModel, DOF, Trig};

/// The inputs of the algorithm (the left of Fig. 2), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskParameters {
    /// Step size, m (0: stop, both feet side by side).
    pub step_size: f64,
    /// Walking speed, m/s.
    pub speed: f64,
    /// Desired pelvis (hip) height above the floor, m.
    pub pelvis_height: f64,
    /// Swing-ankle height at mid-step, m (0: the paper's rule).
    pub swing_height: f64,
}

/// How the trunk's end orientation is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrunkRule {
    /// The static-equilibrium angle of the model at the commanded pelvis height (sec. 5).
    Equilibrium,
    /// A fixed absolute angle θ3, rad (the paper's figure used 0.23).
    Fixed(f64),
}

impl TrunkRule {
    /// The trunk end angle θ3 (rad) this rule gives for `model` at `pelvis_height` (m); the
    /// equilibrium rule falls back to 0 (upright) where no angle balances.
    pub fn angle(&self, model: &(impl BipedModel + ?Sized), pelvis_height: f64) -> f64 {
        match *self {
            TrunkRule::Fixed(a) => a,
            TrunkRule::Equilibrium => equilibrium_trunk_angle(model, pelvis_height).unwrap_or(0.0),
        }
    }
}

/// The end-of-step targets of the six task coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitTargets {
    /// End values: pelvis x, y (m), trunk θ3 (rad), swing ankle x, y (m), swing foot θ6 (rad).
    pub position: [f64; DOF],
    /// End rates, same order (m/s, rad/s).
    pub velocity: [f64; DOF],
    /// Step duration, s.
    pub duration: f64,
    /// Swing-ankle apex height at mid-step, m (0: none).
    pub swing_height: f64,
}

impl GaitTargets {
    /// The target (x1 m or rad, v1 m/s or rad/s) of task coordinate `i` at time `t` (s) of a
    /// step from `start` to `end`, and the time left to reach it (s): the end-of-step values,
    /// except the swing ankle's height, which before mid-step aims at the apex
    /// (`swing_height`, 0) at mid-step when an apex is set.
    #[inline]
    pub fn target(&self, i: usize, t: f64, start: f64, end: f64) -> (f64, f64, f64) {
        if i == 4 && self.swing_height > 0.0 {
            let mid = 0.5 * (start + end);
            if t < mid {
                return (self.swing_height, 0.0, mid - t);
            }
        }
        (self.position[i], self.velocity[i], end - t)
    }
}

/// Sec. 5's rules: the end-of-step targets for `task`, with trunk angle `trunk` (rad) and the
/// previous step's duration `last_duration` (s, used when the biped stops).
pub fn geometric_parameters(task: &TaskParameters, trunk: f64, last_duration: f64) -> GaitTargets {
    let duration = if task.step_size > 0.0 && task.speed > 0.0 {
        task.step_size / task.speed
    } else {
        last_duration
    };
    GaitTargets {
        position: [
            task.step_size / 2.0,
            task.pelvis_height,
            trunk,
            task.step_size,
            0.0,
            0.0,
        ],
        velocity: [1.5 * task.speed, 0.0, 0.0, 0.0, 0.0, 0.0],
        duration,
        swing_height: task.swing_height,
    }
}

/// Joint angles of a standing biped: hip at (`pelvis_x`, `pelvis_y`) relative to the stance
/// ankle, trunk at absolute angle `trunk` (rad), the swing foot level at (`swing_x`, 0),
/// knees bent forward. `None` when a leg cannot reach.
pub fn standing_pose(
    model: &(impl BipedModel + ?Sized),
    pelvis: [f64; 2],
    trunk: f64,
    swing_x: f64,
) -> Option<[f64; DOF]> {
    task_pose(model, &[pelvis[0], pelvis[1], trunk, swing_x, 0.0, 0.0])
}

/// The joint angles q1..q6 (rad) that put the task coordinates at `position` (pelvis x, y m,
/// trunk θ3 rad, swing ankle x, y m, swing foot θ6 rad, relative to the stance ankle), both
/// knees bent forward: the inverse of the block *forward kinematics*. `None` when a leg cannot
/// reach or the hip would be below an ankle.
pub fn task_pose(model: &(impl BipedModel + ?Sized), position: &[f64; DOF]) -> Option<[f64; DOF]> {
    let p = model.parameters();
    let (l1, l2) = (p.shank.length, p.thigh.length);
    let [x, y, trunk, swing_x, swing_y, foot] = *position;
    let (t1, t2) = leg_angles(l1, l2, [x, y])?;
    // swing leg: from the hip down to the ankle: the same two-link problem with the
    // ankle-to-hip vector hip - ankle.
    let (t5, t4) = leg_angles(l1, l2, [x - swing_x, y - swing_y])?;
    Some(crate::model::relative(&[t1, t2, trunk, t4, t5, foot]))
}

/// Absolute shank and thigh angles (θ_shank, θ_thigh) of a two-link leg whose hip is at
/// `hip` relative to its ankle, knee forward (+x). `None` if out of reach.
pub fn leg_angles(shank: f64, thigh: f64, hip: [f64; 2]) -> Option<(f64, f64)> {
    let d = libm::sqrt(hip[0] * hip[0] + hip[1] * hip[1]);
    if !(d < shank + thigh && d > (shank - thigh).abs() && hip[1] > 0.0) {
        return None;
    }
    // direction of the ankle-to-hip vector as an absolute angle: hip = d (-sin φ, cos φ)
    let phi = libm::atan2(-hip[0], hip[1]);
    let alpha = libm::acos((shank * shank + d * d - thigh * thigh) / (2.0 * shank * d));
    let beta = libm::acos((thigh * thigh + d * d - shank * shank) / (2.0 * thigh * d));
    // knee forward: the shank turns clockwise (toward +x) from the ankle-hip line, the thigh
    // counter-clockwise
    Some((phi - alpha, phi + beta))
}

/// The paper's trunk equilibrium angle (sec. 5): pelvis above the ankle at `pelvis_height`,
/// both feet side by side, centre of mass above the ankle (x_cm = 0 so that x_zmp = 0 at rest).
///
/// x_cm depends on the trunk angle only through -sin θ3 (linearly), so two evaluations of the
/// generated centre of mass give the exact angle, no iteration. `None` when no angle balances.
pub fn equilibrium_trunk_angle(
    model: &(impl BipedModel + ?Sized),
    pelvis_height: f64,
) -> Option<f64> {
    let com_x = |trunk: f64| -> Option<f64> {
        let q = standing_pose(model, [0.0, pelvis_height], trunk, 0.0)?;
        Some(model.centre_of_mass(&Trig::new(&q), &[0.0; DOF]).position[0])
    };
    let upright = com_x(0.0)?;
    let sideways = com_x(core::f64::consts::FRAC_PI_2)?;
    let slope = upright - sideways; // x_cm(θ) = upright - slope · sin θ
    let s = upright / slope;
    (slope.abs() > 1e-12 && s.abs() <= 1.0).then(|| libm::asin(s))
}
