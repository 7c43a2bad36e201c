//! The plant: forward dynamics ω̇ = M(q)⁻¹ (f(q, ω) + T) of eq. (1) with q̇ = ω (eq. 2),
//! integrated by the classical fourth-order Runge–Kutta method with torques held constant over
//! the step (a zero-order hold, as a real controller's output).

use nalgebra::{SMatrix, SVector};

use crate::model::{BipedModel, DOF, Trig};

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
        self.q.iter().chain(&self.w).all(|x| x.is_finite())
    }
}

/// ω̇ = M⁻¹ (f + T) by a Cholesky factorisation of M; `None` if M is not positive definite.
pub fn forward_dynamics(
    model: &(impl BipedModel + ?Sized),
    state: &JointState,
    torques: &[f64; DOF],
) -> Option<[f64; DOF]> {
    let trig = Trig::new(&state.q);
    let m = model.mass_matrix(&trig);
    let f = model.forces(&trig, &state.w);
    solve_mass(&m, &core::array::from_fn(|i| f[i] + torques[i]))
}

/// Solves M x = b for the symmetric positive definite M; `None` if it is not.
pub fn solve_mass(m: &[[f64; DOF]; DOF], b: &[f64; DOF]) -> Option<[f64; DOF]> {
    let mm = SMatrix::<f64, DOF, DOF>::from_fn(|i, j| m[i][j]);
    let chol = mm.cholesky()?;
    let x = chol.solve(&SVector::<f64, DOF>::from_column_slice(b));
    let out: [f64; DOF] = core::array::from_fn(|i| x[i]);
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// One RK4 step of length `h` (s) with torques held; `None` if the dynamics fail.
pub fn rk4_step(
    model: &(impl BipedModel + ?Sized),
    state: &JointState,
    torques: &[f64; DOF],
    h: f64,
) -> Option<JointState> {
    let derivative = |s: &JointState| -> Option<([f64; DOF], [f64; DOF])> {
        Some((s.w, forward_dynamics(model, s, torques)?))
    };
    let offset = |s: &JointState, d: &([f64; DOF], [f64; DOF]), k: f64| JointState {
        q: core::array::from_fn(|i| s.q[i] + k * d.0[i]),
        w: core::array::from_fn(|i| s.w[i] + k * d.1[i]),
    };
    let k1 = derivative(state)?;
    let k2 = derivative(&offset(state, &k1, h / 2.0))?;
    let k3 = derivative(&offset(state, &k2, h / 2.0))?;
    let k4 = derivative(&offset(state, &k3, h))?;
    let next = JointState {
        q: core::array::from_fn(|i| {
            state.q[i] + h / 6.0 * (k1.0[i] + 2.0 * k2.0[i] + 2.0 * k3.0[i] + k4.0[i])
        }),
        w: core::array::from_fn(|i| {
            state.w[i] + h / 6.0 * (k1.1[i] + 2.0 * k2.1[i] + 2.0 * k3.1[i] + k4.1[i])
        }),
    };
    next.is_finite().then_some(next)
}
