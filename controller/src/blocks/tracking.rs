//! Block *ctrl(...)* along an existing trajectory: the paper's second use of its algorithm
//! (abstract: "local control along an existing trajectory").
//!
//! Instead of the end-of-step targets of sec. 5, each task coordinate aims at a reference
//! r(t) (with ṙ, r̈) given from outside — motion capture, an offline optimiser, a previous run.
//! Eq. (5) is aimed at the reference's state a horizon H ahead, extrapolated from its local
//! Taylor polynomial at the present instant:
//!
//! x1 = r + ṙ H + r̈ H²/2,  v1 = ṙ + r̈ H,  u = eq. (5)(x0, v0, x1, v1, H).
//!
//! Eq. (5) is exact on cubics, so on the reference itself (x0 = r, v0 = ṙ) this gives u = r̈:
//! a reference the robot is on is followed without lag. Expanded, the law is feed-forward plus
//! a PD of fixed gains,
//!
//! u = r̈ + (6 / H²) (r − x0) + (4 / H) (ṙ − v0),
//!
//! whose error dynamics s² + (4/H) s + 6/H² have natural frequency √6 / H and damping ratio
//! 2/√6 ≈ 0.82 for every coordinate alike: H is the one tuning knob (smaller: stiffer, and
//! noise in the reference's positions passes to the accelerations with the gain 6/H²).
//!
//! The rest of the tick is the walk's: the same acceleration inverse kinematics, ZMP block or
//! constraint block, and inverse dynamics ([`crate::Controller::track`]). A reference that
//! cannot be followed is followed as closely as those blocks allow: a ZMP outside the
//! footprint is projected back (the record's `projection` and `active_rows` say where), a knee
//! that would pass straight is held by the constraint block's barrier, an unreachable point
//! damps the inverse kinematics (`ik_damped`).

use crate::blocks::ctrl::Horizon;
use crate::blocks::forward_kinematics::TaskState;
use crate::model::DOF;

/// The six task coordinates at one instant, with their rates and accelerations: pelvis x, y
/// (m), trunk θ3 (rad), swing ankle x, y (m), swing foot θ6 (rad), relative to the stance ankle
/// O; rates in m/s and rad/s, accelerations in m/s² and rad/s².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TaskSample {
    /// r, same order as [`TaskState::position`].
    pub position: [f64; DOF],
    /// ṙ.
    pub velocity: [f64; DOF],
    /// r̈.
    pub acceleration: [f64; DOF],
}

/// The default horizon H of the tracking law, s (a choice of this implementation; the paper
/// gives none): natural frequency
/// √6 / 0.1 ≈ 24.5 rad/s (3.9 Hz), a few times faster than a step.
pub const TRACKING_HORIZON: f64 = 0.2;

/// The task accelerations (m/s², rad/s²) that eq. (5) commands to follow `reference` from the
/// actual `task` state over the horizon `horizon` (its Δt; a horizon below the controller's
/// Δt_min is floored like the walk's).
#[inline]
pub fn tracking_law(task: &TaskState, reference: &TaskSample, horizon: &Horizon) -> [f64; DOF] {
    let h = horizon.dt;
    core::array::from_fn(|i| {
        let (r, v, a) = (
            reference.position[i],
            reference.velocity[i],
            reference.acceleration[i],
        );
        horizon.law(
            task.position[i],
            task.velocity[i],
            r + h * (v + 0.5 * h * a),
            v + h * a,
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on(reference: &TaskSample) -> TaskState {
        TaskState {
            position: reference.position,
            velocity: reference.velocity,
        }
    }

    /// On the reference the law returns the reference's acceleration (eq. (5) is exact on
    /// cubics), whatever the horizon.
    #[test]
    fn on_the_reference_it_is_feed_forward() {
        let r = TaskSample {
            position: [0.1, 0.9, 0.2, -0.3, 0.02, 0.01],
            velocity: [0.6, -0.05, 0.1, 1.2, 0.3, -0.4],
            acceleration: [1.0, -2.0, 0.5, 3.0, -9.0, 2.5],
        };
        for h in [0.01, 0.1, 0.7] {
            let u = tracking_law(&on(&r), &r, &Horizon::new(h, 0.01));
            // the rounding of x1 (about 1e-16 of its size) is amplified by 6 / H²
            let tolerance = 1e-14 * 6.0 / (h * h);
            for i in 0..DOF {
                assert!((u[i] - r.acceleration[i]).abs() < tolerance, "H {h}: {u:?}");
            }
        }
    }

    /// Off the reference it is feed-forward plus the PD 6/H², 4/H, and a double integrator
    /// under it converges with the damping 2/√6 (no overshoot beyond e^(−πζ/√(1−ζ²)) ≈ 1.2 %).
    #[test]
    fn off_the_reference_it_converges_with_the_stated_damping() {
        let h = 0.1;
        let horizon = Horizon::new(h, 0.01);
        let r = TaskSample::default();
        let mut x = TaskState {
            position: [0.01; DOF],
            velocity: [0.0; DOF],
        };
        let u = tracking_law(&x, &r, &horizon);
        assert!((u[0] - (-6.0 / (h * h) * 0.01)).abs() < 1e-12);
        let dt = 1e-4;
        let mut lowest: f64 = 0.0;
        for _ in 0..20_000 {
            let u = tracking_law(&x, &r, &horizon);
            for i in 0..DOF {
                x.velocity[i] += u[i] * dt;
                x.position[i] += x.velocity[i] * dt;
            }
            lowest = lowest.min(x.position[0]);
        }
        assert!(x.position[0].abs() < 1e-9, "{:?}", x.position);
        let zeta: f64 = 2.0 / 6f64.sqrt();
        let overshoot = (-core::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        assert!(
            (-lowest / 0.01 - overshoot).abs() < 0.002,
            "overshoot {} vs {overshoot}",
            -lowest / 0.01
        );
    }
}
