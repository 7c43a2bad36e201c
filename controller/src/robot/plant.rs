//! The plant: forward dynamics ω̇ = M(q)⁻¹ (f(q, ω) + T) of eq. (1) with q̇ = ω (eq. 2),
//! integrated by the classical fourth-order Runge–Kutta method with torques held constant over
//! the step (a zero-order hold, as a real controller's output).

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

/// Solves M x = b for the symmetric positive definite M by a Cholesky factorisation M = L Lᵀ
/// (written out for 6×6: no allocation); `None` if M is not positive definite.
pub fn solve_mass(m: &[[f64; DOF]; DOF], b: &[f64; DOF]) -> Option<[f64; DOF]> {
    let mut l = [[0.0; DOF]; DOF];
    let mut inv_diag = [0.0; DOF];
    for j in 0..DOF {
        let mut d = m[j][j];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if !(d > 0.0) {
            return None;
        }
        let ljj = d.sqrt();
        inv_diag[j] = 1.0 / ljj;
        l[j][j] = ljj;
        for i in j + 1..DOF {
            let mut s = m[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = s * inv_diag[j];
        }
    }
    // L y = b, then Lᵀ x = y
    let mut y = [0.0; DOF];
    for i in 0..DOF {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s * inv_diag[i];
    }
    let mut x = [0.0; DOF];
    for i in (0..DOF).rev() {
        let mut s = y[i];
        for k in i + 1..DOF {
            s -= l[k][i] * x[k];
        }
        x[i] = s * inv_diag[i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// One RK4 step of length `h` (s) with torques held; `None` if the dynamics fail.
pub fn rk4_step(
    model: &(impl BipedModel + ?Sized),
    state: &JointState,
    torques: &[f64; DOF],
    h: f64,
) -> Option<JointState> {
    rk4_step_from(
        model,
        state,
        torques,
        h,
        &forward_dynamics(model, state, torques)?,
    )
}

/// [`rk4_step`] with the accelerations at the start already known (`dw0`, e.g. computed for the
/// ZMP of this tick), saving one evaluation of the dynamics.
pub fn rk4_step_from(
    model: &(impl BipedModel + ?Sized),
    state: &JointState,
    torques: &[f64; DOF],
    h: f64,
    dw0: &[f64; DOF],
) -> Option<JointState> {
    let derivative = |s: &JointState| -> Option<([f64; DOF], [f64; DOF])> {
        Some((s.w, forward_dynamics(model, s, torques)?))
    };
    let offset = |s: &JointState, d: &([f64; DOF], [f64; DOF]), k: f64| JointState {
        q: core::array::from_fn(|i| s.q[i] + k * d.0[i]),
        w: core::array::from_fn(|i| s.w[i] + k * d.1[i]),
    };
    let k1 = (state.w, *dw0);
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
