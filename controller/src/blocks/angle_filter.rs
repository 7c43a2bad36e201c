//! The angle filter — an addition on the feedback path, not in the paper (whose controller
//! measures q and ω exactly).
//!
//! The torques of eq. (1) are computed at the measured angles, and the robot's ZMP moves with
//! every angle through gravity's lever arms: with the ZMP held at the footprint's edge by the
//! ZMP (constraint) block, the angle noise of an IMU and of joint encoders is ZMP beyond the
//! edge. The filter is the complementary filter of attitude estimation: the estimate q̂ is
//! carried over the tick by the measured rates (the trapezoidal rule) and pulled towards the
//! measured angles q_m with time constant τ,
//!
//! q⁻ = q̂ + ½ (ω_last + ω) Δt,   q̂ ← q⁻ + k (q_m − q⁻),   k = Δt / (τ + Δt).
//!
//! For white angle noise of standard deviation σ the estimate's is σ √(k / (2 − k)); rate noise
//! σ_ω adds about σ_ω Δt / √(2k), a rate bias b an offset b τ. It needs no model: the commanded
//! ω̇* is not what a robot on a compliant floor does (a filter predicting the rates with it
//! biased them there; README, "Robustness"). The rates pass unchanged.
//!
//! A leg exchange relabels the joints ([`AngleFilter::reset`]): the estimate starts again from
//! the next measurement, with the gain 1/(n + 1) of the n-th measurement since (the mean of
//! the measurements' offsets from the rates' path, a Kalman filter's start from an unknown
//! angle) until it falls to k.
//!
//! In a robot's loop it sits between the sensors and the tick:
//!
//! ```
//! use controller::{AngleFilter, Controller, ControllerConfig, DOF, TaskParameters, standing_pose};
//! use controller::models::paper::Paper;
//!
//! let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.0 };
//! let controller = Controller::new(&Paper, ControllerConfig::default(), task, 0.0);
//! let mut filter = AngleFilter::new(0.05);
//! let (dt, w) = (1e-3, [0.0; DOF]);
//! let q = standing_pose(&Paper, [0.0, 0.88], 0.05, 0.0).expect("reachable");
//! for k in 0..3 {
//!     // an encoder's and an IMU's reading: the pose with noise
//!     let measured: [f64; DOF] = core::array::from_fn(|i| q[i] + 1e-3 * ((k + i) % 3) as f64);
//!     let tick = controller.tick(k as f64 * dt, &filter.filter(dt, &measured, &w), &w);
//!     assert!(tick.torques.iter().all(|t| t.is_finite()));
//! }
//! // at a leg exchange (the step's end), with the labels of the joints:
//! filter.reset();
//! ```

use crate::model::{DOF, all_finite};

/// The complementary angle filter of the module docs. `Copy`, allocation-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleFilter {
    /// τ, s.
    time_constant: f64,
    /// q̂ (rad) and the rates it was last carried with (rad/s); `None` after a reset.
    last: Option<([f64; DOF], [f64; DOF])>,
    /// Measurements since the reset (saturating).
    samples: u32,
}

impl AngleFilter {
    /// The filter of time constant `time_constant` τ (s; 0, negative or not finite: the
    /// measured angles pass unchanged).
    pub fn new(time_constant: f64) -> AngleFilter {
        AngleFilter {
            time_constant,
            last: None,
            samples: 0,
        }
    }

    /// Its time constant τ, s.
    pub fn time_constant(&self) -> f64 {
        self.time_constant
    }

    /// Forget the estimate: the next measurement is taken as it is (at a leg exchange, where
    /// the joints' labels change).
    pub fn reset(&mut self) {
        self.last = None;
        self.samples = 0;
    }

    /// The estimate q̂ (rad) after the measurement `q` (rad), `w` (rad/s), `dt` (s) after the
    /// last one. A measurement that is not finite, a `dt` that is not > 0 and an estimate gone
    /// non-finite restart the filter from `q`.
    pub fn filter(&mut self, dt: f64, q: &[f64; DOF], w: &[f64; DOF]) -> [f64; DOF] {
        let k = self.gain(dt);
        let estimate = match self.last {
            Some((last, rates)) if k < 1.0 && all_finite(q) && all_finite(w) => {
                let mut out = [0.0; DOF];
                for i in 0..DOF {
                    let predicted = last[i] + 0.5 * (rates[i] + w[i]) * dt;
                    out[i] = predicted + k * (q[i] - predicted);
                }
                Some(out).filter(all_finite)
            }
            _ => None,
        };
        if estimate.is_none() {
            self.samples = 0;
        }
        let out = estimate.unwrap_or(*q);
        self.last = Some((out, *w));
        self.samples = self.samples.saturating_add(1);
        out
    }

