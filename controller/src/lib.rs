//! # controller
//!
//! The walking controller of Kondak & Hommel, "Control Algorithm for Stable Walking of Biped
//! Robots" (Fig. 2), on model functions generated at build time from `models/*.toml`. This is
//! the crate a robot's real-time loop links: `#![no_std]`, no allocation, no panics on finite
//! input; one [`Controller::tick`] maps the measured joint state to the six joint torques.
//!
//! ```
//! use controller::{Controller, ControllerConfig, DOF, TaskParameters, standing_pose};
//! use controller::models::paper::Paper;
//!
//! // the paper's first walking phase: 0.4 m steps at 0.4 m/s, pelvis at 0.9 m
//! let task = TaskParameters { step_size: 0.4, speed: 0.4, pelvis_height: 0.9, swing_height: 0.0 };
//! let controller = Controller::new(&Paper, ControllerConfig::default(), task, 0.0);
//! // measured state: standing, feet side by side, pelvis 0.88 m above the stance ankle
//! let q = standing_pose(&Paper, [0.0, 0.88], 0.05, 0.0).expect("reachable");
//! let tick = controller.tick(0.0, &q, &[0.0; DOF]);
//! assert!(tick.torques.iter().all(|t| t.is_finite()));
//! // the zero-moment point of the commanded motion lies in the footprint [-0.05, 0.2] m
//! assert!(tick.zmp.zmp >= -0.05 && tick.zmp.zmp <= 0.2);
//! ```
//!
//! Data flow: `models/*.toml` → `build.rs` (biped-codegen, Symbolica) → [`models`] (generated
//! functions behind [`BipedModel`]) → the blocks of Fig. 2 (one file each: geometric
//! parameters, eq. (5), forward and inverse kinematics, non-linear ctrl, inverse dynamics) →
//! [`Controller`] (one tick); noisy measured angles through an [`AngleFilter`] first, a
//! delayed measurement through a [`DelayPredictor`], noisy rates through a [`RateFilter`]. The
//! simulated robot and the experiment are the `simulation` crate's.
//!
//! Conventions: +x forward, +y up, angles counter-clockwise positive, SI units; positions
//! relative to the stance ankle O on the floor. Joints q1..q6: stance ankle, stance knee,
//! stance hip, swing hip, swing knee, swing ankle (relative angles).

#![no_std]
#![deny(missing_docs)]
// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is meant: it is true for NaN, which must count as "not positive".
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(test)]
extern crate std;

mod blocks;
mod controller;
mod model;
pub mod models;
mod qp;
mod trig;

pub use blocks::angle_filter::AngleFilter;
pub use blocks::barrier::BarrierGains;
pub use blocks::capture_step::{
    CaptureState, CaptureStep, EarlyLanding, GAIT_SAMPLES, GaitMemory, REACH_LONGEST,
};
pub use blocks::constraints::{
    CONSTRAINT_ROWS, ConstrainedControl, ConstraintConfig, ConstraintInputs, ConstraintRows,
    ConstraintSet, Loads, RowClass, StanceLoad, Weighting, constrained_ctrl, constraint_rows,
    slacks,
};
pub use blocks::ctrl::{DT_MIN, Horizon, time_law};
pub use blocks::delay_predictor::{DelayPredictor, MAX_PREDICTED_TICKS};
pub use blocks::dwell::{dwell_go, dwell_horizon, dwell_point, dwells};
pub use blocks::exchange_speed::exchange_speed;
pub use blocks::forward_kinematics::{
    TASK_COLUMNS, TaskState, forward_kinematics, is_absolute_angle,
};
pub use blocks::geometric_parameters::{
    GaitTargets, TaskParameters, TrunkRule, equilibrium_trunk_angle, geometric_parameters,
    leg_angles, standing_pose, task_pose,
};
pub use blocks::inverse_dynamics::{applied_accelerations, inverse_dynamics};
pub use blocks::inverse_kinematics::{
    EPSILON, JointAccelerations, TaskJacobianInverse, joint_accelerations, sigma_min,
};
pub use blocks::leg_reach::{ankle_reach_height, leg_reach_height};
pub use blocks::mass_estimate::{
    MASS_DEADBAND, MASS_ESTIMATE_SHARE, MASS_SCALE_RANGE, MassDistribution, MassEstimate,
};
pub use blocks::model_observer::{ModelError, ModelObserver};
pub use blocks::nonlinear_ctrl::{Projection, ZmpControl, nonlinear_ctrl};
pub use blocks::push_off::{HANDOVER_END, HANDOVER_TICKS, push_off_torque};
pub use blocks::rate_filter::{RATE_JUMP, RateFilter};
pub use blocks::task_change::TaskChange;
pub use blocks::tracking::{TRACKING_HORIZON, TaskSample, tracking_law};
pub use controller::{CAPTURE_SETTLE, CaptureKind, Controller, ControllerConfig, StepPlan, Tick};
pub use model::{
    BipedModel, CentreOfMass, DOF, Energy, FLOATING_DOF, FootParameters, JointLimit, JointLimits,
    ModelParameters, SegmentParameters, TickTerms, Trig, VerticalReaction, ZmpCoefficients,
    absolute, all_finite, dot, relative, zmp,
};
pub use qp::{
    Inequalities, InverseFactor, MAX_ROWS, QpError, QpSolution, Weight, solve_on_active_set,
    solve_qp,
};
pub use trig::{sin_cos, sin_cos_n};
