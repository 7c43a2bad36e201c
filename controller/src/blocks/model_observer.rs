//! The model-error observer — an addition to the inverse dynamics and the ZMP (constraint)
//! block, not in the paper.
//!
//! The inverse dynamics T = M ω̇* − f realises ω̇* only on a robot whose masses the model knows.
//! On a robot whose trunk is 20 % heavier or lighter than its model file the accelerations
//! differ from ω̇*, and the ZMP the constraint block keeps in the footprint is the model's,
//! not the robot's: the robot's vertical reaction is another. The observer estimates both from
//! what the robot measures and corrects the model's terms before the blocks use them:
//! - the generalised force the model misses, d̂ (N m, joints q1..q6): each tick the rates'
//!   change over the last tick gives its mean acceleration ā, and
//!   d̂ ← d̂ + k M (ā − ω̇*_last), k = Δt / (τ + Δt) — a first-order low-pass of time constant τ
//!   of M (ā − ω̇*) + d̂, the generalised force that would have made the tick's acceleration
//!   the commanded one. The corrected terms have f + d̂: T = M ω̇* − f − d̂, and the torque rows
//!   see the torques the robot gets;
//! - the vertical ground reaction the model misses, ΔF_y = F_meas − F_y(ω̇*_last) (N), from the
//!   feet's measured normal forces (a sole force sensor), one tick old and not filtered (the
//!   ZMP's error is the reaction's error times the ZMP over F_y: at the toe's 4 mm margin a
//!   filtered estimate lags by more). The corrected F_y0 + ΔF_y enters the ZMP rows, the floor's
//!   F_y ≥ F_min and the friction cone.
//!
//! The stance ankle's moment about O is its torque T_1 and the foot's weight (the welded foot's
//! moment balance, checked against a body-by-body Newton–Euler in `tests/dynamics.rs`): the
//! corrected M_O0 − d̂_1 keeps the ZMP rows on the torque the ankle applies.
//!
//! A leg exchange relabels the joints (the chain runs from the other foot), and a generalised
//! force per joint means another thing in the new chain. d̂'s stance ankle and stance hip
//! components are read as a load on the trunk, which both chains share: a horizontal force F_x
//! at the pelvis and a torque τ on the trunk (d̂_3 = τ, the pelvis does not move with q3;
//! d̂_1 = ∂x_p/∂q1 F_x + ∂θ3/∂q1 τ; J's rows of the pelvis x and the trunk angle). The load is
//! mapped by the next tick's Jacobian, the rest r = d̂ − Jᵀ (F_x, 0, τ, 0, 0, 0) kept by
//! position in the chain (stance ankle first): d̂' = J'ᵀ (F_x, 0, τ, 0, 0, 0) + r, exact for a
//! horizontal push anywhere on the trunk and a torque on it. With both ankles on the floor the
//! pelvis is as high above either, so d̂_1, d̂_3 and the swing leg's d̂_4..6 stay as they are and
//! the stance knee's d̂_2 moves by F_x times the change of the knee's height under the pelvis.
//! A vertical force at the pelvis is not read: it points nearly along the nearly straight
//! stance leg, its moments at ankle and knee are small and d̂ determines it poorly (solved for
//! too, by the exact J⁻ᵀ or from the measured ΔF_y, heavier and lighter trunks fell); the legs'
//! own loads, read as part of F_x, move the knee's estimate the wrong way, and a robot lighter
//! or heavier as a whole falls at more factors than with all of d̂ kept by position (README,
//! "Robustness", "The push's timing"). The next rates are differenced from the exchange on
//! (the landing's impact changes them at once).

use crate::model::{DOF, TickTerms, all_finite, dot};

/// The observer's estimate and its memory of the last tick (see the module docs). `Copy`,
/// allocation-free; [`ModelObserver::default`] is the estimate 0 with no last tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModelObserver {
    /// d̂, N m, joints q1..q6.
    torque: [f64; DOF],
    /// ΔF_y, N.
    vertical: f64,
    /// The last tick's time (s), rates (rad/s), ω̇* (rad/s²) and the model's F_y of it (N).
    last: Option<([f64; DOF], [f64; DOF], f64, f64)>,
    /// The last observed tick's ∂x_p/∂q1, ∂x_p/∂q2 (m/rad; 0 before the first).
    pelvis: [f64; 2],
    /// After a relabelling, until the next tick maps it: the pelvis's horizontal force F_x (N)
    /// and the old chain's ∂x_p/∂q2 (m/rad).
    relabelled: Option<(f64, f64)>,
}

