//! What the robot's sensors give the controller: the bodies' angles and rates as an IMU and
//! joint encoders measure them, `delay` ticks old and with Gaussian noise (seeded, so a run
//! repeats exactly). The controller's measured q1 is the stance shank's angle to the floor and
//! q_k = θ_k − θ_(k−1) the joint angles, as on the contact plant.
//!
//! The history is kept per body (foot A, shank A, …, foot B: the bodies, not the labels), so a
//! delayed measurement taken before a leg exchange is read in the labelling after it — as a
//! robot's software relabels its sensors when it changes the stance leg. Memory is bounded:
//! at most [`MAX_DELAY`] + 1 states.
//!
//! The controller's side filters the angles it is given ([`controller::AngleFilter`], time
//! constant `angle_filter`, restarted at every leg exchange) and carries the filtered state
//! over `prediction` ticks with its own commands ([`controller::DelayPredictor`], relabelled
//! at every leg exchange), then filters the rates with those commands
//! ([`controller::RateFilter`], time constant `rate_filter`, restarted at every leg exchange);
//! a perfect sensor has nothing to filter or predict and the controller sees the plant's state
//! itself.

use controller::{
    AngleFilter, DOF, DelayPredictor, MAX_PREDICTED_TICKS, RateFilter, applied_accelerations,
};

/// The longest delay, ticks (the longest the controller's predictor carries the state over).
pub const MAX_DELAY: usize = MAX_PREDICTED_TICKS;

/// The default time constant of the controller's angle filter, s.
pub const ANGLE_FILTER: f64 = 0.05;

/// The default time constant of the controller's rate filter, s.
pub const RATE_FILTER: f64 = 0.015;

/// The sensors' imperfections (a scenario's `[sensor]`) and the controller's filter of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorSettings {
    /// Standard deviation of the noise on every angle, rad.
    pub angle_noise: f64,
    /// Standard deviation of the noise on every rate, rad/s.
    pub rate_noise: f64,
    /// Age of the measurement, ticks (≤ [`MAX_DELAY`]).
    pub delay: usize,
    /// Seed of the noise.
    pub seed: u64,
    /// Whether the feet's normal forces are measured (force sensors in the soles), exactly and
    /// without delay, and passed to [`controller::Controller::set_foot_loads`]: the contact
    /// plant's at the tick, the rigid-foot plant's welded stance foot's vertical reaction over
    /// the last tick (the other foot carries nothing; none right after a leg exchange).
    pub foot_force: bool,
    /// Time constant τ of the controller's [`AngleFilter`] on the measured angles, s (0: the
    /// measurement as it is).
    pub angle_filter: f64,
    /// Ticks the controller's [`DelayPredictor`] carries the filtered measurement over with
    /// its commands (≤ [`MAX_DELAY`]; 0: none). A scenario's default is `delay`.
    pub prediction: usize,
    /// Time constant τ of the controller's [`RateFilter`] on the measured rates, s (0: the
    /// measurement as it is).
    pub rate_filter: f64,
}

impl Default for SensorSettings {
    /// A perfect sensor, no foot force sensors, the angle filter's τ = [`ANGLE_FILTER`], the
    /// rate filter's [`RATE_FILTER`], no prediction, the noise's seed 1 (a scenario file's
    /// default).
    fn default() -> Self {
        SensorSettings {
            angle_noise: 0.0,
            rate_noise: 0.0,
            delay: 0,
            seed: 1,
            foot_force: false,
            angle_filter: ANGLE_FILTER,
            prediction: 0,
            rate_filter: RATE_FILTER,
        }
    }
}

impl SensorSettings {
    /// Whether the controller sees the plant's state as it is.
    pub fn is_perfect(&self) -> bool {
        self.angle_noise == 0.0 && self.rate_noise == 0.0 && self.delay == 0
    }
}

/// The bodies' absolute angles and rates, in body order (foot A … foot B), rad and rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Bodies {
    angle: [f64; DOF + 1],
    rate: [f64; DOF + 1],
}

