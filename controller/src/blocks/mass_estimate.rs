//! The mass estimate — an addition to the inverse dynamics and the ZMP (constraint) block, not
//! in the paper.
//!
//! A robot can be heavier or lighter as a whole than its model file says: a battery or a
//! payload spread over the bodies, or, in an exoskeleton, the wearer, whose segment masses
//! anthropometric tables give as fixed fractions of a body mass known only roughly. With
//! every body's mass and inertia scaled by one factor π (the centres of mass where they were),
//! the equations of motion scale as a whole: M → πM, f → πf, and the ground reaction's
//! coefficients (M_O, F_y, F_x) → π times the model's. The ZMP, M_O / F_y, does not change; the
//! torques the robot needs do.
//!
//! π is read from the vertical momentum balance, F_y = π m (g + ÿ_cm): F_y the feet's measured
//! vertical force (sole force sensors, [`crate::Controller::set_foot_loads`]), m and g the
//! model's total mass and gravity, ÿ_cm the centre of mass's vertical acceleration, which a
//! uniform scale leaves as the model's geometry gives it. Both sides pass through one
//! first-order low-pass LP of time constant τ, started from 0 at the first sample so that both
//! weigh the same samples: LP(F_y) = π m (g LP(1) + LP(ÿ_cm)) exactly, and LP(ÿ_cm) =
//! (ẏ_cm − LP'(ẏ_cm)) / τ, LP' the same low-pass started from ẏ_cm's first sample — no
//! acceleration is differenced:
//!
//! π̂ = LP(F_y) / (m (g LP(1) + (ẏ_cm − LP'(ẏ_cm)) / τ)).
//!
//! For a uniformly scaled robot whose force samples are the mean over their ticks this is
//! exact at every sample. π̂ stays 1 until the samples carry [`MASS_ESTIMATE_SHARE`] of the
//! filters' weight, LP(1) (a floor that gives bounces the robot at the start). A tick without a
//! force (a leg exchange on the rigid-foot plant, whose impact changes ẏ_cm at once and has no
//! sampled force) and the first tick after a leg exchange ([`MassEstimate::relabel`]: ẏ_cm is
//! then the other chain's, and on a floor that gives the landing foot still sinks) move
//! LP'(ẏ_cm) with ẏ_cm, so that the velocity's jump is not read as an acceleration. π̂ is held
//! where the filtered weight term is below a fifth of m g LP(1) (a robot falling freely tells
//! nothing about its mass) and on non-finite input, and kept within [`MASS_SCALE_RANGE`]. A
//! vertical push, or a load in a hand pressing down, is read as mass: the estimate is of the
//! weight the feet carry. On a floor that gives, the robot bounces on it at its landings (tens
//! of Hz, a millimetre) and the model's ẏ_cm, relative to the stance ankle, misses that: π̂
//! then moves by a few per cent about the truth for some tens of ms, and by about 0.5 % on
//! average.
//!
//! The terms are corrected by [`MassEstimate::correction`], π̂ moved towards 1 by
//! [`MASS_DEADBAND`]: on the model's own robot (π̂ within 3e-4 of 1 on the rigid foot) the
//! controller is the one without the estimate, to the bit, and a correction begins continuously
//! where π̂ leaves the band. Where the extra mass sits, the feet's force does not say: the
//! robot's engineer states it ([`MassDistribution`]).

use crate::model::{DOF, ModelParameters, TickTerms, dot};

/// The range π̂ is kept within: a quarter to four times the model's mass.
pub const MASS_SCALE_RANGE: [f64; 2] = [0.25, 4.0];

/// The mass estimate's dead band: the terms are corrected by π̂ moved towards 1 by this much
/// ([`MassEstimate::correction`]), so that within it they are the model's own (the model's own
/// robot reads 1 to 3e-4 on the rigid foot, and its run is the run without the estimate).
pub const MASS_DEADBAND: f64 = 0.005;

/// The filtered weight term below this share of m g LP(1) holds the estimate.
const LEAST_WEIGHT_SHARE: f64 = 0.2;

/// π̂ stays 1 until the samples carry this share of the filters' weight, LP(1) (0.1: 53 ms at
/// τ = 0.5 s): a floor that gives bounces the robot at the start, and a few samples of it are
/// not its weight.
pub const MASS_ESTIMATE_SHARE: f64 = 0.1;

/// The estimate π̂ and the filters' state (see the module docs). `Copy`, allocation-free;
/// [`MassEstimate::default`] is π̂ = 1 before any sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassEstimate {
    /// π̂, the robot's masses over the model's.
    scale: f64,
    /// The filters, from the first sample on.
    filters: Option<Filters>,
    /// The next sample follows a leg exchange.
    relabelled: bool,
}

