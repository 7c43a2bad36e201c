//! The delay predictor — an addition on the feedback path, not in the paper (whose controller
//! measures q and ω at the instant it acts).
//!
//! A robot's measurement arrives `d` ticks late (bus, filters, estimation). Eq. (1)'s torques
//! computed on that state act on the state now, and where the ZMP (constraint) block holds the
//! ZMP at the footprint's edge, the difference between the two states is ZMP beyond the edge.
//! The predictor carries the measured state over the `d` ticks it has missed with the
//! accelerations ω̇* the controller commanded in them (a Smith predictor on the controller's
//! own commands, as the state predictors of delay compensation do), each held over its tick:
//!
//! θ ← θ + ω Δt + ½ θ̈* Δt²,   ω ← ω + θ̈* Δt,
//!
//! per body in absolute angles θ_k = q_1 + … + q_k (the stance foot's angle 0), so that a leg
//! exchange ([`DelayPredictor::exchange`]) only reverses the bodies' order, as it relabels the
//! joints. Its error is the gap between the commanded accelerations and the robot's real ones
//! (model error, contact) integrated over the delay — second order in the delay, where the
//! delayed state's is first order. It needs no model.
//!
//! In a robot's loop it sits between the sensors (and [`crate::AngleFilter`]) and the tick:
//!
//! ```
//! use controller::{Controller, ControllerConfig, DOF, DelayPredictor, TaskParameters, standing_pose};
//! use controller::models::paper::Paper;
//!
//! let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.0 };
//! let controller = Controller::new(&Paper, ControllerConfig::default(), task, 0.0);
//! // the measurements arrive 3 ticks of 1 ms late
//! let mut predictor = DelayPredictor::new(3, 1e-3).expect("3 ticks fit");
//! let q = standing_pose(&Paper, [0.0, 0.88], 0.05, 0.0).expect("reachable");
//! let w = [0.0; DOF];
//! for k in 0..5 {
//!     let (q_now, w_now) = predictor.predict(&q, &w);
//!     let tick = controller.tick(k as f64 * 1e-3, &q_now, &w_now);
//!     predictor.commanded(&tick.zmp.dw);
//!     assert!(tick.torques.iter().all(|t| t.is_finite()));
//! }
//! // at a leg exchange, as the joints' labels change:
//! predictor.exchange();
//! ```

use crate::model::{DOF, absolute, all_finite, relative};

/// The longest delay a [`DelayPredictor`] carries the state over, ticks.
pub const MAX_PREDICTED_TICKS: usize = 100;

/// Bodies of the chain, stance foot first: the stance foot (angle 0 in its labelling) and the
/// six bodies of the joints.
const BODIES: usize = DOF + 1;

/// The delay predictor of the module docs. Allocation-free; its memory is
/// [`MAX_PREDICTED_TICKS`] commands.
#[derive(Debug, Clone, PartialEq)]
pub struct DelayPredictor {
    /// d, ticks.
    ticks: usize,
    /// The tick's period Δt, s.
    dt: f64,
    /// The last commands' absolute accelerations θ̈*_0..θ̈*_6 (rad/s²), in the labelling of
    /// now (stance foot first), a ring with its newest at `newest`.
    commands: [[f64; BODIES]; MAX_PREDICTED_TICKS],
    newest: usize,
    /// Commands kept (at most `ticks`): fewer after a start or a command that was not finite.
    kept: usize,
}

impl DelayPredictor {
    /// A predictor over `ticks` ticks of `dt` s; `None` when `ticks` > [`MAX_PREDICTED_TICKS`]
    /// or `dt` is not a positive finite number. `ticks = 0` passes the measurement unchanged.
    pub fn new(ticks: usize, dt: f64) -> Option<DelayPredictor> {
        (ticks <= MAX_PREDICTED_TICKS && dt > 0.0 && dt.is_finite()).then_some(DelayPredictor {
            ticks,
            dt,
            commands: [[0.0; BODIES]; MAX_PREDICTED_TICKS],
            newest: 0,
            kept: 0,
        })
    }

