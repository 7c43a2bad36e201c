//! The blocks of the paper's Fig. 2, one file each, in the order the signal flows:
//! task parameters → [`geometric_parameters`] (with [`leg_reach`] and [`exchange_speed`]) →
//! [`ctrl`] (eq. 5, the pelvis's time to go shortened by [`dwell`]) →
//! [`inverse_kinematics`] (accelerations) → [`nonlinear_ctrl`] (ZMP check and projection,
//! sec. 4) → [`inverse_dynamics`] (eq. 1) → robot; [`forward_kinematics`] closes the loop, and
//! [`model_observer`] corrects the model's terms for what the robot's rates and feet measure
//! and [`angle_filter`] the measured angles for their noise, [`delay_predictor`] the measured
//! state for its delay, [`rate_filter`] the rates for their noise;
//! at a leg exchange [`push_off`] hands the trailing ankle's torque over as its foot unloads. Along an
//! existing trajectory [`tracking`] takes the place of the geometric parameters and ctrl.
//! Between ticks [`capture_step`] may move the step's targets (an addition to sec. 5), as
//! [`task_change`] chooses the next step's task parameters.

pub(crate) mod angle_filter;
pub(crate) mod barrier;
pub(crate) mod capture_step;
pub(crate) mod constraints;
pub(crate) mod ctrl;
pub(crate) mod delay_predictor;
pub(crate) mod dwell;
pub(crate) mod exchange_speed;
pub(crate) mod forward_kinematics;
pub(crate) mod geometric_parameters;
pub(crate) mod inverse_dynamics;
pub(crate) mod inverse_kinematics;
pub(crate) mod leg_reach;
pub(crate) mod mass_estimate;
pub(crate) mod model_observer;
pub(crate) mod nonlinear_ctrl;
pub(crate) mod push_off;
pub(crate) mod rate_filter;
pub(crate) mod task_change;
#[cfg(test)]
pub(crate) mod test_signals;
pub(crate) mod tracking;
