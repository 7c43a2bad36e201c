//! The exchange speed — an addition to sec. 5's pelvis end speed.
//!
//! The paper ends every step with the pelvis at 1.5 × the walking speed, whatever the step
//! size. At the leg exchange the centre of mass (CM) is then behind the new stance foot by
//! about half a step; the linear inverted pendulum (ω₀ = √(g / y_cm)) with the ZMP held at the
//! new footprint's heel p keeps its orbital energy ẋ² − ω₀² (x − p)² from growing, so the CM
//! reaches the footprint only if that energy is ≥ 0 at the exchange: only if the capture point
//! ξ = x + ẋ/ω₀ lies at or ahead of p. A long, slow step lands with ξ behind the heel and a
//! CM that falls back.
//!
//! The rule: the pelvis end speed is the larger of the paper's 1.5 × speed and the one that
//! puts the capture point at touch-down on the new footprint's heel edge (the ZMP check's,
//! margin taken off). The CM and its speed are the model's at the end-of-step pose: x_cm and
//! y_cm from the generated centre of mass, its speed from the joint rates of a pelvis moving
//! at V with every other task coordinate at rest (ω = J⁻¹ e₁ V). Steps it does not change:
//! every step of the paper's experiment (the run is the same to the bit).

use crate::blocks::geometric_parameters::{GaitTargets, task_pose};
use crate::blocks::inverse_kinematics::TaskJacobianInverse;
use crate::model::{BipedModel, DOF, Trig};

/// The pelvis end speed (m/s) the exchange-speed rule asks of a step with end-of-step
/// `targets` (relative to the stance ankle O), at least `targets.velocity[0]`; `heel` is the
/// new footprint's heel edge relative to its ankle (m, the ZMP check's, margin taken off).
/// `None` when the end pose cannot be reached, the CM is not above the floor or its speed
/// does not grow with the pelvis's (the paper's speed is kept then).
pub fn exchange_speed(
    model: &(impl BipedModel + ?Sized),
    targets: &GaitTargets,
    heel: f64,
) -> Option<f64> {
    let q = task_pose(model, &targets.position)?;
    let trig = Trig::new(&q);
    let jacobian = model.task_jacobian(&trig);
    let mut pelvis = [0.0; DOF];
    pelvis[0] = 1.0;
    let w = TaskJacobianInverse::new(&jacobian)?.solve(&pelvis);
    let cm = model.centre_of_mass(&trig, &w);
    let gravity = model.parameters().gravity;
    // the CM's speed per pelvis speed, and its rate ω₀
    let ratio = cm.velocity[0];
    if !(cm.position[1] > 0.0 && ratio > 0.0 && gravity > 0.0) {
        return None;
    }
    let omega = libm::sqrt(gravity / cm.position[1]);
    // ξ − step = heel: x_cm + ratio V / ω₀ = step + heel
    let behind = targets.position[3] + heel - cm.position[0];
    let needed = omega * behind / ratio;
    needed.is_finite().then(|| needed.max(targets.velocity[0]))
}