/// The sensors of one run.
#[derive(Debug, Clone)]
pub struct Sensor {
    settings: SensorSettings,
    history: [Bodies; MAX_DELAY + 1],
    /// Index of the newest entry.
    newest: usize,
    /// Entries written so far (saturating at the history's length).
    written: usize,
    rng: u64,
    /// The controller's angle filter and its period (s).
    filter: AngleFilter,
    period: f64,
    /// The controller's delay predictor (none: nothing to predict over, or a bad period).
    predictor: Option<DelayPredictor>,
    /// The controller's rate filter.
    rates: RateFilter,
    /// The stance labelling of the last measurement (the filter restarts when it changes).
    stance: Option<u8>,
}

impl Sensor {
    /// Sensors with `settings` (the delay and the prediction clipped to [`MAX_DELAY`]) read
    /// every `period` s (> 0; otherwise nothing is predicted).
    pub fn new(settings: SensorSettings, period: f64) -> Sensor {
        let prediction = settings.prediction.min(MAX_DELAY);
        Sensor {
            settings: SensorSettings {
                delay: settings.delay.min(MAX_DELAY),
                prediction,
                ..settings
            },
            history: [Bodies::default(); MAX_DELAY + 1],
            newest: 0,
            written: 0,
            rng: settings.seed ^ 0x9E37_79B9_7F4A_7C15,
            filter: AngleFilter::new(settings.angle_filter),
            period,
            predictor: DelayPredictor::new(prediction, period).filter(|p| p.ticks() > 0),
            rates: RateFilter::new(settings.rate_filter),
            stance: None,
        }
    }

    /// The tick just measured, for the controller's delay predictor and rate filter: its ω̇*
    /// (`dw`, rad/s²) and how much the torques the robot applies differ from those of ω̇*
    /// (`torque_change`, N m), answered by the model's mass matrix there (`mass`, evaluated
    /// only when they differ; [`applied_accelerations`]).
    pub fn applied(
        &mut self,
        dw: &[f64; DOF],
        torque_change: &[f64; DOF],
        mass: impl FnOnce() -> [[f64; DOF]; DOF],
    ) {
        let accelerations = if torque_change.iter().all(|&t| t == 0.0) {
            Some(*dw)
        } else {
            applied_accelerations(&mass(), dw, torque_change)
        };
        // none (M not positive definite): the predictor's memory emptied by a command that is
        // not finite, the rate filter's next measurement taken as it is
        let a = accelerations.unwrap_or([f64::NAN; DOF]);
        if let Some(predictor) = self.predictor.as_mut() {
            predictor.commanded(&a);
        }
        self.rates.commanded(&a);
    }

    /// Takes the plant's bodies at this tick — absolute angles `angle` θ0..θ6 and rates `rate`
    /// in the labelling of stance foot `stance` (0: foot A, 1: foot B) — and returns what the
    /// controller measures in that labelling: the state `delay` ticks old (the oldest kept
    /// before that), with noise, the angles through the controller's filter, carried over
    /// `prediction` ticks by the controller's predictor, the rates through its rate filter.
    pub fn measure(
        &mut self,
        stance: u8,
        angle: &[f64; DOF + 1],
        rate: &[f64; DOF + 1],
    ) -> ([f64; DOF], [f64; DOF]) {
        self.newest = (self.newest + 1) % self.history.len();
        self.history[self.newest] = Bodies {
            angle: in_body_order(stance, angle),
            rate: in_body_order(stance, rate),
        };
        self.written = (self.written + 1).min(self.history.len());
        let age = self.settings.delay.min(self.written - 1);
        let seen = self.history[(self.newest + self.history.len() - age) % self.history.len()];
        let (theta, omega) = (
            in_body_order(stance, &seen.angle),
            in_body_order(stance, &seen.rate),
        );
        let mut q = [0.0; DOF];
        let mut w = [0.0; DOF];
        for k in 0..DOF {
            // q1: the shank's angle to the floor; then joint angles
            let (prev, prev_rate) = if k == 0 {
                (0.0, 0.0)
            } else {
                (theta[k], omega[k])
            };
            q[k] = theta[k + 1] - prev + self.settings.angle_noise * self.normal();
            w[k] = omega[k + 1] - prev_rate + self.settings.rate_noise * self.normal();
        }
        if self.stance != Some(stance) {
            self.filter.reset();
            self.rates.reset();
            if let (Some(predictor), Some(_)) = (self.predictor.as_mut(), self.stance) {
                predictor.exchange();
            }
            self.stance = Some(stance);
        }
        let q = self.filter.filter(self.period, &q, &w);
        let (q, w) = match &self.predictor {
            Some(predictor) => predictor.predict(&q, &w),
            None => (q, w),
        };
        (q, self.rates.filter(self.period, &w))
    }