/// What the model misses, as the observer estimates it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModelError {
    /// The generalised force d̂ the model misses, N m, joints q1..q6 (added to f).
    pub torque: [f64; DOF],
    /// The vertical ground reaction ΔF_y the model misses, N (added to F_y).
    pub vertical: f64,
}

impl ModelObserver {
    /// The estimate.
    pub fn error(&self) -> ModelError {
        ModelError {
            torque: self.torque,
            vertical: self.vertical,
        }
    }

    /// Updates the estimate at a tick at `t` (s) with the measured rates `w` (rad/s), the
    /// model's terms at this tick (its mass matrix and task Jacobian) and the feet's measured
    /// total normal force `measured` (N, none without the sensor), time constant `tau` (s).
    /// After a relabelling the trunk's load is first mapped by this tick's Jacobian. A tick at
    /// the last tick's time or earlier, or non-finite input, leaves the estimate as it is.
    pub fn observe(
        &mut self,
        t: f64,
        w: &[f64; DOF],
        terms: &TickTerms,
        measured: Option<f64>,
        tau: f64,
    ) {
        let pelvis = [terms.jacobian[0][0], terms.jacobian[0][1]];
        if let Some((force, knee)) = self.relabelled.take() {
            self.torque = carry_trunk_load(&self.torque, force, knee, pelvis);
        }
        self.pelvis = pelvis;
        let mass = &terms.mass;
        let Some((rate, acceleration, then, vertical)) = self.last else {
            return;
        };
        let dt = t - then;
        if !(dt > 0.0) {
            return;
        }
        let k = dt / (tau + dt);
        let miss: [f64; DOF] = core::array::from_fn(|i| (w[i] - rate[i]) / dt - acceleration[i]);
        let torque: [f64; DOF] =
            core::array::from_fn(|i| self.torque[i] + k * dot(&mass[i], &miss));
        if all_finite(&torque) {
            self.torque = torque;
        }
        if let Some(f) = measured.map(|f| f - vertical).filter(|f| f.is_finite()) {
            self.vertical = f;
        }
    }

    /// `terms` corrected in place by the estimate: f + d̂, M_O0 − d̂_1, F_y0 + ΔF_y.
    #[inline(always)]
    pub fn correct(&self, terms: &mut TickTerms) {
        for (f, d) in terms.forces.iter_mut().zip(&self.torque) {
            *f += d;
        }
        terms.zmp.moment0 -= self.torque[0];
        terms.zmp.vertical0 += self.vertical;
    }

    /// Remembers the tick at `t` (s): the measured rates `w` (rad/s), the commanded ω̇* `dw`
    /// (rad/s²) and the model's own F_y of it, uncorrected, `vertical` (N).
    pub fn commanded(&mut self, t: f64, w: &[f64; DOF], dw: &[f64; DOF], vertical: f64) {
        self.last = Some((*w, *dw, t, vertical));
    }

    /// After a leg exchange: the trunk's load split off the estimate, to be mapped by the next
    /// tick's Jacobian, the rest kept by chain position (see the module docs); the next tick
    /// not differenced across the relabelling. Without an observed tick, or where the split is
    /// not finite, all of d̂ is kept by position.
    pub fn relabel(&mut self) {
        self.last = None;
        // d̂_1 = ∂x_p/∂q1 F_x + τ and d̂_3 = τ (the trunk row of J is (1, 1, 1, 0, 0, 0))
        let force = (self.torque[0] - self.torque[2]) / self.pelvis[0];
        self.relabelled = force.is_finite().then_some((force, self.pelvis[1]));
    }
}

