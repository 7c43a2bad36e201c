//! The rate filter — an addition on the feedback path, not in the paper (whose controller
//! measures ω exactly).
//!
//! Joint rates are differenced encoder angles or gyro readings, both noisy, and the tick feeds
//! them straight into eq. (5)'s damping, the ZMP plane's velocity terms and the model-error
//! observer: 0.01 rad/s of rate noise tips the paper's experiment over the toe. The filter is
//! the critically damped alpha–beta (fading-memory) tracker of the rates, whose prediction over
//! a tick is carried by the accelerations the controller commanded in it, ω̇*, plus an
//! estimated offset b̂ — the acceleration the commands miss (model error, a compliant floor):
//!
//! ω⁻ = ω̂ + (ω̇* + b̂) Δt,   r = ω_m − ω⁻,   ω̂ ← ω⁻ + α r,   b̂ ← b̂ + (β / Δt) r,
//!
//! α = 1 − θ², β = (1 − θ)², θ = τ / (τ + Δt). With the offset a constant model error leaves
//! no bias (a first-order filter on ω̇* alone lags by τ times it); white rate noise of standard
//! deviation σ is cut to σ √((1 − θ)(1 + 4θ + 5θ²) / (1 + θ)³) (0.28 σ at τ = 15 ms, 1 kHz).
//! A leg exchange relabels the joints ([`RateFilter::reset`]): the next measurement is taken
//! as it is, and the offset starts from 0. So is a measurement whose residual |r| exceeds
//! [`RATE_JUMP`] on some joint: a jump that neither noise nor a model error explains (an
//! impact of the landing foot, the start of a push), after which the estimate would lag.
//!
//! In a robot's loop it sits after the sensors (and a [`crate::DelayPredictor`]), and hears
//! every tick's command:
//!
//! ```
//! use controller::{Controller, ControllerConfig, DOF, RateFilter, TaskParameters, standing_pose};
//! use controller::models::paper::Paper;
//!
//! let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.0 };
//! let controller = Controller::new(&Paper, ControllerConfig::default(), task, 0.0);
//! let mut rates = RateFilter::new(0.015);
//! let q = standing_pose(&Paper, [0.0, 0.88], 0.05, 0.0).expect("reachable");
//! for k in 0..3 {
//!     // a gyro's and the encoders' rates: at rest, with noise
//!     let measured: [f64; DOF] = core::array::from_fn(|i| 0.01 * ((k + i) % 3) as f64 - 0.01);
//!     let w = rates.filter(1e-3, &measured);
//!     let tick = controller.tick(k as f64 * 1e-3, &q, &w);
//!     rates.commanded(&tick.zmp.dw);
//!     assert!(tick.torques.iter().all(|t| t.is_finite()));
//! }
//! // at a leg exchange (the step's end), with the labels of the joints:
//! rates.reset();
//! ```

use crate::model::{DOF, all_finite};

/// The residual |ω_m − ω⁻| beyond which a [`RateFilter`] restarts from the measurement,
/// rad/s: 1000 rad/s² unexplained over a 1 ms tick, 20 standard deviations of 0.05 rad/s of
/// rate noise (a noisier sensor restarts the filter more often). Chosen on the contact plant's
/// noisy runs (README, "Robustness": 0.5 and 2 rad/s did about as well, no jump rule worse).
pub const RATE_JUMP: f64 = 1.0;

/// The rate filter of the module docs. `Copy`, allocation-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateFilter {
    /// τ, s.
    time_constant: f64,
    /// ω̂, rad/s; `None` after a reset.
    estimate: Option<[f64; DOF]>,
    /// b̂, rad/s².
    offset: [f64; DOF],
    /// The accelerations commanded since the last measurement, rad/s².
    command: Option<[f64; DOF]>,
}

impl RateFilter {
    /// The filter of time constant `time_constant` τ (s; 0, negative or not finite: the
    /// measured rates pass unchanged).
    pub fn new(time_constant: f64) -> RateFilter {
        RateFilter {
            time_constant,
            estimate: None,
            offset: [0.0; DOF],
            command: None,
        }
    }

