//! How a change of the task parameters reaches the gait — an addition to sec. 5.
//!
//! The paper hands new task parameters to the next step whole: a standing biped told to walk
//! at 1 m/s must reach the end-of-step pelvis speed 1.5 m/s within its first step, and a
//! biped at 0.8 m/s told to stop must stop within one. [`TaskChange::Ramp`] spreads such a
//! change over several steps: each step changes the walking speed by at most a given amount,
//! at the new parameters' step duration (cadence), so the step size follows the speed; a stop
//! becomes a run of shorter, slower steps ending in the stop. [`TaskChange::Immediate`] is the
//! paper's rule.

use crate::blocks::geometric_parameters::TaskParameters;

/// How the next step's task parameters follow the commanded ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TaskChange {
    /// The paper's rule: the next step takes the commanded parameters whole.
    Immediate,
    /// Each step's walking speed differs from the last step's by at most `speed_per_step`
    /// (m/s); the step lasts the commanded step's duration (step / speed), the step size is
    /// speed × duration; pelvis and swing heights are taken whole.
    Ramp {
        /// Largest change of the walking speed from one step to the next, m/s (> 0).
        speed_per_step: f64,
    },
}

impl TaskChange {
    /// The task parameters of the next step: from the last step's `last` (lasting
    /// `last_duration` s) toward the commanded `target`.
    pub fn next(
        &self,
        last: &TaskParameters,
        last_duration: f64,
        target: &TaskParameters,
    ) -> TaskParameters {
        let TaskChange::Ramp { speed_per_step } = *self else {
            return *target;
        };
        let walking = |t: &TaskParameters| t.step_size > 0.0 && t.speed > 0.0;
        let (from, to) = (
            if walking(last) { last.speed } else { 0.0 },
            if walking(target) { target.speed } else { 0.0 },
        );
        let speed = if to > from {
            to.min(from + speed_per_step)
        } else {
            to.max(from - speed_per_step)
        };
        if !(speed > 0.0) || !walking(target) && speed <= 1e-9 {
            return TaskParameters {
                step_size: 0.0,
                speed: 0.0,
                ..*target
            };
        }
        let duration = if walking(target) {
            target.step_size / target.speed
        } else {
            last_duration
        };
        TaskParameters {
            step_size: speed * duration,
            speed,
            ..*target
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::vec;

    fn task(step_size: f64, speed: f64) -> TaskParameters {
        TaskParameters {
            step_size,
            speed,
            pelvis_height: 0.9,
            swing_height: 0.02,
        }
    }

    /// From standing to 1 m/s in steps of at most 0.3 m/s at the commanded cadence, then the
    /// commanded step; a stop from there in three slower steps.
    #[test]
    fn a_ramp_reaches_the_command_in_bounded_steps_and_stops() {
        let ramp = TaskChange::Ramp {
            speed_per_step: 0.3,
        };
        let target = task(0.8, 1.0);
        let mut last = task(0.0, 0.0);
        let mut speeds = vec![];
        for _ in 0..5 {
            last = ramp.next(&last, 0.8, &target);
            speeds.push(last.speed);
            assert!(
                (last.step_size - 0.8 * last.speed).abs() < 1e-12,
                "{last:?}"
            );
        }
        assert_eq!(speeds, [0.3, 0.6, 0.8999999999999999, 1.0, 1.0]);
        let stop = task(0.0, 0.0);
        let mut speeds = vec![];
        for _ in 0..5 {
            last = ramp.next(&last, 0.8, &stop);
            speeds.push(last.speed);
        }
        assert_eq!(
            speeds,
            [0.7, 0.39999999999999997, 0.09999999999999998, 0.0, 0.0]
        );
        assert_eq!(last.step_size, 0.0);
        // the paper's rule takes the command whole
        assert_eq!(TaskChange::Immediate.next(&stop, 1.0, &target), target);
    }
}
