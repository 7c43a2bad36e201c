//! Quintic Hermite interpolation: the polynomial through two samples' positions, rates and
//! accelerations (exact for polynomials up to degree five).

use controller::{DOF, TaskSample};

/// The reference between samples `a` (at time 0) and `b` (at `h` s), evaluated `tau` s after
/// `a` (0 ≤ tau ≤ h): position, rate and acceleration of the quintic with the samples' values.
pub fn quintic(a: &TaskSample, b: &TaskSample, h: f64, tau: f64) -> TaskSample {
    let s = tau / h;
    let mut out = TaskSample::default();
    for i in 0..DOF {
        let c0 = a.position[i];
        let c1 = a.velocity[i] * h;
        let c2 = 0.5 * a.acceleration[i] * h * h;
        let p = b.position[i] - (c0 + c1 + c2);
        let v = b.velocity[i] * h - (c1 + 2.0 * c2);
        let acc = b.acceleration[i] * h * h - 2.0 * c2;
        let c3 = 10.0 * p - 4.0 * v + 0.5 * acc;
        let c4 = -15.0 * p + 7.0 * v - acc;
        let c5 = 6.0 * p - 3.0 * v + 0.5 * acc;
        out.position[i] = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
        out.velocity[i] =
            (c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / h;
        out.acceleration[i] =
            (2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (h * h);
    }
    out
}

/// `a` carried `tau` s (either sign) along its second-order Taylor polynomial for at most
/// `reach` s, then at the rate reached, without acceleration.
pub fn extrapolate(a: &TaskSample, tau: f64, reach: f64) -> TaskSample {
    let near = tau.clamp(-reach, reach);
    let far = tau - near;
    let within = tau.abs() <= reach;
    let mut out = TaskSample::default();
    for i in 0..DOF {
        let (p, v, acc) = (a.position[i], a.velocity[i], a.acceleration[i]);
        let v_near = v + acc * near;
        out.position[i] = p + near * (v + 0.5 * acc * near) + v_near * far;
        out.velocity[i] = v_near;
        out.acceleration[i] = if within { acc } else { 0.0 };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quintic polynomial is reproduced exactly between two of its samples, with its
    /// derivatives (the interpolant is the unique quintic with those six values).
    #[test]
    fn reproduces_a_quintic() {
        let c = [0.3, -1.2, 0.7, 2.0, -0.4, 0.9];
        let at = |t: f64| {
            let p: f64 = (0..6).map(|k| c[k] * t.powi(k as i32)).sum();
            let v: f64 = (1..6).map(|k| k as f64 * c[k] * t.powi(k as i32 - 1)).sum();
            let a: f64 = (2..6)
                .map(|k| (k * (k - 1)) as f64 * c[k] * t.powi(k as i32 - 2))
                .sum();
            TaskSample {
                position: [p; DOF],
                velocity: [v; DOF],
                acceleration: [a; DOF],
            }
        };
        let (t0, h) = (0.4, 0.25);
        for tau in [0.0, 0.03, 0.125, 0.2, 0.25] {
            let got = quintic(&at(t0), &at(t0 + h), h, tau);
            let want = at(t0 + tau);
            assert!((got.position[0] - want.position[0]).abs() < 1e-13, "{tau}");
            assert!((got.velocity[0] - want.velocity[0]).abs() < 1e-12, "{tau}");
            assert!(
                (got.acceleration[0] - want.acceleration[0]).abs() < 1e-10,
                "{tau}"
            );
        }
    }

    /// Within its reach the extrapolation is the Taylor polynomial; beyond it the rate is
    /// held (a reference that ends does not run away quadratically).
    #[test]
    fn extrapolation_holds_the_rate_beyond_its_reach() {
        let a = TaskSample {
            position: [1.0; DOF],
            velocity: [2.0; DOF],
            acceleration: [4.0; DOF],
        };
        let e = extrapolate(&a, 0.01, 0.05);
        assert!((e.position[0] - (1.0 + 0.02 + 0.0002)).abs() < 1e-15);
        let e = extrapolate(&a, 0.15, 0.05);
        assert!((e.velocity[0] - 2.2).abs() < 1e-15);
        assert!((e.position[0] - (1.0 + 0.1 + 0.005 + 2.2 * 0.1)).abs() < 1e-14);
        assert_eq!(e.acceleration[0], 0.0);
    }
}