/// The filters' state after a sample: each low-pass starts from 0 at the first sample, so
/// that the force's and the weight term's filters weigh the same samples alike.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Filters {
    /// The last sample's time, s.
    t: f64,
    /// The last sample's ẏ_cm, m/s.
    velocity: f64,
    /// LP(F_y), N.
    force: f64,
    /// LP'(ẏ_cm), m/s (shifted by the jumps not filtered): (ẏ_cm − this) / τ is LP(ÿ_cm).
    velocity_low: f64,
    /// LP(1): the share of the filters' weight the samples so far carry.
    unit: f64,
}

impl Default for MassEstimate {
    fn default() -> Self {
        MassEstimate {
            scale: 1.0,
            filters: None,
            relabelled: false,
        }
    }
}

impl MassEstimate {
    /// π̂: the robot's masses over the model's (1 until the samples carry
    /// [`MASS_ESTIMATE_SHARE`] of the filters' weight).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The factor the terms are corrected by: π̂ moved towards 1 by [`MASS_DEADBAND`], exactly 1
    /// within it (continuous: no jump where π̂ leaves the band).
    pub fn correction(&self) -> f64 {
        let e = self.scale - 1.0;
        1.0 + e.signum() * (e.abs() - MASS_DEADBAND).max(0.0)
    }

    /// The legs were exchanged: the next sample's ẏ_cm is of the other chain, its change not
    /// an acceleration.
    pub fn relabel(&mut self) {
        self.relabelled = true;
    }

    /// One sample at `t` (s): the feet's measured vertical force `force` (N) since the last
    /// sample (`None`: not measured), the centre of mass's vertical velocity `velocity` (m/s,
    /// the model's at the measured state), the model's total mass `mass` (kg) and `gravity`
    /// (m/s²), the filters' time constant `tau` (s). The first sample starts the filters.
    /// Returns π̂.
    pub fn observe(
        &mut self,
        t: f64,
        force: Option<f64>,
        velocity: f64,
        (mass, gravity): (f64, f64),
        tau: f64,
    ) -> f64 {
        let weight = mass * gravity;
        if !(t.is_finite() && velocity.is_finite() && weight > 0.0 && tau > 0.0) {
            return self.scale;
        }
        let Some(last) = self.filters else {
            self.filters = Some(Filters {
                t,
                velocity,
                force: 0.0,
                velocity_low: velocity,
                unit: 0.0,
            });
            self.relabelled = false;
            return self.scale;
        };
        let dt = t - last.t;
        if !(dt > 0.0) {
            return self.scale;
        }
        let relabelled = core::mem::take(&mut self.relabelled);
        let Some(force) = force.filter(|f| f.is_finite() && !relabelled) else {
            // the velocity's change is not filtered as an acceleration
            self.filters = Some(Filters {
                t,
                velocity,
                velocity_low: last.velocity_low + (velocity - last.velocity),
                ..last
            });
            return self.scale;
        };
        let k = dt / (tau + dt);
        let next = Filters {
            t,
            velocity,
            force: last.force + k * (force - last.force),
            velocity_low: last.velocity_low + k * (velocity - last.velocity_low),
            unit: last.unit + k * (1.0 - last.unit),
        };
        self.filters = Some(next);
        // m (g LP(1) + LP(ÿ_cm)): the weight term under the same filter as the force
        let model = mass * (gravity * next.unit + (next.velocity - next.velocity_low) / tau);
        if next.unit >= MASS_ESTIMATE_SHARE && model >= LEAST_WEIGHT_SHARE * weight * next.unit {
            self.update(next.force / model);
        }
        self.scale
    }

    /// π̂ set to `scale` within [`MASS_SCALE_RANGE`], held if not finite.
    fn update(&mut self, scale: f64) {
        if scale.is_finite() {
            self.scale = scale.clamp(MASS_SCALE_RANGE[0], MASS_SCALE_RANGE[1]);
        }
    }
}

/// Where the mass the estimate finds beyond the model's sits: the estimate reads the total from
/// the feet's vertical force, not its distribution, which the robot's engineer states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MassDistribution {
    /// Every body by the factor π̂, mass and inertia (a wearer, a battery spread over the
    /// bodies): M, f and the ground reaction's coefficients times π̂.
    #[default]
    Uniform,
    /// All of it a point mass (π̂ − 1) m at the trunk's centre of mass (a payload carried on
    /// the trunk), the legs as the model has them.
    Trunk,
}

