//! Foot–floor contact at a point: a compliant Hunt–Crossley normal force and Coulomb friction,
//! either with a stick point (the default) or regularised over a slip velocity, as gait2d and
//! OpenSim model foot contact.
//!
//! For a point at height h (m, floor at 0) moving with velocity (v_x, v_y) (m/s):
//! - normal force F_n = k δⁿ (1 + c δ̇) for a penetration δ = −h > 0 (δ̇ = −v_y), else 0,
//!   and never negative (a point leaving the floor faster than 1/c is not held: the floor
//!   pushes and never pulls);
//! - friction, |F_t| ≤ μ F_n always, by [`FrictionLaw`]:
//!   - [`FrictionLaw::Stiction`]: the point is tied to a stick point x_a on the floor by a
//!     tangential spring and damper, F_t = −k_t (x − x_a) − c_t v_x, bounded by μ F_n; where the
//!     spring alone would exceed μ F_n the stick point is dragged along (an elasto-plastic
//!     bristle, as the stick-point ground models of gait simulation). Below μ F_n a loaded
//!     foot stays where it landed, to the spring's stretch; above, it slides with μ F_n.
//!     The stick point is state ([`crate::FloatingState::anchor`]): set where a point first
//!     enters the floor, forgotten when it leaves.
//!   - [`FrictionLaw::Regularised`]: F_t = −μ F_n · v_x / √(v_x² + v_s²), continuous and
//!     stateless, |F_t| < μ F_n strictly — and a foot creeps under any tangential load, at
//!     v_s r/√(1 − r²) for r = |F_t|/(μ F_n).
//!
//! Frame: the floor frame, +x forward, +y up; forces on the foot, N.

/// How the floor's friction acts at a point in contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionLaw {
    /// Coulomb's law with a stick point: F_t = −k_t (x − x_a) − c_t v_x bounded by μ F_n.
    Stiction {
        /// k_t, N/m: the tangential spring between the point and its stick point.
        stiffness: f64,
        /// c_t, N s/m: the tangential damper.
        damping: f64,
    },
    /// Coulomb's law regularised over the slip velocity: F_t = −μ F_n v_x / √(v_x² + v_s²).
    Regularised {
        /// v_s, m/s.
        slip_velocity: f64,
    },
}

impl FrictionLaw {
    /// The default k_t, N/m: a point carrying 150 N of friction stretches 0.15 mm.
    pub const STICTION_STIFFNESS: f64 = 1e6;
    /// The default c_t, N s/m: the biped swaying on one foot's two springs (2 k_t against its
    /// 75 kg) damped at about 0.4 of critical.
    pub const STICTION_DAMPING: f64 = 5e3;
    /// The default v_s, m/s.
    pub const SLIP_VELOCITY: f64 = 0.01;

    /// The stick-point law with the default k_t and c_t.
    pub const STICTION: FrictionLaw = FrictionLaw::Stiction {
        stiffness: Self::STICTION_STIFFNESS,
        damping: Self::STICTION_DAMPING,
    };

    /// The regularised law with the default v_s.
    pub const REGULARISED: FrictionLaw = FrictionLaw::Regularised {
        slip_velocity: Self::SLIP_VELOCITY,
    };
}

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
    /// How friction acts below μ F_n.
    pub tangential: FrictionLaw,
}

impl Default for ContactModel {
    /// k = 1.1·10⁷ N/m^1.5 (a static sink of 1 mm under half the paper biped's weight on one
    /// point, 345 N), n = 1.5, c = 0.5 s/m, μ = 0.6 (the constraint block's default),
    /// [`FrictionLaw::STICTION`]. Stiffness and dissipation act on the foot's small mass
    /// (0.2 kg, and its rotation about the ankle): they set the integrator step (see the
    /// plant's tests).
    fn default() -> Self {
        ContactModel {
            stiffness: 1.1e7,
            exponent: 1.5,
            dissipation: 0.5,
            friction: 0.6,
            tangential: FrictionLaw::STICTION,
        }
    }
}

/// The derivatives of a point's force that the semi-implicit step treats implicitly.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ForceSlopes {
    /// ∂F_x/∂v_x and ∂F_y/∂v_y, N s/m (both ≤ 0).
    pub damping: [f64; 2],
    /// ∂F_x/∂x, N/m (≤ 0): the stick point's spring while the point sticks.
    pub stiffness: f64,
}

