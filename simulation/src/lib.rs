//! # simulation
//!
//! The simulated robot and the experiment of Kondak & Hommel sec. 6: the plant (forward
//! dynamics of the generated model, a fourth-order Runge–Kutta–Nyström integrator, the impact
//! and leg exchange at touch-down), scenario files, the closed loop of controller and robot
//! ([`simulate`]), its typed [`Fall`]s and the [`Summary`] of a run.
//!
//! Data flow: [`Scenario`] (a validated TOML file) → [`simulate`] (the `controller` crate's
//! [`controller::Controller`] at its rate, the plant in between, records streamed to an
//! [`Observer`]s such as [`Statistics`]) → [`Run`] (touch-downs, outcome) → [`Summary`].
//!
//! Conventions as in the `controller` crate: +x forward, +y up, angles counter-clockwise
//! positive, SI units, positions relative to the stance ankle.

#![deny(missing_docs)]
// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is meant: it is true for NaN, which must count as "not positive".
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod error;
mod reference;
mod robot;
mod run;
mod scenario;
mod summary;

pub use error::{ReferenceError, ScenarioError};
pub use reference::{
    ACCELERATION_COLUMNS, EXTRAPOLATION_REACH, MAX_REFERENCE_BYTES, MAX_REFERENCE_ROWS,
    POSITION_COLUMNS, Reference, StanceChange, Tracking, VELOCITY_COLUMNS,
};
pub use robot::contact::{ContactModel, ForceSlopes, FrictionLaw};
pub use robot::floating::{CONTACT_POINTS, Contact, FloatingPlant, FloatingState};
pub use robot::floor::{Floor, FloorError, MAX_FLOOR_POINTS, MAX_FLOOR_SLOPE};
pub use robot::ldlt::Ldlt;
pub use robot::perturbed::{BodyFactors, MAX_PERTURBED_MODELS, MassError, PerturbedModel};
pub use robot::plant::{
    JointState, StanceReaction, forward_dynamics, forward_dynamics_at, rkn_step, rkn_step_from,
    stance_moment,
};
pub use robot::touch_down::{TouchDown, touch_down};
pub use run::{
    ANGLE_FILTER, BodyPoint, Edge, Fall, FeetRecord, MAX_DELAY, Observer, Outcome, RATE_FILTER,
    Record, Recorded, Run, Sensor, SensorSettings, TouchDownEvent, initial_state, measured,
    simulate,
};
pub use scenario::{
    AIRBORNE_WAIT, ContactPlant, MAX_INTEGRATOR_STEPS, Overrides, PAPER, Phase, PlantType,
    Scenario, TouchDownRule,
};
pub use summary::{
    DEVIATION, FallSummary, FeetSummary, Last, LimitSummary, LimitTicks, MAX_DEVIATIONS,
    PhaseStatistics, PhaseSummary, Statistics, Summary, TrackingStatistics, TrackingSummary,
};