    /// k of the next measurement, 1 on the first after a reset, after `dt` (s).
    fn gain(&self, dt: f64) -> f64 {
        let steady = dt / (self.time_constant + dt);
        // NaN (a bad τ or dt) and k ≥ 1 fall through to 1: the measurement itself
        let start = 1.0 / (f64::from(self.samples) + 1.0);
        if steady > 0.0 && steady < 1.0 && dt > 0.0 {
            steady.max(start)
        } else {
            1.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blocks::test_signals::{Normal, swing};

    /// The test's motion: a swinging leg, amplitude 0.4.
    fn motion(t: f64) -> ([f64; DOF], [f64; DOF]) {
        swing(t, 0.4)
    }

    /// With exact rates and white angle noise σ the estimate's error has the standard deviation
    /// σ √(k / (2 − k)) of a first-order low-pass of gain k (within 5 % over 60 000 samples),
    /// and no bias: the rates carry the motion, the noise is averaged.
    #[test]
    fn white_angle_noise_is_cut_to_the_low_pass_share() {
        let (dt, tau, sigma) = (1e-3, 0.05, 2e-3);
        let mut filter = AngleFilter::new(tau);
        let mut noise = Normal(3);
        let (mut sum, mut sum2, mut n) = (0.0, 0.0, 0.0);
        for step in 0..10_001 {
            let t = step as f64 * dt;
            let (q, w) = motion(t);
            let measured: [f64; DOF] = core::array::from_fn(|i| q[i] + sigma * noise.next());
            let estimate = filter.filter(dt, &measured, &w);
            if step > 1_000 {
                for i in 0..DOF {
                    let e = estimate[i] - q[i];
                    (sum, sum2, n) = (sum + e, sum2 + e * e, n + 1.0);
                }
            }
        }
        let k = dt / (tau + dt);
        let expected = sigma * libm::sqrt(k / (2.0 - k));
        let (mean, std) = (sum / n, libm::sqrt(sum2 / n - (sum / n) * (sum / n)));
        assert!((std / expected - 1.0).abs() < 0.05, "{std} vs {expected}");
        assert!(mean.abs() < 0.1 * expected, "bias {mean}");
    }

    /// Without noise the estimate does not lag the motion: its error stays below the
    /// trapezoidal rule's per tick, Δt³ max|q⃛| / 12, divided by the share k it is corrected
    /// by; and the first measurement after a reset is taken as it is.
    #[test]
    fn exact_measurements_are_followed_and_a_reset_restarts_from_the_measurement() {
        let (dt, tau) = (1e-3, 0.05);
        let mut filter = AngleFilter::new(tau);
        let mut worst: f64 = 0.0;
        for step in 0..3_000 {
            let (q, w) = motion(step as f64 * dt);
            let estimate = filter.filter(dt, &q, &w);
            worst = (0..DOF).fold(worst, |m, i| m.max((estimate[i] - q[i]).abs()));
        }
        let jerk = 0.4 * libm::pow(core::f64::consts::TAU * 1.5, 3.0);
        let bound = dt * dt * dt * jerk / 12.0 / (dt / (tau + dt));
        assert!(worst < bound, "{worst} vs {bound}");
        assert!(
            worst > 0.5 * bound,
            "{worst}: the bound is the error's size"
        );
        // a leg exchange: the labels change, the angles jump
        filter.reset();
        let jumped = [0.3; DOF];
        assert_eq!(filter.filter(dt, &jumped, &[0.0; DOF]), jumped);
        // the second measurement weighs ½: the mean of the two offsets
        let next = [0.31; DOF];
        let e = filter.filter(dt, &next, &[0.0; DOF]);
        assert!((e[0] - 0.305).abs() < 1e-15, "{}", e[0]);
    }

    /// Bad input restarts the filter instead of poisoning it: a NaN measurement is passed on
    /// once, the next finite one taken as it is; τ = 0 and a bad dt pass the measurement.
    #[test]
    fn non_finite_input_restarts_the_filter() {
        let dt = 1e-3;
        let mut filter = AngleFilter::new(0.05);
        filter.filter(dt, &[0.1; DOF], &[0.0; DOF]);
        let bad = filter.filter(dt, &[f64::NAN; DOF], &[0.0; DOF]);
        assert!(bad[0].is_nan());
        assert_eq!(filter.filter(dt, &[0.2; DOF], &[0.0; DOF]), [0.2; DOF]);
        let mut off = AngleFilter::new(0.0);
        off.filter(dt, &[0.1; DOF], &[0.0; DOF]);
        assert_eq!(off.filter(dt, &[0.2; DOF], &[0.0; DOF]), [0.2; DOF]);
        let mut f = AngleFilter::new(0.05);
        f.filter(dt, &[0.1; DOF], &[0.0; DOF]);
        for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(f.filter(dt, &[0.2; DOF], &[0.0; DOF]), [0.2; DOF], "{dt}");
        }
        let mut nan_tau = AngleFilter::new(f64::NAN);
        nan_tau.filter(dt, &[0.1; DOF], &[0.0; DOF]);
        assert_eq!(nan_tau.filter(dt, &[0.2; DOF], &[0.0; DOF]), [0.2; DOF]);
    }
}