impl ContactModel {
    /// The force [F_x, F_y] of the floor on a point at height `height` (m) with velocity
    /// `velocity` (m/s) and `stretch` = x − x_a from its stick point (m; ignored by the
    /// regularised law), N. Zero above the floor; F_y ≥ 0 and |F_x| ≤ μ F_y always.
    #[inline]
    pub fn force(&self, height: f64, velocity: [f64; 2], stretch: f64) -> [f64; 2] {
        let normal = self.normal(height, velocity[1]);
        [self.tangential(normal, velocity[0], stretch), normal]
    }

    /// F_n of a point at height `height` (m) moving up at `vy` (m/s), N (≥ 0; 0 above the
    /// floor).
    #[inline]
    pub fn normal(&self, height: f64, vy: f64) -> f64 {
        if !(height < 0.0) {
            return 0.0;
        }
        (self.elastic(-height) * (1.0 - self.dissipation * vy)).max(0.0)
    }

    /// F_t under the normal force `normal` (N) of a point sliding at `vx` (m/s), `stretch` m
    /// from its stick point, N.
    #[inline]
    pub fn tangential(&self, normal: f64, vx: f64, stretch: f64) -> f64 {
        let limit = self.friction * normal;
        match self.tangential {
            FrictionLaw::Stiction { stiffness, damping } => {
                (-stiffness * stretch - damping * vx).clamp(-limit, limit)
            }
            FrictionLaw::Regularised { slip_velocity } => {
                -limit * vx / (vx * vx + slip_velocity * slip_velocity).sqrt()
            }
        }
    }

    /// The stick point of a point at floor x `x` whose normal force is `normal` (N), given
    /// the one it had (`anchor`): `None` off the floor (`normal` 0) and for the regularised
    /// law; a new contact sticks where it is; a stick point farther than μ F_n / k_t is dragged
    /// to that distance (the spring alone never exceeds Coulomb's bound).
    #[inline]
    pub fn stick_point(&self, x: f64, normal: f64, anchor: Option<f64>) -> Option<f64> {
        let FrictionLaw::Stiction { stiffness, .. } = self.tangential else {
            return None;
        };
        if !(normal > 0.0) {
            return None;
        }
        let a = anchor.unwrap_or(x);
        let reach = self.friction * normal / stiffness;
        Some(x - (x - a).clamp(-reach, reach))
    }

    /// The slopes of the force at a point (as [`Self::force`]): the regularised friction's
    /// viscous slope μ F_n v_s²/(v² + v_s²)^(3/2), or the sticking point's spring and damper
    /// (zero while it slides); and the normal force's k δⁿ c. Zero above the floor.
    #[inline]
    pub fn slopes(&self, height: f64, velocity: [f64; 2], stretch: f64) -> ForceSlopes {
        self.slopes_under(self.normal(height, velocity[1]), height, velocity, stretch)
    }

    /// [`Self::slopes`] with the point's normal force `normal` = `self.normal(height,
    /// velocity[1])` (N) already at hand, as the integrator has it from the contact.
    #[inline]
    pub fn slopes_under(
        &self,
        normal: f64,
        height: f64,
        velocity: [f64; 2],
        stretch: f64,
    ) -> ForceSlopes {
        if !(normal > 0.0) {
            return ForceSlopes::default();
        }
        let normal_slope = -self.elastic(-height) * self.dissipation;
        let v = velocity[0];
        match self.tangential {
            FrictionLaw::Stiction { stiffness, damping } => {
                let sticks = (stiffness * stretch + damping * v).abs() < self.friction * normal;
                let (c, k) = if sticks {
                    (-damping, -stiffness)
                } else {
                    (0.0, 0.0)
                };
                ForceSlopes {
                    damping: [c, normal_slope],
                    stiffness: k,
                }
            }
            FrictionLaw::Regularised { slip_velocity: vs } => {
                let r = v * v + vs * vs;
                ForceSlopes {
                    damping: [
                        -self.friction * normal * vs * vs / (r * r.sqrt()),
                        normal_slope,
                    ],
                    stiffness: 0.0,
                }
            }
        }
    }