/// `d` (N m, joints q1..q6) with the horizontal force `force` (N) at the pelvis moved from a
/// chain whose ∂x_p/∂q2 was `knee` (m/rad) to the chain of `pelvis` = (∂x_p/∂q1, ∂x_p/∂q2):
/// d' = J'ᵀ (F_x, 0, τ, 0, 0, 0) + d − Jᵀ (F_x, 0, τ, 0, 0, 0) with τ = d_3. The pelvis x
/// depends on q1 and q2 alone and the trunk angle is q1 + q2 + q3 (`TASK_COLUMNS`), so only
/// d_1 = ∂x_p/∂q1' F_x + τ and d_2 (by F_x times the change of ∂x_p/∂q2) change.
fn carry_trunk_load(d: &[f64; DOF], force: f64, knee: f64, pelvis: [f64; 2]) -> [f64; DOF] {
    let mut c = *d;
    c[0] = pelvis[0] * force + d[2];
    c[1] += (pelvis[1] - knee) * force;
    if all_finite(&c) { c } else { *d }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit-mass system (M = I, f = 0) with a constant missing force d: commanded ω̇* = 0
    /// and T = −d̂, the plant accelerates by d − d̂. The estimate follows the first-order
    /// low-pass in closed form, d̂_n = d (1 − (1 − k)^n): one time constant in, 1 − 1/e of it.
    #[test]
    fn a_constant_missing_force_is_estimated_as_a_first_order_lag() {
        let (dt, tau) = (1e-3, 0.05);
        let d = [3.0, -1.0, 0.5, 0.0, 2.0, -4.0];
        let mut unit = TickTerms::default();
        for (i, row) in unit.mass.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        let mut o = ModelObserver::default();
        let mut w = [0.0; DOF];
        o.commanded(0.0, &w, &[0.0; DOF], 0.0);
        let k = dt / (tau + dt);
        for n in 1..=200 {
            let a: [f64; DOF] = core::array::from_fn(|i| d[i] - o.error().torque[i]);
            for i in 0..DOF {
                w[i] += a[i] * dt;
            }
            let t = n as f64 * dt;
            o.observe(t, &w, &unit, None, tau);
            o.commanded(t, &w, &[0.0; DOF], 0.0);
            let share = 1.0 - (1.0 - k).powi(n);
            for i in 0..DOF {
                assert!(
                    (o.error().torque[i] - d[i] * share).abs() < 1e-9,
                    "tick {n}"
                );
            }
        }
        assert!((1.0 - (1.0 - k).powi(50) - (1.0 - (-1.0f64).exp())).abs() < 0.01);
    }

    /// The reaction's error is the measurement less the model's F_y of the last command, taken
    /// whole; a tick at the same time, non-finite rates or a relabelling change nothing.
    #[test]
    fn the_vertical_error_is_the_measurement_less_the_last_prediction() {
        let m = TickTerms {
            mass: [[1.0; DOF]; DOF],
            ..TickTerms::default()
        };
        let mut o = ModelObserver::default();
        o.observe(0.0, &[0.0; DOF], &m, Some(700.0), 0.05);
        assert_eq!(o.error(), ModelError::default(), "no last tick");
        o.commanded(0.0, &[0.0; DOF], &[0.0; DOF], 680.0);
        o.observe(0.001, &[0.0; DOF], &m, Some(700.0), 0.05);
        assert_eq!(o.error().vertical, 20.0);
        let before = o.error();
        o.commanded(0.001, &[0.0; DOF], &[0.0; DOF], 680.0);
        o.observe(0.001, &[1.0; DOF], &m, Some(1.0), 0.05);
        o.observe(0.002, &[f64::NAN; DOF], &m, Some(f64::NAN), 0.05);
        assert_eq!(o.error(), before);
        o.relabel();
        o.observe(0.003, &[5.0; DOF], &m, Some(0.0), 0.05);
        assert_eq!(o.error(), before);
    }

    /// The corrected terms: T = M ω̇ − f' is the model's torque less d̂, the ankle's moment
    /// about O follows its torque, F_y rises by ΔF_y; M and the other terms unchanged.
    #[test]
    fn the_corrected_terms_apply_the_estimate() {
        let mut terms = TickTerms {
            forces: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            ..TickTerms::default()
        };
        terms.zmp.moment0 = 10.0;
        terms.zmp.vertical0 = 600.0;
        let o = ModelObserver {
            torque: [0.5, -1.0, 0.0, 2.0, 0.0, 1.0],
            vertical: 25.0,
            ..ModelObserver::default()
        };
        let mut c = terms;
        o.correct(&mut c);
        assert_eq!(c.forces, [1.5, 1.0, 3.0, 6.0, 5.0, 7.0]);
        assert_eq!(c.zmp.moment0, 9.5);
        assert_eq!(c.zmp.vertical0, 625.0);
        assert_eq!(c.mass, terms.mass);
        assert_eq!(c.jacobian, terms.jacobian);
    }
}
