//! The dwell — an addition to eq. (5)'s time to go for the pelvis's forward coordinate.
//!
//! Eq. (5) steers the pelvis x from (x0, v0) to the step's end (x1, v1) along the
//! minimum-energy cubic over the time left Δt. On a long slow step that ends fast — a 0.8 m step
//! at 0.2 m/s lasts 4 s, and the pendulum needs the pelvis at about 0.9 m/s at the leg exchange
//! ([`crate::exchange_speed`]) — that cubic runs backwards for seconds: from rest its first
//! acceleration (6 D − 2 Δt v1)/Δt² is negative once Δt > 3 D / v1. The centre of mass is
//! thrown behind the heel, and the biped tips over it in the first step.
//!
//! The pendulum walks such a step by stop-and-go: it brings the centre of mass to rest over
//! the stance foot, stands, and falls forward into the next step in the time the exchange
//! speed needs. The rule, for a step whose cubic reverses ([`dwells`]): the pelvis x first
//! aims at rest at the dwell point x_d ([`dwell_point`]: where the model's centre of mass is
//! over the middle of the footprint's safe interval) and holds there; at t_go = t1 − 3 (x1 −
//! x_d) / v1 ([`dwell_go`]) it goes, on the cubic from rest whose first acceleration is 0, over
//! the smaller of the time left and the longest horizon over which eq. (5)'s cubic does not
//! reverse,
//!
//! τ = 3 D / (v0 − √(v0 v1) + v1),   D = x1 − x0 > 0, v0, v1 ≥ 0                      (dwell)
//!
//! (the cubic's speed on [0, τ] touches 0 once, at the fraction 1/(1 + √(v1/v0)) of τ; from
//! rest τ = 3 D / v1 makes eq. (5)'s acceleration 0, so a pelvis that stopped late waits until
//! the time left has shrunk to it). A step whose cubic does not reverse is unchanged: every
//! step with end speed ≤ 3 × the mean speed, those of the paper's experiment (1.5 ×) among
//! them.

use crate::blocks::geometric_parameters::{GaitTargets, task_pose};
use crate::model::{BipedModel, DOF, Trig};

/// The longest time to go (s) over which eq. (5)'s cubic from (`x0` m, `v0` m/s) to (`x1`,
/// `v1`) keeps its speed ≥ 0 (the dwell rule above, v0 taken ≥ 0); `None` for a target not
/// ahead or one to be reached at rest (a cubic to rest reverses only by overshooting it).
#[inline]
pub fn dwell_horizon(x0: f64, v0: f64, x1: f64, v1: f64) -> Option<f64> {
    let (distance, v0, v1) = (x1 - x0, v0.max(0.0), v1.max(0.0));
    let slowest = v0 - libm::sqrt(v0 * v1) + v1;
    (distance > 0.0 && v1 > 0.0 && slowest > 0.0).then(|| 3.0 * distance / slowest)
}

/// Whether a step with end-of-step `targets` dwells: whether eq. (5)'s cubic for the pelvis x
/// reverses over the whole step when the step begins as planned — from rest over the stance
/// ankle (`from_rest`), else a step size `step` (m) behind its end at its end speed (then: an
/// end speed above 3 × the step's mean speed). A step from rest at the paper's 1.5 × is the
/// boundary (its cubic's first acceleration is 0): the horizon must be shorter than the step by
/// more than a relative 1e-9 (rounding).
pub fn dwells(targets: &GaitTargets, step: f64, from_rest: bool) -> bool {
    let (x1, v1) = (targets.position[0], targets.velocity[0]);
    let (x0, v0) = if from_rest {
        (0.0, 0.0)
    } else {
        (x1 - step, v1)
    };
    dwell_horizon(x0, v0, x1, v1).is_some_and(|h| h < targets.duration * (1.0 - 1e-9))
}