    /// Forget the estimate and the offset: the next measurement is taken as it is (at a leg
    /// exchange, where the joints' labels change).
    pub fn reset(&mut self) {
        self.estimate = None;
        self.offset = [0.0; DOF];
        self.command = None;
    }

    /// The accelerations (rad/s², q1..q6) the tick just computed commands until the next
    /// measurement: its ω̇* (`zmp.dw`), or what the robot's actuators make of it
    /// ([`crate::applied_accelerations`]). Not finite: forgotten (the next measurement is
    /// taken as it is).
    pub fn commanded(&mut self, dw: &[f64; DOF]) {
        self.command = all_finite(dw).then_some(*dw);
    }

    /// The estimate ω̂ (rad/s) after the measurement `w` (rad/s), `dt` (s) after the last one.
    /// The measurement is taken as it is, and the filter restarts from it, without a command
    /// since the last measurement, after a reset, on a measurement that is not finite or jumps
    /// by more than [`RATE_JUMP`], and where `dt` or τ is not positive.
    pub fn filter(&mut self, dt: f64, w: &[f64; DOF]) -> [f64; DOF] {
        let theta = self.time_constant / (self.time_constant + dt);
        let command = self.command.take();
        let estimate = match (self.estimate, command) {
            (Some(last), Some(a)) if theta > 0.0 && theta < 1.0 && dt > 0.0 && all_finite(w) => {
                let (alpha, beta) = (1.0 - theta * theta, (1.0 - theta) * (1.0 - theta));
                let mut out = [0.0; DOF];
                let mut offset = self.offset;
                let mut jump = false;
                for i in 0..DOF {
                    let predicted = last[i] + (a[i] + offset[i]) * dt;
                    let residual = w[i] - predicted;
                    jump |= !(residual.abs() <= RATE_JUMP);
                    offset[i] += beta / dt * residual;
                    out[i] = predicted + alpha * residual;
                }
                Some((out, offset)).filter(|(o, b)| !jump && all_finite(o) && all_finite(b))
            }
            _ => None,
        };
        let (out, offset) = estimate.unwrap_or((*w, [0.0; DOF]));
        self.estimate = Some(out);
        self.offset = offset;
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blocks::test_signals::{Normal, swing};

    /// The test's motion: a swinging leg, amplitude 2.0.
    fn motion(t: f64) -> ([f64; DOF], [f64; DOF]) {
        swing(t, 2.0)
    }

    /// With the accelerations commanded exactly and white rate noise σ, the estimate's error
    /// has the standard deviation of the critically damped alpha–beta filter,
    /// σ √((1 − θ)(1 + 4θ + 5θ²) / (1 + θ)³) (Brookner, *Tracking and Kalman filtering made
    /// easy*, the fading-memory filter of degree 1; within 5 % over 60 000 samples), no bias.
    #[test]
    fn white_rate_noise_is_cut_to_the_fading_memory_share() {
        let (dt, tau, sigma) = (1e-3, 0.015, 0.02);
        let mut filter = RateFilter::new(tau);
        let mut noise = Normal(5);
        let (mut sum, mut sum2, mut n) = (0.0, 0.0, 0.0);
        for step in 0..10_001 {
            let t = step as f64 * dt;
            let (w, _) = motion(t);
            let measured: [f64; DOF] = core::array::from_fn(|i| w[i] + sigma * noise.next());
            let estimate = filter.filter(dt, &measured);
            // the acceleration held over the next tick: the mean over it, exactly
            let (w_next, _) = motion(t + dt);
            filter.commanded(&core::array::from_fn(|i| (w_next[i] - w[i]) / dt));
            if step > 1_000 {
                for i in 0..DOF {
                    let e = estimate[i] - w[i];
                    (sum, sum2, n) = (sum + e, sum2 + e * e, n + 1.0);
                }
            }
        }
        let theta = tau / (tau + dt);
        let share =
            (1.0 - theta) * (1.0 + 4.0 * theta + 5.0 * theta * theta) / libm::pow(1.0 + theta, 3.0);
        let expected = sigma * libm::sqrt(share);
        let (mean, std) = (sum / n, libm::sqrt(sum2 / n - (sum / n) * (sum / n)));
        assert!((std / expected - 1.0).abs() < 0.05, "{std} vs {expected}");
        assert!(mean.abs() < 0.1 * expected, "bias {mean}");
    }

    /// Commands that miss the robot's accelerations by a constant (a model error): the offset
    /// takes it up, and without noise the estimate follows the rates to 1e-9 rad/s once
    /// settled (a first-order filter on the commands alone would lag by τ times the miss).
    #[test]
    fn a_constant_acceleration_miss_leaves_no_bias() {
        let (dt, tau) = (1e-3, 0.015);
        let miss = [3.0, -2.0, 0.5, 8.0, -6.0, 1.0];
        let mut filter = RateFilter::new(tau);
        let mut worst: f64 = 0.0;
        for step in 0..3_000 {
            let t = step as f64 * dt;
            let (w, _) = motion(t);
            let estimate = filter.filter(dt, &w);
            let (w_next, _) = motion(t + dt);
            filter.commanded(&core::array::from_fn(|i| (w_next[i] - w[i]) / dt - miss[i]));
            if step > 2_000 {
                worst = (0..DOF).fold(worst, |m, i| m.max((estimate[i] - w[i]).abs()));
            }
        }
        assert!(worst < 1e-9, "{worst}");
    }

    /// A reset, a missing command, bad input, a jump and τ = 0 take the measurement as it is;
    /// the filter is not poisoned by a NaN.
    #[test]
    fn a_reset_or_bad_input_restarts_from_the_measurement() {
        let dt = 1e-3;
        let mut f = RateFilter::new(0.015);
        f.filter(dt, &[0.1; DOF]);
        f.commanded(&[0.0; DOF]);
        let filtered = f.filter(dt, &[0.2; DOF]);
        assert!(filtered[0] > 0.1 && filtered[0] < 0.2, "{filtered:?}");
        // no command since: the measurement
        assert_eq!(f.filter(dt, &[0.3; DOF]), [0.3; DOF]);
        f.commanded(&[0.0; DOF]);
        f.reset();
        assert_eq!(f.filter(dt, &[0.5; DOF]), [0.5; DOF]);
        f.commanded(&[f64::NAN; DOF]);
        assert_eq!(f.filter(dt, &[0.6; DOF]), [0.6; DOF]);
        f.commanded(&[0.0; DOF]);
        assert!(f.filter(dt, &[f64::NAN; DOF])[0].is_nan());
        f.commanded(&[0.0; DOF]);
        assert_eq!(f.filter(dt, &[0.7; DOF]), [0.7; DOF]);
        // a jump beyond RATE_JUMP on one joint: the measurement, the offset forgotten
        f.commanded(&[0.0; DOF]);
        let mut jumped = [0.7; DOF];
        jumped[3] += 1.5 * RATE_JUMP;
        assert_eq!(f.filter(dt, &jumped), jumped);
        // filtered from there on: the next measurement 0.1 higher weighs α
        f.commanded(&[0.0; DOF]);
        let next: [f64; DOF] = core::array::from_fn(|i| jumped[i] + 0.1);
        let after = f.filter(dt, &next);
        assert!(after[3] > jumped[3] && after[3] < next[3], "{after:?}");
        for dt in [0.0, -1.0, f64::NAN] {
            f.commanded(&[0.0; DOF]);
            assert_eq!(f.filter(dt, &[0.8; DOF]), [0.8; DOF], "{dt}");
        }
        let mut off = RateFilter::new(0.0);
        off.filter(dt, &[0.1; DOF]);
        off.commanded(&[0.0; DOF]);
        assert_eq!(off.filter(dt, &[0.2; DOF]), [0.2; DOF]);
    }
}
