//! The plant: forward dynamics ω̇ = M(q)⁻¹ (f(q, ω) + T) of eq. (1) with q̇ = ω (eq. 2),
//! integrated by a fourth-order Runge–Kutta–Nyström method ([`rkn_step`]) with the torques held
//! constant over the step (a zero-order hold, as a real controller's output).

use controller::{BipedModel, DOF, Trig, all_finite, relative, zmp};

use super::ldlt::Ldlt;

/// Joint state: angles q (rad) and rates ω (rad/s), q1..q6.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointState {
    /// q, rad.
    pub q: [f64; DOF],
    /// ω, rad/s.
    pub w: [f64; DOF],
}

impl JointState {
    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        all_finite(&self.q) & all_finite(&self.w)
    }
}

/// ω̇ = M⁻¹ (f + T) at the state (q, ω) (an LDLᵀ factorisation); `None` if the mass matrix
/// is not positive definite or ω̇ is not finite.
pub fn forward_dynamics(
    model: &(impl BipedModel + ?Sized),
    state: &JointState,
    torques: &[f64; DOF],
) -> Option<[f64; DOF]> {
    forward_dynamics_at(model, &Trig::new(&state.q), &state.w, torques)
}

/// [`forward_dynamics`] with the sines and cosines of q already known (`trig`).
///
/// Solved in the absolute angular rates, where the mass matrix is a much shorter polynomial
/// ([`BipedModel::absolute_mass_matrix`]): M_θ θ̈ = f_θ + T_θ, then ω̇_k = θ̈_k − θ̈_(k−1).
#[inline]
pub fn forward_dynamics_at(
    model: &(impl BipedModel + ?Sized),
    trig: &Trig,
    w: &[f64; DOF],
    torques: &[f64; DOF],
) -> Option<[f64; DOF]> {
    // borrowed from the Option, not moved out of it (a large memcpy; see benches/README.md)
    let m = Ldlt::new(&model.absolute_mass_matrix(trig));
    let dw = relative(&absolute_accelerations(
        m.as_ref()?,
        &model.absolute_forces(trig, w),
        torques,
    ));
    all_finite(&dw).then_some(dw)
}

/// θ̈ = M_θ⁻¹ (f_θ + T_θ) from the factorised M_θ, f_θ and the joint torques T, with
/// T_θ,k = T_k − T_(k+1) (the torque of joint k turns body k, that of joint k+1 turns it back).
/// Unchecked: NaN or ∞ propagate to the caller's check.
#[inline]
fn absolute_accelerations(m: &Ldlt, f_abs: &[f64; DOF], torques: &[f64; DOF]) -> [f64; DOF] {
    let b: [f64; DOF] = core::array::from_fn(|k| {
        let next = if k + 1 < DOF { torques[k + 1] } else { 0.0 };
        f_abs[k] + torques[k] - next
    });
    m.solve_unchecked(&b)
}

/// The ground reaction on the welded stance foot over the stages of integrator steps with the
/// torques held: the range of the vertical force F_y (N), and from it the range of the ZMP.
///
/// The moment about the ankle O is the foot's moment balance: the foot is at rest, so the
/// ground's moment about O equals the ankle torque T1 (which the foot exerts on the shank) plus
/// the moment of the foot's weight, M_O = T1 + m_f g x_f — constant while T is held (tested
/// against the generated ZMP coefficients). F_y = m (ÿ_cm + g) changes with the motion: it is
/// evaluated at every stage ([`BipedModel::absolute_vertical_reaction`]). With M_O constant,
/// x_zmp = M_O / F_y is monotonic in F_y > 0, so the ZMP's range follows from F_y's
/// ([`StanceReaction::zmp_range`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StanceReaction {
    /// M_O, N m, held over the stages.
    pub moment: f64,
    /// Smallest vertical force F_y, N (∞ before any stage).
    pub vertical_min: f64,
    /// Largest vertical force F_y, N (−∞ before any stage).
    pub vertical_max: f64,
}

impl StanceReaction {
    /// No stage yet, for moment `moment` (N m) about O.
    #[inline]
    pub fn new(moment: f64) -> StanceReaction {
        StanceReaction {
            moment,
            vertical_min: f64::INFINITY,
            vertical_max: f64::NEG_INFINITY,
        }
    }

    /// Adds a stage with vertical force `vertical` (N).
    #[inline]
    pub fn include(&mut self, vertical: f64) {
        self.vertical_min = self.vertical_min.min(vertical);
        self.vertical_max = self.vertical_max.max(vertical);
    }

    /// The union of two ranges at the same moment.
    #[inline]
    pub fn merge(self, other: StanceReaction) -> StanceReaction {
        StanceReaction {
            moment: self.moment,
            vertical_min: self.vertical_min.min(other.vertical_min),
            vertical_max: self.vertical_max.max(other.vertical_max),
        }
    }

    /// [smallest, largest] ZMP x over the stages, m; `None` when F_y ≤ 0 at some stage (or
    /// there was none).
    #[inline]
    pub fn zmp_range(&self) -> Option<[f64; 2]> {
        let (lo, hi) = (
            zmp(self.moment, self.vertical_max)?,
            zmp(self.moment, self.vertical_min)?,
        );
        Some([lo.min(hi), lo.max(hi)])
    }
}