    /// A standard normal number (Box–Muller on two splitmix64 uniforms).
    fn normal(&mut self) -> f64 {
        if self.settings.angle_noise == 0.0 && self.settings.rate_noise == 0.0 {
            return 0.0;
        }
        let u1 = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        let u2 = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        (-2.0 * (1.0 - u1).ln()).sqrt() * (core::f64::consts::TAU * u2).cos()
    }

    fn next(&mut self) -> u64 {
        self.rng = self.rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// Values in stance labelling `stance` reordered into body order (and back: the map is its own
/// inverse): foot B first when B stands.
fn in_body_order(stance: u8, v: &[f64; DOF + 1]) -> [f64; DOF + 1] {
    if stance == 0 {
        *v
    } else {
        core::array::from_fn(|k| v[DOF - k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bodies(k: usize) -> [f64; DOF + 1] {
        core::array::from_fn(|i| 0.01 * (k * 10 + i) as f64)
    }

    /// A perfect sensor gives q1 = θ1 and the joint differences of the tick's own state.
    #[test]
    fn a_perfect_sensor_measures_the_state_itself() {
        let mut s = Sensor::new(SensorSettings::default(), 1e-3);
        let a = bodies(3);
        let (q, w) = s.measure(0, &a, &a);
        assert_eq!(q[0], a[1]);
        for k in 1..DOF {
            assert_eq!(q[k], a[k + 1] - a[k]);
        }
        assert_eq!(q, w);
    }

    /// With a delay of d the measurement is the state d ticks old, read in the labelling of
    /// now: after a leg exchange the old bodies come back in the new order.
    #[test]
    fn a_delayed_sensor_reads_old_states_in_the_new_labelling() {
        let mut s = Sensor::new(
            SensorSettings {
                delay: 2,
                angle_filter: 0.0,
                ..SensorSettings::default()
            },
            1e-3,
        );
        let states: Vec<_> = (0..5).map(bodies).collect();
        let mut seen = Vec::new();
        for (k, a) in states.iter().enumerate() {
            // the stance changes at tick 3: the plant's labels reverse
            let stance = u8::from(k >= 3);
            let labelled = in_body_order(stance, a);
            seen.push(s.measure(stance, &labelled, &labelled).0);
        }
        // tick 4 sees tick 2's bodies, in the labelling of stance B
        let old = in_body_order(1, &states[2]);
        assert_eq!(seen[4][0], old[1]);
        assert_eq!(seen[4][3], old[4] - old[3]);
        // the first ticks see the oldest state there is
        assert_eq!(seen[0], seen[1]);
    }

    /// With the controller's predictor over the delay, a robot that moves as commanded (each
    /// body at a constant acceleration, both feet level) is measured as it is now, at every
    /// tick: across the leg exchange too, where the labels reverse.
    #[test]
    fn a_predicted_delayed_sensor_measures_the_state_now_across_a_leg_exchange() {
        let dt = 1e-3;
        let mut s = Sensor::new(
            SensorSettings {
                delay: 3,
                prediction: 3,
                angle_filter: 0.0,
                ..SensorSettings::default()
            },
            dt,
        );
        // body order foot A … foot B; the feet stay level
        let (c, v, a) = (
            [0.0, 0.2, -0.1, 0.3, -0.2, 0.4, 0.0],
            [0.0, 1.0, -2.0, 0.5, 3.0, -1.5, 0.0],
            [0.0, 30.0, -20.0, 10.0, -40.0, 25.0, 0.0],
        );
        for k in 0..8 {
            let t = k as f64 * dt;
            let angle: [f64; DOF + 1] =
                core::array::from_fn(|b| c[b] + v[b] * t + 0.5 * a[b] * t * t);
            let rate: [f64; DOF + 1] = core::array::from_fn(|b| v[b] + a[b] * t);
            let stance = u8::from(k >= 4);
            let (theta, omega, alpha) = (
                in_body_order(stance, &angle),
                in_body_order(stance, &rate),
                in_body_order(stance, &a),
            );
            let (q, w) = s.measure(stance, &theta, &omega);
            for j in 0..DOF {
                let (q_now, w_now) = (theta[j + 1] - theta[j], omega[j + 1] - omega[j]);
                assert!(
                    (q[j] - q_now).abs() < 1e-13,
                    "tick {k} q{}: {} vs {q_now}",
                    j + 1,
                    q[j]
                );
                assert!(
                    (w[j] - w_now).abs() < 1e-11,
                    "tick {k} w{}: {} vs {w_now}",
                    j + 1,
                    w[j]
                );
            }
            let dw: [f64; DOF] = core::array::from_fn(|j| alpha[j + 1] - alpha[j]);
            s.applied(&dw, &[0.0; DOF], || unreachable!("no torque change"));
        }
    }

    /// Noise of standard deviation σ: the measured angles scatter with σ about the true ones
    /// (10 000 draws, to 3 %), and the same seed repeats them.
    #[test]
    fn noise_has_its_standard_deviation_and_repeats_with_its_seed() {
        let settings = SensorSettings {
            angle_noise: 0.01,
            rate_noise: 0.0,
            delay: 0,
            seed: 7,
            foot_force: false,
            angle_filter: 0.0,
            prediction: 0,
            rate_filter: 0.0,
        };
        let (mut a, mut b) = (Sensor::new(settings, 1e-3), Sensor::new(settings, 1e-3));
        let zero = [0.0; DOF + 1];
        let mut sum2 = 0.0;
        for _ in 0..10_000 {
            let (q, _) = a.measure(0, &zero, &zero);
            assert_eq!(q, b.measure(0, &zero, &zero).0);
            sum2 += q.iter().map(|x| x * x).sum::<f64>();
        }
        let sigma = (sum2 / (10_000.0 * DOF as f64)).sqrt();
        assert!((sigma - 0.01).abs() < 3e-4, "{sigma}");
    }

    /// The controller's filter on the noisy angles: at rest their scatter is cut to
    /// σ √(k / (2 − k)), k = Δt / (τ + Δt) (10 000 draws, to 5 %), and a leg exchange restarts
    /// it: the first measurement in the new labelling is passed as it is.
    #[test]
    fn the_angle_filter_cuts_the_noise_and_restarts_at_a_leg_exchange() {
        let (sigma, tau, dt) = (0.01, ANGLE_FILTER, 1e-3);
        let settings = SensorSettings {
            angle_noise: sigma,
            seed: 3,
            ..SensorSettings::default()
        };
        let (mut filtered, mut raw) = (
            Sensor::new(settings, dt),
            Sensor::new(
                SensorSettings {
                    angle_filter: 0.0,
                    ..settings
                },
                dt,
            ),
        );
        let zero = [0.0; DOF + 1];
        let mut sum2 = 0.0;
        for n in 0..11_000 {
            let (q, _) = filtered.measure(0, &zero, &zero);
            raw.measure(0, &zero, &zero);
            if n >= 1_000 {
                sum2 += q.iter().map(|x| x * x).sum::<f64>();
            }
        }
        let k = dt / (tau + dt);
        let expected = sigma * (k / (2.0 - k)).sqrt();
        let got = (sum2 / (10_000.0 * DOF as f64)).sqrt();
        assert!((got / expected - 1.0).abs() < 0.05, "{got} vs {expected}");
        // the same draws: the exchange's first measurement is the raw sensor's
        assert_eq!(
            filtered.measure(1, &zero, &zero),
            raw.measure(1, &zero, &zero)
        );
    }
}