/// The dwell point of a step with end-of-step `targets`: the pelvis x (m, relative to the
/// stance ankle O) at which the model's centre of mass is over `middle` (m, the footprint's
/// safe middle), the pelvis at its end height, the trunk at its end angle, the swing ankle
/// under the hip at the step's apex height, at rest. Three corrections of the pelvis by the
/// CM's miss (its x moves about 0.85 of the pelvis's: the miss shrinks about 7× each);
/// `None` when a pose cannot be reached.
pub fn dwell_point(
    model: &(impl BipedModel + ?Sized),
    targets: &GaitTargets,
    middle: f64,
) -> Option<f64> {
    let [_, height, trunk, ..] = targets.position;
    let mut x = middle;
    for _ in 0..3 {
        let q = task_pose(model, &[x, height, trunk, x, targets.swing_height, 0.0])?;
        let cm = model.centre_of_mass(&Trig::new(&q), &[0.0; DOF]);
        x += middle - cm.position[0];
    }
    x.is_finite().then_some(x)
}

/// The time the pelvis goes at (s) in a dwell step ending at `end` (s) with end-of-step
/// `targets`, from rest at the dwell point `at` (m): 3 (x1 − x_d)/v1 before the end (v1 > 0 in
/// a step that dwells; with v1 = 0 it is −∞ or NaN, no time comes before it, and the pelvis never
/// rests).
pub fn dwell_go(targets: &GaitTargets, end: f64, at: f64) -> f64 {
    end - 3.0 * (targets.position[0] - at) / targets.velocity[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slowest speed of eq. (5)'s cubic over horizon `dt`, sampled at `n + 1` points.
    fn slowest(x0: f64, v0: f64, x1: f64, v1: f64, dt: f64, n: usize) -> f64 {
        // x(s) = x0 + v0 s + a s² + b s³, the cubic meeting both end states at s = dt
        let d = x1 - x0;
        let a = (3.0 * d - (2.0 * v0 + v1) * dt) / (dt * dt);
        let b = (-2.0 * d + (v0 + v1) * dt) / (dt * dt * dt);
        (0..=n)
            .map(|k| {
                let s = dt * k as f64 / n as f64;
                v0 + 2.0 * a * s + 3.0 * b * s * s
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// At the dwell horizon the cubic's slowest speed is 0 (sampled densely); 2 % longer it
    /// reverses, 2 % shorter it does not.
    #[test]
    fn the_dwell_horizon_is_where_the_cubic_just_stops() {
        for &(v0, v1, d) in &[
            (1.2, 1.2, 0.8),
            (0.0, 1.16, 0.4),
            (0.3, 2.0, 0.5),
            (2.0, 0.1, 1.0),
        ] {
            let tau = dwell_horizon(0.0, v0, d, v1).unwrap();
            let at = |dt| slowest(0.0, v0, d, v1, dt, 200_000);
            assert!(at(tau).abs() < 1e-6, "{v0} {v1} {d}: {}", at(tau));
            assert!(at(1.02 * tau) < -1e-6, "{v0} {v1} {d}: {}", at(1.02 * tau));
            assert!(
                at(0.98 * tau) >= -1e-12,
                "{v0} {v1} {d}: {}",
                at(0.98 * tau)
            );
        }
    }

    /// From rest the dwell horizon makes eq. (5)'s acceleration 0: the pelvis holds still.
    #[test]
    fn from_rest_the_law_holds_still() {
        let tau = dwell_horizon(0.1, 0.0, 0.5, 1.2).unwrap();
        let u = crate::time_law(0.1, 0.0, 0.5, 1.2, tau, 0.01);
        assert!(u.abs() < 1e-12, "{u}");
    }

    /// A target behind, or nothing to reverse: no horizon.
    #[test]
    fn no_horizon_without_a_reversal() {
        assert_eq!(dwell_horizon(0.5, 1.0, 0.4, 1.0), None);
        assert_eq!(dwell_horizon(0.0, 0.0, 0.4, 0.0), None);
        assert_eq!(dwell_horizon(0.0, 1.0, 0.4, 0.0), None);
    }
}
