//! Pushes: a constant force on a point of the body for a while (a scenario's `[[push]]`), as a
//! generalized force on either plant.
//!
//! The point hangs off the stance ankle O through the stance leg: the hip is
//! O + L_s (−sin θ1, cos θ1) + L_t (−sin θ2, cos θ2), the trunk's centre of mass c (−sin θ3,
//! cos θ3) above it (θ the bodies' absolute angles). Its generalized force in the absolute
//! angles is ∂p/∂θ_kᵀ F = l_k (−cos θ_k F_x − sin θ_k F_y) for the k of its chain, and F itself on
//! the floating base's x_O, y_O; in joint angles (θ_k = q_1 + … + q_k) Q_j = Σ_(k ≥ j) Q_θk.

use controller::{DOF, ModelParameters};

/// The point of the body a push acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PushPoint {
    /// The hip (pelvis).
    Pelvis,
    /// The trunk's centre of mass.
    Trunk,
}

/// One push.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// Start, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
    /// [F_x, F_y], N, floor frame.
    pub force: [f64; 2],
    /// Where it acts.
    pub point: PushPoint,
}

impl Push {
    /// Whether it acts at time `t` (s).
    pub fn acts(&self, t: f64) -> bool {
        t >= self.start - 1e-12 && t < self.start + self.duration - 1e-12
    }

    /// Its impulse, N s.
    pub fn impulse(&self) -> [f64; 2] {
        self.force.map(|f| f * self.duration)
    }

    /// The generalized force on the absolute angles θ1..θ3 of the stance leg and the trunk
    /// (N m) for their values `theta` (rad); the rest are zero.
    pub fn on_angles(&self, p: &ModelParameters, theta: [f64; 3]) -> [f64; 3] {
        let lever = [
            p.shank.length,
            p.thigh.length,
            match self.point {
                PushPoint::Pelvis => 0.0,
                PushPoint::Trunk => p.trunk.com,
            },
        ];
        let [fx, fy] = self.force;
        core::array::from_fn(|k| {
            let (s, c) = theta[k].sin_cos();
            lever[k] * (-c * fx - s * fy)
        })
    }

    /// The generalized force on joint angles `q` of the fixed-stance model (N m).
    pub fn on_joints(&self, p: &ModelParameters, q: &[f64; DOF]) -> [f64; DOF] {
        let theta = controller::absolute(q);
        let on = self.on_angles(p, [theta[0], theta[1], theta[2]]);
        core::array::from_fn(|j| (j..3).map(|k| on[k]).sum())
    }
}

/// The total generalized force on the joints of the pushes acting at `t`.
pub fn pushes_on_joints(
    pushes: &[Push],
    t: f64,
    p: &ModelParameters,
    q: &[f64; DOF],
) -> Option<([f64; DOF], [f64; 2])> {
    let mut any = None;
    for push in pushes.iter().filter(|x| x.acts(t)) {
        let (q_sum, f_sum) = any.get_or_insert(([0.0; DOF], [0.0; 2]));
        let on = push.on_joints(p, q);
        for k in 0..DOF {
            q_sum[k] += on[k];
        }
        f_sum[0] += push.force[0];
        f_sum[1] += push.force[1];
    }
    any
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The generalized force is the virtual work's: Q · δq = F · δp for the point moved by
    /// finite differences of this module's own geometry (hip and trunk centre of mass).
    #[test]
    fn the_generalized_force_does_the_forces_virtual_work() {
        let p = controller::models::by_name("heavy")
            .expect("model")
            .parameters();
        let point = |q: &[f64; DOF], which: PushPoint| {
            let t = controller::absolute(q);
            let l = [p.shank.length, p.thigh.length, p.trunk.com];
            let n = if which == PushPoint::Pelvis { 2 } else { 3 };
            (0..n).fold([0.0, 0.0], |a, k| {
                [a[0] - l[k] * t[k].sin(), a[1] + l[k] * t[k].cos()]
            })
        };
        let q = [0.1, 0.4, -0.3, 0.2, -0.5, 0.1];
        for which in [PushPoint::Pelvis, PushPoint::Trunk] {
            let push = Push {
                start: 0.0,
                duration: 1.0,
                force: [30.0, -12.0],
                point: which,
            };
            let on = push.on_joints(p, &q);
            for j in 0..DOF {
                let h = 1e-6;
                let (mut a, mut b) = (q, q);
                a[j] += h;
                b[j] -= h;
                let (pa, pb) = (point(&a, which), point(&b, which));
                let work =
                    (push.force[0] * (pa[0] - pb[0]) + push.force[1] * (pa[1] - pb[1])) / (2.0 * h);
                assert!(
                    (on[j] - work).abs() < 1e-6,
                    "{which:?} q{}: {} vs {work}",
                    j + 1,
                    on[j]
                );
            }
        }
    }
}
