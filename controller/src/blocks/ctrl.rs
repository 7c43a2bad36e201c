//! Block *ctrl(...)*: the time-dependent controller of paper sec. 3, eq. (5).
//!
//! Each task coordinate behaves, after linearisation and decoupling, as a double integrator
//! ẍ = u. The minimum-energy input that steers it from the actual state (x0, v0) to (x1, v1) in
//! the remaining time Δt (eqs. 3, 4 with A = (0, 1; 0, 0), B = (0, 1)ᵀ) is, at the present
//! instant,
//!
//! u(Δt) = (6 (x1 - x0) - 2 Δt (2 v0 + v1)) / Δt²                                  (5)
//!
//! Applied continuously it reaches (x1, v1) exactly at t1, for every coordinate at the same
//! instant. Near t1, Δt → 0 and (5) is singular; as in the paper's simulations, Δt is floored at
//! Δt_min = 0.01 s, which turns (5) into a stiff PD law that holds the end state.

/// The paper's floor of the remaining time, s (sec. 3: "Δt_min = 0.01 has been used").
pub const DT_MIN: f64 = 0.01;

/// Eq. (5): the acceleration that takes (x0, v0) to (x1, v1) in the remaining time `dt`
/// (floored at `dt_min`). Units: those of x per s².
#[inline]
pub fn time_law(x0: f64, v0: f64, x1: f64, v1: f64, dt: f64, dt_min: f64) -> f64 {
    let horizon = Horizon::new(dt, dt_min);
    horizon.law(x0, v0, x1, v1)
}

/// The remaining time of eq. (5), floored, with its reciprocal square computed once, so that
/// several task coordinates sharing one end time cost one division.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Horizon {
    /// max(Δt, Δt_min), s.
    pub dt: f64,
    /// Δt_min - Δt when Δt < Δt_min (the extrapolation time of the end state), else 0, s.
    pub extrapolate: f64,
    /// 1 / dt², s⁻².
    pub inv_dt2: f64,
}

impl Horizon {
    /// The horizon for remaining time `dt` with floor `dt_min`.
    #[inline]
    pub fn new(dt: f64, dt_min: f64) -> Horizon {
        let (dt, extrapolate) = if dt > dt_min {
            (dt, 0.0)
        } else {
            (dt_min, dt_min - dt)
        };
        Horizon {
            dt,
            extrapolate,
            inv_dt2: 1.0 / (dt * dt),
        }
    }

    /// Eq. (5) over this horizon.
    #[inline]
    pub fn law(&self, x0: f64, v0: f64, x1: f64, v1: f64) -> f64 {
        let x1 = x1 + v1 * self.extrapolate;
        (6.0 * (x1 - x0) - 2.0 * self.dt * (2.0 * v0 + v1)) * self.inv_dt2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrating eq. (5) in closed loop (exact zero-order hold over 1 µs) reaches (x1, v1)
    /// at t1: the analytic property of the minimum-energy control.
    #[test]
    fn reaches_end_state_at_end_time() {
        for &(x0, v0, x1, v1, t1) in &[
            (0.0f64, 0.0f64, 1.0f64, 0.0f64, 1.0f64),
            (0.0, 0.0, 1.0, 0.0, 1.0),
            (-0.2, 0.6, 0.2, 0.6, 1.0),
            (0.3, -1.0, -0.4, 2.0, 0.7),
        ] {
            let h: f64 = 1e-6;
            let (mut x, mut v): (f64, f64) = (x0, v0);
            let steps = (t1 / h).round() as usize;
            for k in 0..steps {
                let u = time_law(x, v, x1, v1, t1 - k as f64 * h, 1e-4);
                x += v * h + 0.5 * u * h * h;
                v += u * h;
            }
            assert!((x - x1).abs() < 1e-6, "x(t1) = {x}, want {x1}");
            assert!((v - v1).abs() < 1e-3, "v(t1) = {v}, want {v1}");
        }
    }

    /// At the floor Δt_min the law is a stable PD hold: a state off the target returns to it.
    #[test]
    fn floored_law_holds_the_end_state() {
        let (mut x, mut v) = (0.01, 0.0);
        let h = 1e-3;
        for _ in 0..2000 {
            let u = time_law(x, v, 0.0, 0.0, 0.0, DT_MIN);
            v += u * h;
            x += v * h;
        }
        assert!(x.abs() < 1e-9 && v.abs() < 1e-7, "x = {x}, v = {v}");
    }

    /// Regression: with a non-zero end velocity the plain floor braked the pelvis in the last
    /// Δt_min of every step. Following the end cubic into the floor region must need no braking.
    #[test]
    fn floor_does_not_brake_a_moving_end_state() {
        // on the path x = v t toward x1 = 0 at t1 = 0, 5 ms before the end
        let v = 0.6;
        let dt = 0.005;
        let u = time_law(-v * dt, v, 0.0, v, dt, DT_MIN);
        assert!(u.abs() < 1e-9, "u = {u}");
    }

    /// Eq. (5) for a rest-to-rest move of a double integrator equals the textbook
    /// minimum-energy solution u(0) = 6 (x1 - x0) / t1².
    #[test]
    fn rest_to_rest_initial_acceleration() {
        assert!((time_law(0.0, 0.0, 2.0, 0.0, 2.0, DT_MIN) - 3.0).abs() < 1e-15);
    }
}
