//! Foot–floor contact: a compliant Hunt–Crossley normal force and regularised Coulomb friction
//! at a point, as gait2d and OpenSim model foot contact.
//!
//! For a point at height h (m, floor at 0) moving with velocity (v_x, v_y) (m/s):
//! - normal force F_n = k δⁿ (1 + c δ̇) for a penetration δ = −h > 0 (δ̇ = −v_y), else 0,
//!   and never negative (a point leaving the floor faster than 1/c is not held: the floor
//!   pushes and never pulls);
//! - friction F_t = −μ F_n · v_x / √(v_x² + v_s²): Coulomb's law |F_t| ≤ μ F_n, smoothed over the
//!   slip velocity v_s so that the force is continuous (the integrator needs that), with
//!   |F_t| < μ F_n strictly.
//!
//! Frame: the floor frame, +x forward, +y up; forces on the foot, N.

/// The parameters of the contact law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    /// k, N/mⁿ.
    pub stiffness: f64,
    /// n (Hertz: 1.5).
    pub exponent: f64,
    /// c, s/m: the Hunt–Crossley dissipation.
    pub dissipation: f64,
    /// μ, the foot–floor friction coefficient.
    pub friction: f64,
    /// v_s, m/s: the slip velocity of the regularised friction.
    pub slip_velocity: f64,
}

impl Default for ContactModel {
    /// k = 1.1·10⁷ N/m^1.5 (a static sink of 1 mm under half the paper biped's weight on one
    /// point, 345 N), n = 1.5, c = 0.5 s/m, μ = 0.6 (the constraint block's default),
    /// v_s = 1 cm/s. Stiffness and dissipation act on the foot's small mass (0.2 kg, and its
    /// rotation about the ankle): they set the integrator step (see the plant's tests).
    fn default() -> Self {
        ContactModel {
            stiffness: 1.1e7,
            exponent: 1.5,
            dissipation: 0.5,
            friction: 0.6,
            slip_velocity: 0.01,
        }
    }
}

impl ContactModel {
    /// The force [F_x, F_y] of the floor on a point at height `height` (m) with velocity
    /// `velocity` (m/s), N. Zero when the point is above the floor; F_y ≥ 0 always.
    #[inline]
    pub fn force(&self, height: f64, velocity: [f64; 2]) -> [f64; 2] {
        if !(height < 0.0) {
            return [0.0, 0.0];
        }
        let normal = self.elastic(-height) * (1.0 - self.dissipation * velocity[1]);
        let normal = normal.max(0.0);
        let slip = velocity[0];
        let tangential = -self.friction * normal * slip
            / (slip * slip + self.slip_velocity * self.slip_velocity).sqrt();
        [tangential, normal]
    }

    /// ∂F_x/∂v_x and ∂F_y/∂v_y at the same point (N s/m, both ≤ 0): the damping the
    /// semi-implicit step treats implicitly (the friction's viscous slope μ F_n v_s²/(v² +
    /// v_s²)^(3/2) and the normal force's k δⁿ c). Zero above the floor.
    #[inline]
    pub fn damping(&self, height: f64, velocity: [f64; 2]) -> [f64; 2] {
        if !(height < 0.0) {
            return [0.0, 0.0];
        }
        let elastic = self.elastic(-height);
        let normal = elastic * (1.0 - self.dissipation * velocity[1]);
        if !(normal > 0.0) {
            return [0.0, 0.0];
        }
        let (v, vs) = (velocity[0], self.slip_velocity);
        let r = v * v + vs * vs;
        [
            -self.friction * normal * vs * vs / (r * r.sqrt()),
            -elastic * self.dissipation,
        ]
    }

    /// k δⁿ, N (δ ≥ 0): Hertz's n = 1.5 as δ √δ, a third of `powf`'s cost.
    #[inline]
    fn elastic(&self, depth: f64) -> f64 {
        let power = if self.exponent == 1.5 {
            depth * depth.sqrt()
        } else {
            depth.powf(self.exponent)
        };
        self.stiffness * power
    }

    /// The depth at which the normal force of a point at rest carries `load` N, m.
    pub fn static_depth(&self, load: f64) -> f64 {
        (load.max(0.0) / self.stiffness).powf(1.0 / self.exponent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_pushes_never_pulls_and_friction_is_bounded() {
        let c = ContactModel::default();
        for h in [-0.01, -0.001, -1e-5, 0.0, 1e-4] {
            for vy in [-2.0, -0.1, 0.0, 0.1, 0.6, 5.0] {
                for vx in [-3.0, -0.01, 0.0, 0.002, 1.0] {
                    let [fx, fy] = c.force(h, [vx, vy]);
                    assert!(fy >= 0.0, "pull at h {h}, v ({vx}, {vy})");
                    assert!(fx.abs() <= c.friction * fy, "friction {fx} over μ {fy}");
                    if h >= 0.0 {
                        assert_eq!([fx, fy], [0.0, 0.0]);
                    }
                    // friction opposes slip
                    assert!(fx * vx <= 0.0);
                }
            }
        }
    }

    #[test]
    fn at_rest_the_static_depth_carries_the_load() {
        let c = ContactModel::default();
        let depth = c.static_depth(345.0);
        assert!((depth - 1e-3).abs() < 2e-5, "{depth}");
        let [_, fy] = c.force(-depth, [0.0, 0.0]);
        assert!((fy - 345.0).abs() < 1e-9 * 345.0);
    }

    /// Hunt–Crossley dissipates: over a closed loop in and out of the floor at equal speeds
    /// the force is larger going in than coming out.
    #[test]
    fn pressing_in_takes_more_force_than_coming_out() {
        let c = ContactModel::default();
        let (fin, fout) = (c.force(-5e-4, [0.0, -0.1]), c.force(-5e-4, [0.0, 0.1]));
        assert!(fin[1] > fout[1] && fout[1] > 0.0);
    }
}
