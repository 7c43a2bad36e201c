//! The exchange of the legs at the end of a step: the swing foot becomes the stance foot and
//! vice versa, without double support (paper sec. 6).
//!
//! 1. Impact. The landing foot is stopped by a perfectly inelastic (plastic) impact: an impulse
//!    at the new stance foot removes its residual velocity (ankle x, y and foot angle). With
//!    Jc the rows of the task Jacobian of the swing ankle and swing-foot angle, the jump is
//!    ω⁺ = ω - M⁻¹ Jcᵀ (Jc M⁻¹ Jcᵀ)⁻¹ Jc ω — the impact map of rigid-body contact, which
//!    conserves the momentum not blocked by the contact and never adds kinetic energy.
//! 2. Relabelling. The chain is re-expressed from the new stance ankle: the absolute angles
//!    (θ1..θ6) become (θ5, θ4, θ3, θ2, θ1, 0) and the rates likewise; the new swing foot (the
//!    old stance foot) was at rest and level. The new stance foot is taken as landing level:
//!    a residual swing-foot angle and height at touch-down are recorded, not kept.

use nalgebra::{SMatrix, SVector};

use super::plant::JointState;
use controller::{BipedModel, DOF, Trig, absolute, relative};

/// What happened at one touch-down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchDown {
    /// The state after impact and relabelling, relative to the new stance ankle.
    pub state: JointState,
    /// Position of the landing ankle relative to the old stance ankle, m (x: the step taken).
    pub ankle: [f64; 2],
    /// Residual foot angle θ6 at touch-down, rad.
    pub foot_angle: f64,
    /// Velocity of the landing ankle just before impact, m/s.
    pub ankle_velocity: [f64; 2],
    /// Angular rate of the landing foot just before impact, rad/s.
    pub foot_rate: f64,
    /// Kinetic energy lost in the impact, J (≥ 0).
    pub energy_loss: f64,
}

impl TouchDown {
    /// Speed of the landing ankle just before impact, m/s.
    pub fn speed(&self) -> f64 {
        self.ankle_velocity[0].hypot(self.ankle_velocity[1])
    }
}

/// Applies the impact map and swaps the legs; `None` if the mass matrix or the contact
/// Jacobian is singular.
pub fn touch_down(model: &(impl BipedModel + ?Sized), state: &JointState) -> Option<TouchDown> {
    let trig = Trig::new(&state.q);
    let m = model.mass_matrix(&trig);
    let j = model.task_jacobian(&trig);
    let p = model.task_coordinates(&trig);
    let before = model.energy(&trig, &state.w).kinetic;
    let mm = SMatrix::<f64, DOF, DOF>::from_fn(|r, c| m[r][c]);
    let jc = SMatrix::<f64, 3, DOF>::from_fn(|r, c| j[3 + r][c]);
    let w = SVector::<f64, DOF>::from_column_slice(&state.w);
    let chol = mm.cholesky()?;
    let x = chol.solve(&jc.transpose()); // M⁻¹ Jcᵀ, 6×3
    let g = jc * x; // 3×3
    let v = jc * w; // landing-foot velocity: ankle vx, vy, foot rate
    let lambda = g.lu().solve(&v)?;
    let w_plus = w - x * lambda;
    let w_plus: [f64; DOF] = core::array::from_fn(|i| w_plus[i]);
    let after = model.energy(&trig, &w_plus).kinetic;

    let a = absolute(&state.q);
    let r = absolute(&w_plus);
    let new = JointState {
        q: relative(&[a[4], a[3], a[2], a[1], a[0], 0.0]),
        w: relative(&[r[4], r[3], r[2], r[1], r[0], 0.0]),
    };
    new.is_finite().then_some(TouchDown {
        state: new,
        ankle: [p[3], p[4]],
        foot_angle: p[5],
        ankle_velocity: [v[0], v[1]],
        foot_rate: v[2],
        energy_loss: before - after,
    })
}