impl MassDistribution {
    /// The terms of the model (`parameters`; its [`TickTerms`] `terms` at rates `w`, rad/s)
    /// corrected to a robot `scale` times the model's total mass, distributed as `self`
    /// says; the kinematics (p, J, J̇ω) as they are.
    pub fn apply(
        self,
        terms: &mut TickTerms,
        w: &[f64; DOF],
        scale: f64,
        parameters: &ModelParameters,
    ) {
        match self {
            MassDistribution::Uniform => scale_dynamics(terms, scale),
            MassDistribution::Trunk => add_trunk_mass(
                terms,
                w,
                (scale - 1.0) * parameters.total_mass,
                (parameters.trunk.com, parameters.gravity),
            ),
        }
    }
}

/// M, f and the ground reaction's coefficients of `terms` times `scale`.
fn scale_dynamics(terms: &mut TickTerms, scale: f64) {
    for row in &mut terms.mass {
        for v in row {
            *v *= scale;
        }
    }
    let z = &mut terms.zmp;
    for k in 0..DOF {
        terms.forces[k] *= scale;
        z.moment[k] *= scale;
        z.vertical[k] *= scale;
        z.horizontal[k] *= scale;
    }
    z.moment0 *= scale;
    z.vertical0 *= scale;
    z.horizontal0 *= scale;
}

/// A point of the chain: position (m), ∂p/∂q (m/rad) and J̇ω (m/s²).
struct ChainPoint {
    position: [f64; 2],
    jacobian: [[f64; DOF]; 2],
    bias: [f64; 2],
}

/// The trunk's centre of mass at `com` (m) from the pelvis (task coordinates 0, 1) along the
/// trunk's axis (−sin θ3, cos θ3) (θ3: task coordinate 2), at rates `w` (rad/s), from the
/// task terms.
fn trunk_point(terms: &TickTerms, w: &[f64; DOF], com: f64) -> ChainPoint {
    let (s, c) = (libm::sin(terms.task[2]), libm::cos(terms.task[2]));
    let j = &terms.jacobian;
    let rate = dot(&j[2], w);
    ChainPoint {
        position: [terms.task[0] - com * s, terms.task[1] + com * c],
        jacobian: [
            core::array::from_fn(|k| j[0][k] - com * c * j[2][k]),
            core::array::from_fn(|k| j[1][k] - com * s * j[2][k]),
        ],
        bias: [
            terms.task_bias[0] - com * (c * terms.task_bias[2] - s * rate * rate),
            terms.task_bias[1] - com * (s * terms.task_bias[2] + c * rate * rate),
        ],
    }
}

/// A point mass `mass` (kg) at the trunk's centre of mass (`com` m up the trunk from the
/// pelvis; gravity `g` m/s²) added to `terms`: M += m Jᵀ J, f −= m Jᵀ (J̇ω + g ŷ), and its
/// share of the ground reaction (M_O, F_y, F_x).
fn add_trunk_mass(terms: &mut TickTerms, w: &[f64; DOF], mass: f64, (com, g): (f64, f64)) {
    let ChainPoint {
        position: p,
        jacobian: j,
        bias: b,
    } = trunk_point(terms, w, com);
    for r in 0..DOF {
        for c in 0..DOF {
            terms.mass[r][c] += mass * (j[0][r] * j[0][c] + j[1][r] * j[1][c]);
        }
        terms.forces[r] -= mass * (j[0][r] * b[0] + j[1][r] * (b[1] + g));
    }
    let z = &mut terms.zmp;
    for k in 0..DOF {
        z.moment[k] += mass * (p[0] * j[1][k] - p[1] * j[0][k]);
        z.vertical[k] += mass * j[1][k];
        z.horizontal[k] += mass * j[0][k];
    }
    z.moment0 += mass * (p[0] * (b[1] + g) - p[1] * b[0]);
    z.vertical0 += mass * (b[1] + g);
    z.horizontal0 += mass * b[0];
}

#[cfg(test)]
mod tests {
    use super::*;

    const MASS: f64 = 70.0;
    const G: f64 = 9.81;
    const DT: f64 = 0.001;

    /// The centre of mass's vertical velocity of a bobbing walk, m/s, at `t` (s).
    fn bobbing(t: f64) -> f64 {
        0.05 * libm::sin(9.0 * t) + 0.02 * libm::cos(23.0 * t)
    }

    /// The estimate after `ticks` ticks of a robot `scale` times the model's mass whose
    /// feet's force each tick is the momentum balance's mean over the tick before it.
    fn estimated(scale: f64, ticks: usize, tau: f64) -> f64 {
        let mut e = MassEstimate::default();
        let mut v = bobbing(0.0);
        e.observe(0.0, None, v, (MASS, G), tau);
        for k in 1..=ticks {
            let t = k as f64 * DT;
            let next = bobbing(t);
            let force = scale * MASS * (G + (next - v) / DT);
            v = next;
            e.observe(t, Some(force), v, (MASS, G), tau);
        }
        e.scale()
    }