/// One integrator stage: θ̈ at (trig, ω) from the factor `m` of M_θ there; the stance foot's
/// ground reaction added to `reaction`; ω̇ returned (unchecked).
#[inline(always)]
fn stage(
    model: &(impl BipedModel + ?Sized),
    m: &Ldlt,
    trig: &Trig,
    w: &[f64; DOF],
    torques: &[f64; DOF],
    reaction: &mut StanceReaction,
) -> [f64; DOF] {
    let ddtheta = absolute_accelerations(m, &model.absolute_forces(trig, w), torques);
    reaction.include(model.absolute_vertical_reaction(trig, w).at(&ddtheta));
    relative(&ddtheta)
}

/// M_O = T1 + m_f g x_f: the ground's moment about the stance ankle for ankle torque `t1` (N m)
/// (see [`StanceReaction`]).
#[inline]
pub fn stance_moment(model: &(impl BipedModel + ?Sized), t1: f64) -> f64 {
    let p = model.parameters();
    t1 + p.foot.mass * p.gravity * p.foot.com_x
}

/// One step of length `h` (s) with the torques held, by the fourth-order Runge–Kutta–Nyström
/// method for q̈ = φ(q, q̇); `None` if the dynamics fail (M not positive definite, or a
/// non-finite state). Also returns the stance foot's ground reaction over the step's stages,
/// its start included.
pub fn rkn_step(
    model: &(impl BipedModel + ?Sized),
    state: &JointState,
    torques: &[f64; DOF],
    h: f64,
) -> Option<(JointState, StanceReaction)> {
    let trig = Trig::new(&state.q);
    let dw0 = forward_dynamics_at(model, &trig, &state.w, torques)?;
    let (next, mut reaction) = rkn_step_from(model, state, &trig, torques, h, &dw0)?;
    let vertical = model.absolute_vertical_reaction(&trig, &state.w);
    reaction.include(vertical.at(&controller::absolute(&dw0)));
    Some((next, reaction))
}

/// [`rkn_step`] with the sines and cosines (`trig`) and the accelerations (`dw0`) at the start
/// already known (e.g. computed for the control tick and the ZMP), saving one evaluation of the
/// dynamics. The stages' sines and cosines are advanced from `trig` ([`Trig::advanced`]).
///
/// The method (Nyström's, in the form of E. Kreyszig, *Advanced Engineering Mathematics*,
/// "Runge–Kutta–Nyström methods"), with a_i = φ(stage i):
///
/// ```text
/// a1 = φ(q, ω)
/// a2 = φ(q + h/2 ω + h²/8 a1, ω + h/2 a1)
/// a3 = φ(q + h/2 ω + h²/8 a1, ω + h/2 a2)        same q as a2
/// a4 = φ(q + h ω + h²/2 a3,   ω + h a3)
/// q⁺ = q + h ω + h²/6 (a1 + a2 + a3)
/// ω⁺ = ω + h/6 (a1 + 2 a2 + 2 a3 + a4)
/// ```
///
/// It is of order four for velocity-dependent φ, like the classical Runge–Kutta method applied
/// to (q, ω), but its stages 2 and 3 are taken at the same q: they share the sines and cosines,
/// M(q) and its factorisation, so a step costs two factorisations of M instead of three.
///
/// Returns the stance foot's ground reaction at stages 2, 3 and 4 (the start's is the
/// caller's, who has it).
pub fn rkn_step_from(
    model: &(impl BipedModel + ?Sized),
    state: &JointState,
    trig: &Trig,
    torques: &[f64; DOF],
    h: f64,
    dw0: &[f64; DOF],
) -> Option<(JointState, StanceReaction)> {
    let (q, w) = (&state.q, &state.w);
    let a1 = dw0;
    let dq2: [f64; DOF] = core::array::from_fn(|i| h * (0.5 * w[i] + h / 8.0 * a1[i]));
    let trig2 = trig.advanced(q, &dq2);
    let m2 = Ldlt::new(&model.absolute_mass_matrix(&trig2));
    let m2 = m2.as_ref()?; // borrowed, not moved (see forward_dynamics_at)
    let mut reaction = StanceReaction::new(stance_moment(model, torques[0]));
    let w2: [f64; DOF] = core::array::from_fn(|i| w[i] + 0.5 * h * a1[i]);
    // the stages are not checked one by one: NaN or ∞ reach the returned state, checked below
    let a2 = stage(model, m2, &trig2, &w2, torques, &mut reaction);
    let w3: [f64; DOF] = core::array::from_fn(|i| w[i] + 0.5 * h * a2[i]);
    let a3 = stage(model, m2, &trig2, &w3, torques, &mut reaction);
    let dq4: [f64; DOF] = core::array::from_fn(|i| h * (w[i] + 0.5 * h * a3[i]));
    let w4: [f64; DOF] = core::array::from_fn(|i| w[i] + h * a3[i]);
    // as forward_dynamics_at, without its check of ω̇ (inline: see benches/README.md)
    let trig4 = trig.advanced(q, &dq4);
    let m4 = Ldlt::new(&model.absolute_mass_matrix(&trig4));
    let a4 = stage(model, m4.as_ref()?, &trig4, &w4, torques, &mut reaction);
    let next = JointState {
        q: core::array::from_fn(|i| q[i] + h * (w[i] + h / 6.0 * (a1[i] + a2[i] + a3[i]))),
        w: core::array::from_fn(|i| w[i] + h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])),
    };
    next.is_finite().then_some((next, reaction))
}