    /// The energy stored in the floor at a point `depth` m deep and `stretch` m from its
    /// stick point, J: k δⁿ⁺¹/(n + 1) + ½ k_t s² (the spring of the stick point).
    pub fn stored_energy(&self, depth: f64, stretch: f64) -> f64 {
        let depth = depth.max(0.0);
        let normal = self.stiffness * depth.powf(self.exponent + 1.0) / (self.exponent + 1.0);
        match self.tangential {
            FrictionLaw::Stiction { stiffness, .. } => normal + 0.5 * stiffness * stretch * stretch,
            FrictionLaw::Regularised { .. } => normal,
        }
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

    fn laws() -> [ContactModel; 2] {
        let regularised = ContactModel {
            tangential: FrictionLaw::REGULARISED,
            ..ContactModel::default()
        };
        [ContactModel::default(), regularised]
    }

    #[test]
    fn the_floor_pushes_never_pulls_and_friction_is_bounded() {
        for c in laws() {
            for h in [-0.01, -0.001, -1e-5, 0.0, 1e-4] {
                for vy in [-2.0, -0.1, 0.0, 0.1, 0.6, 5.0] {
                    for vx in [-3.0, -0.01, 0.0, 0.002, 1.0] {
                        for s in [-1e-2, -1e-4, 0.0, 3e-5, 1e-3] {
                            let [fx, fy] = c.force(h, [vx, vy], s);
                            assert!(fy >= 0.0, "pull at h {h}, v ({vx}, {vy})");
                            assert!(fx.abs() <= c.friction * fy, "friction {fx} over μ {fy}");
                            if h >= 0.0 {
                                assert_eq!([fx, fy], [0.0, 0.0]);
                            }
                        }
                        // without a stretch friction opposes slip
                        let [fx, _] = c.force(h, [vx, vy], 0.0);
                        assert!(fx * vx <= 0.0);
                    }
                }
            }
        }
    }

    #[test]
    fn at_rest_the_static_depth_carries_the_load() {
        let c = ContactModel::default();
        let depth = c.static_depth(345.0);
        assert!((depth - 1e-3).abs() < 2e-5, "{depth}");
        let [_, fy] = c.force(-depth, [0.0, 0.0], 0.0);
        assert!((fy - 345.0).abs() < 1e-9 * 345.0);
    }

    /// Hunt–Crossley dissipates: over a closed loop in and out of the floor at equal speeds
    /// the force is larger going in than coming out.
    #[test]
    fn pressing_in_takes_more_force_than_coming_out() {
        let c = ContactModel::default();
        let (fin, fout) = (
            c.force(-5e-4, [0.0, -0.1], 0.0),
            c.force(-5e-4, [0.0, 0.1], 0.0),
        );
        assert!(fin[1] > fout[1] && fout[1] > 0.0);
    }

    /// The stick point: set where a point enters, kept within μ F_n / k_t (dragged beyond),
    /// forgotten off the floor; the regularised law has none.
    #[test]
    fn the_stick_point_follows_only_beyond_coulombs_bound() {
        let c = ContactModel::default();
        let FrictionLaw::Stiction { stiffness, .. } = c.tangential else {
            unreachable!()
        };
        assert_eq!(c.stick_point(0.3, 100.0, None), Some(0.3));
        let reach = c.friction * 100.0 / stiffness;
        assert_eq!(
            c.stick_point(0.3, 100.0, Some(0.3 - 0.5 * reach)),
            Some(0.3 - 0.5 * reach)
        );
        let dragged = c.stick_point(0.3, 100.0, Some(0.3 - 2.0 * reach)).unwrap();
        assert!((0.3 - dragged - reach).abs() < 1e-15);
        // the spring alone then carries exactly μ F_n
        let fx = c.tangential(100.0, 0.0, 0.3 - dragged);
        assert!((fx + c.friction * 100.0).abs() < 1e-9);
        assert_eq!(c.stick_point(0.3, 0.0, Some(0.3)), None);
        assert_eq!(laws()[1].stick_point(0.3, 100.0, Some(0.3)), None);
    }

    /// The slopes are the force's derivatives (central differences) where the law is smooth.
    #[test]
    fn the_slopes_are_the_forces_derivatives() {
        for c in laws() {
            for (h, v, s) in [(-1e-3, [0.002, -0.01], 2e-5), (-5e-4, [0.3, 0.02], 0.0)] {
                let slopes = c.slopes(h, v, s);
                let e = 1e-7;
                let dvx = (c.force(h, [v[0] + e, v[1]], s)[0] - c.force(h, [v[0] - e, v[1]], s)[0])
                    / (2.0 * e);
                let dvy = (c.force(h, [v[0], v[1] + e], s)[1] - c.force(h, [v[0], v[1] - e], s)[1])
                    / (2.0 * e);
                let ds = (c.force(h, v, s + 1e-9)[0] - c.force(h, v, s - 1e-9)[0]) / 2e-9;
                let scale = 1.0 + dvx.abs();
                assert!(
                    (slopes.damping[0] - dvx).abs() < 1e-5 * scale,
                    "{slopes:?} {dvx}"
                );
                assert!((slopes.damping[1] - dvy).abs() < 1e-5 * (1.0 + dvy.abs()));
                // ∂F_x/∂x = −∂F_x/∂x_a = ∂F_x/∂s
                assert!(
                    (slopes.stiffness - ds).abs() < 1e-5 * (1.0 + ds.abs()),
                    "{ds}"
                );
            }
        }
    }
}