    /// Ticks until the samples carry [`MASS_ESTIMATE_SHARE`] at τ = 0.5 s and 1 ms.
    fn held() -> usize {
        (libm::log(1.0 - MASS_ESTIMATE_SHARE) / libm::log(0.5 / (0.5 + DT))).ceil() as usize
    }

    #[test]
    fn a_uniformly_heavier_robot_is_read_exactly_from_its_momentum_balance() {
        for scale in [0.6, 1.0, 1.37, 1.8] {
            // exact from the first sample on: the filter's value on ÿ is the one on the force's
            for ticks in [held(), 500, 5000] {
                let e = estimated(scale, ticks, 0.5);
                assert!((e - scale).abs() < 1e-9, "{scale} after {ticks}: {e}");
            }
        }
    }

    #[test]
    fn the_estimate_is_one_until_the_samples_carry_their_share() {
        // 53 ticks at 1 kHz and τ = 0.5 s
        assert_eq!(held(), 53);
        assert_eq!(estimated(1.5, held() - 1, 0.5), 1.0);
        assert!((estimated(1.5, held(), 0.5) - 1.5).abs() < 1e-9);
    }

    /// A velocity jump within a tick without a force (an impact) or across a leg exchange (the
    /// other chain's ẏ_cm) is not read as an acceleration.
    #[test]
    fn a_velocity_jump_without_a_force_or_at_an_exchange_is_not_an_acceleration() {
        for relabel in [false, true] {
            let mut e = MassEstimate::default();
            let (scale, mut v) = (1.3, 0.0);
            for k in 0..=2000 {
                let t = k as f64 * DT;
                let force = (relabel || k != 1000).then_some(scale * MASS * G);
                if k == 1000 {
                    v -= 0.2;
                    if relabel {
                        e.relabel();
                    }
                }
                e.observe(t, force, v, (MASS, G), 0.5);
            }
            assert!((e.scale() - scale).abs() < 1e-9, "{relabel}: {}", e.scale());
        }
    }

    #[test]
    fn free_fall_and_bad_input_hold_the_estimate() {
        let mut e = MassEstimate::default();
        e.observe(0.0, None, 0.0, (MASS, G), 0.5);
        for k in 1..=held() {
            e.observe(k as f64 * DT, Some(1.1 * MASS * G), 0.0, (MASS, G), 0.5);
        }
        assert!((e.scale() - 1.1).abs() < 1e-12, "{}", e.scale());
        // falling freely: no force, ÿ = −g
        let mut v = 0.0;
        for k in held() + 1..held() + 1000 {
            v -= G * DT;
            e.observe(k as f64 * DT, Some(0.0), v, (MASS, G), 0.5);
            assert!((e.scale() - 1.1).abs() < 1e-12, "tick {k}: {}", e.scale());
        }
        let held = e.scale();
        for (t, f, v) in [
            (10.0, Some(f64::NAN), 0.0),
            (10.1, Some(1e300), f64::INFINITY),
            (f64::NAN, Some(700.0), 0.0),
            (0.5, Some(700.0), 0.0), // back in time
        ] {
            assert_eq!(e.observe(t, f, v, (MASS, G), 0.5), held);
        }
        assert_eq!(e.observe(20.0, Some(700.0), 0.0, (MASS, G), 0.0), held);
        assert_eq!(e.observe(20.0, Some(700.0), 0.0, (0.0, G), 0.5), held);
    }

    #[test]
    fn the_correction_is_one_within_the_dead_band_and_continuous_beyond() {
        let at = |scale: f64| {
            MassEstimate {
                scale,
                ..MassEstimate::default()
            }
            .correction()
        };
        for s in [1.0, 1.0 + MASS_DEADBAND, 1.0 - MASS_DEADBAND, 1.001, 0.999] {
            assert_eq!(at(s), 1.0, "{s}");
        }
        for s in [1.3, 0.7, 1.0 + 2.0 * MASS_DEADBAND] {
            let want = s - MASS_DEADBAND * (s - 1.0).signum();
            assert!((at(s) - want).abs() < 1e-15, "{s}: {}", at(s));
        }
        let h = 1e-9;
        let edge = 1.0 + MASS_DEADBAND;
        assert!((at(edge + h) - 1.0).abs() < 2.0 * h);
    }

    #[test]
    fn the_estimate_stays_within_its_range() {
        for (force, bound) in [
            (100.0 * MASS * G, MASS_SCALE_RANGE[1]),
            (1e-3, MASS_SCALE_RANGE[0]),
        ] {
            let mut e = MassEstimate::default();
            for k in 0..=held() {
                e.observe(k as f64 * DT, Some(force), 0.0, (MASS, G), 0.5);
            }
            assert_eq!(e.scale(), bound);
        }
    }
}