    /// The delay d it predicts over, ticks.
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    /// Remember the tick's commanded joint accelerations ω̇* (rad/s², q1..q6: the tick's
    /// `zmp.dw`, or, where the robot's actuators clip its torques, what they make of it,
    /// [`crate::applied_accelerations`]; without that, commands beyond the actuators would be
    /// carried into the prediction, and the controller's answer to it beyond them again). A
    /// command that is not finite empties the memory: the next predictions use only the
    /// commands after it (the measurement itself until there are any).
    pub fn commanded(&mut self, dw: &[f64; DOF]) {
        if self.ticks == 0 {
            return;
        }
        if !all_finite(dw) {
            self.kept = 0;
            return;
        }
        self.newest = (self.newest + 1) % self.ticks;
        let a = &mut self.commands[self.newest];
        // the stance foot's 0, then θ̈*_1..θ̈*_6
        a[0] = 0.0;
        a[1..].copy_from_slice(&absolute(dw));
        self.kept = (self.kept + 1).min(self.ticks);
    }

    /// At a leg exchange: the remembered commands relabelled (the chain's bodies in reverse
    /// order, the new stance foot first), as the measurement is.
    pub fn exchange(&mut self) {
        for a in self.commands[..self.ticks].iter_mut() {
            a.reverse();
        }
    }

    /// The state now, predicted from the measured `q` (rad) and `w` (rad/s), `d` ticks old, by
    /// the commands of the ticks since (those kept). The stance shank's q1 is its angle to the
    /// floor, as measured; q2..q6 the joint angles. Where the prediction is not finite (the
    /// input, or commands so large that it overflows) the measurement is returned.
    pub fn predict(&self, q: &[f64; DOF], w: &[f64; DOF]) -> ([f64; DOF], [f64; DOF]) {
        if self.kept == 0 {
            return (*q, *w);
        }
        // θ1..θ6 (the stance foot's angle is not measured: q1 is the shank's to the floor)
        let (mut angle, mut rate) = (absolute(q), absolute(w));
        let (dt, half_dt2) = (self.dt, 0.5 * self.dt * self.dt);
        // oldest first: the command of the tick the measurement was taken at, then the later
        let oldest = self.newest + self.ticks - (self.kept - 1);
        for j in 0..self.kept {
            let a = &self.commands[(oldest + j) % self.ticks];
            for k in 0..DOF {
                angle[k] += rate[k] * dt + a[k + 1] * half_dt2;
                rate[k] += a[k + 1] * dt;
            }
        }
        // back to joint coordinates, q1 the shank's angle to the floor
        let predicted = (relative(&angle), relative(&rate));
        // commands so large that the prediction overflows: the measurement, not ±∞
        if all_finite(&predicted.0) && all_finite(&predicted.1) {
            predicted
        } else {
            (*q, *w)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A joint state carried over one tick of `dt` with the accelerations `dw` held: the
    /// joint-coordinate form of the predictor's update (the oracle works on q, not on θ).
    fn held(q: &mut [f64; DOF], w: &mut [f64; DOF], dw: &[f64; DOF], dt: f64) {
        for k in 0..DOF {
            q[k] += w[k] * dt + 0.5 * dw[k] * dt * dt;
            w[k] += dw[k] * dt;
        }
    }

    /// Accelerations that differ from tick to tick and joint to joint, rad/s².
    fn command(tick: usize) -> [f64; DOF] {
        core::array::from_fn(|k| 40.0 * libm::sin(0.7 * tick as f64 + 1.3 * k as f64))
    }

    /// Where the robot does what was commanded (accelerations held over each tick), the state
    /// `d` ticks old carried over the last `d` commands is the state now, for every d, and
    /// before `d` commands are known the ones there are carry it (the rest of the way missing).
    #[test]
    fn the_delayed_state_is_carried_to_now_by_the_commands_since() {
        let dt = 1e-3;
        for d in [1, 2, 5, 20, MAX_PREDICTED_TICKS] {
            let mut predictor = DelayPredictor::new(d, dt).unwrap();
            let mut states = std::vec![(
                [0.1, 0.4, -0.3, 0.2, -0.5, 0.05],
                [0.5, -1.0, 0.3, 2.0, -3.0, 1.0]
            )];
            for tick in 0..3 * d {
                let (mut q, mut w) = states[tick];
                held(&mut q, &mut w, &command(tick), dt);
                states.push((q, w));
                predictor.commanded(&command(tick));
                let now = tick + 1;
                let measured = states[now.saturating_sub(d)];
                let (q, w) = predictor.predict(&measured.0, &measured.1);
                // with fewer than d commands the measurement is the first state, carried
                // over the commands there are: the state now
                for k in 0..DOF {
                    let (eq, ew) = (q[k] - states[now].0[k], w[k] - states[now].1[k]);
                    assert!(
                        eq.abs() < 1e-12 && ew.abs() < 1e-10,
                        "d {d} tick {now} joint {k}: {eq} {ew}"
                    );
                }
            }
        }
    }

    /// At a leg exchange the joints are relabelled — the chain's bodies in reverse order, q1 the
    /// new stance shank's angle to the floor — and the measurement taken before it arrives in
    /// the new labels; the remembered commands, relabelled too, still carry it to now.
    #[test]
    fn a_leg_exchange_relabels_the_remembered_commands() {
        let (dt, d) = (1e-3, 4);
        // the bodies' absolute angles θ0..θ6 (the stance foot's first) and rates, stance A
        let relabel = |theta: &[f64; DOF + 1]| -> [f64; DOF] {
            let mut b = *theta;
            b.reverse();
            core::array::from_fn(|k| b[k + 1] - if k == 0 { 0.0 } else { b[k] })
        };
        let absolute = |q: &[f64; DOF]| -> [f64; DOF + 1] {
            let mut a = [0.0; DOF + 1];
            for k in 0..DOF {
                a[k + 1] = a[k] + q[k];
            }
            a
        };
        let mut predictor = DelayPredictor::new(d, dt).unwrap();
        let (mut q, mut w) = (
            [0.2, 0.3, -0.4, 0.1, -0.6, 0.3],
            [0.4, -0.8, 0.2, 1.5, -2.0, 0.7],
        );
        let (q_then, w_then) = (q, w);
        // two ticks before the exchange, two after (the swing foot's absolute acceleration is
        // the new stance foot's: it only moves the dropped foot angle)
        for tick in 0..2 {
            predictor.commanded(&command(tick));
            held(&mut q, &mut w, &command(tick), dt);
        }
        predictor.exchange();
        let (mut qb, mut wb) = (relabel(&absolute(&q)), relabel(&absolute(&w)));
        for tick in 2..4 {
            // a command in the new labels, and its absolute accelerations in the old order
            let c = command(tick);
            predictor.commanded(&c);
            held(&mut qb, &mut wb, &c, dt);
        }
        let (q_now, w_now) =
            predictor.predict(&relabel(&absolute(&q_then)), &relabel(&absolute(&w_then)));
        for k in 0..DOF {
            assert!(
                (q_now[k] - qb[k]).abs() < 1e-12,
                "q{}: {} vs {}",
                k + 1,
                q_now[k],
                qb[k]
            );
            assert!(
                (w_now[k] - wb[k]).abs() < 1e-10,
                "w{}: {} vs {}",
                k + 1,
                w_now[k],
                wb[k]
            );
        }
    }

    /// No delay, a bad period or too long a delay: nothing to predict or no predictor; a
    /// command that is not finite is forgotten with all before it, and the measurement passes.
    #[test]
    fn bad_input_is_refused_or_forgotten() {
        assert!(DelayPredictor::new(MAX_PREDICTED_TICKS + 1, 1e-3).is_none());
        for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            assert!(DelayPredictor::new(2, dt).is_none(), "{dt}");
        }
        let (q, w) = ([0.1; DOF], [0.2; DOF]);
        let mut none = DelayPredictor::new(0, 1e-3).unwrap();
        none.commanded(&[1.0; DOF]);
        assert_eq!(none.predict(&q, &w), (q, w));
        let mut p = DelayPredictor::new(3, 1e-3).unwrap();
        p.commanded(&[1.0; DOF]);
        assert_ne!(p.predict(&q, &w), (q, w));
        p.commanded(&[f64::NAN; DOF]);
        assert_eq!(p.predict(&q, &w), (q, w));
        let (nq, nw) = p.predict(&[f64::NAN; DOF], &w);
        assert!(nq[0].is_nan() && nw == w);
        p.commanded(&[1e308; DOF]);
        p.commanded(&[1e308; DOF]);
        assert_eq!(p.predict(&q, &w), (q, w));
    }
}
