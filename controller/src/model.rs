//! The interface between the generated model functions and the controller.
//!
//! `build.rs` generates, for every file of `models/`, a module of [`crate::models`] with flat
//! functions and a unit type implementing [`BipedModel`]. The controller and the simulated robot
//! only see this trait, so the controller's nominal model and the simulated "real robot" can be
//! different models.
//!
//! Conventions (the same as the generated code's header): origin at the stance ankle O on the
//! floor, +x forward, +y up, angles counter-clockwise positive, SI units; q = 0 is the upright
//! biped with straight legs and level feet. Joint order q1..q6: stance ankle, stance knee, stance
//! hip, swing hip, swing knee, swing ankle (relative angles). Body k = 1..6 (stance shank, stance
//! thigh, trunk, swing thigh, swing shank, swing foot) has the absolute angle θ_k = q1 + … + qk.

/// Number of joints (generalized coordinates).
pub const DOF: usize = 6;

/// Number of coordinates of the floating-base biped: x_O, y_O (the stance ankle's position in
/// the floor frame, m), θ0 (the stance foot's absolute angle, rad; 0 = level), θ1..θ6 (the other
/// bodies' absolute angles, as in [`Trig`]). Generalized speeds: their rates. A joint torque
/// T_k (q_k = θ_k − θ_(k−1)) is the generalized force +T_k at θ_k and −T_k at θ_(k−1); a force F
/// at a point p is (∂p/∂(x_O, y_O, θ0..θ6))ᵀ F. With x_O, y_O, θ0 held, rows and columns 4..9 are
/// the fixed-stance [`BipedModel::absolute_mass_matrix`] and [`BipedModel::absolute_forces`].
pub const FLOATING_DOF: usize = DOF + 3;

/// Sines, cosines and values of the six absolute body angles θ_k = q_1 + … + q_k, rad.
///
/// Computed once per control tick ([`Trig::new`], six [`crate::sin_cos`] calls) and
/// passed to every generated function, which are then plain arithmetic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trig {
    /// sin θ_k, k = 1..6.
    pub sin: [f64; DOF],
    /// cos θ_k, k = 1..6.
    pub cos: [f64; DOF],
    /// θ_k, rad, k = 1..6.
    pub angle: [f64; DOF],
}

impl Trig {
    /// Computes the absolute angles of joint angles `q` (rad, order q1..q6) and their sines and
    /// cosines.
    #[inline]
    pub fn new(q: &[f64; DOF]) -> Trig {
        let angle = absolute(q);
        let (sin, cos) = crate::trig::sin_cos_n(&angle);
        Trig { sin, cos, angle }
    }
}

impl Trig {
    /// The sines and cosines at q + dq from those at q (`self`), by the angle-addition
    /// formulas with the sines and cosines of the small increments Δθ_k of the absolute angles
    /// (no range reduction, short Taylor polynomials): cheaper than
    /// [`Trig::new`] for an integrator stage, and as accurate (a few ulp, tested). Falls back
    /// to [`Trig::new`] when some |Δθ_k| > 1/8 rad.
    #[inline]
    pub fn advanced(&self, q: &[f64; DOF], dq: &[f64; DOF]) -> Trig {
        let delta = absolute(dq);
        let small = delta
            .iter()
            .fold(true, |ok, d| ok & (d.abs() <= crate::trig::SMALL_ANGLE));
        if !small {
            return Trig::new(&core::array::from_fn(|i| q[i] + dq[i]));
        }
        let (sd, cd) = crate::trig::sin_cos_small_n(&delta);
        let mut next = Trig {
            sin: [0.0; DOF],
            cos: [0.0; DOF],
            angle: [0.0; DOF],
        };
        for k in 0..DOF {
            next.sin[k] = self.sin[k] * cd[k] + self.cos[k] * sd[k];
            next.cos[k] = self.cos[k] * cd[k] - self.sin[k] * sd[k];
            next.angle[k] = self.angle[k] + delta[k];
        }
        next
    }
}

/// Prefix sums: absolute angles (or rates) of relative joint angles (or rates).
#[inline]
pub fn absolute(q: &[f64; DOF]) -> [f64; DOF] {
    let mut a = [0.0; DOF];
    let mut sum = 0.0;
    for k in 0..DOF {
        sum += q[k];
        a[k] = sum;
    }
    a
}

/// Differences: relative joint angles (or rates) of absolute angles (or rates).
#[inline]
pub fn relative(a: &[f64; DOF]) -> [f64; DOF] {
    let mut q = [0.0; DOF];
    let mut prev = 0.0;
    for k in 0..DOF {
        q[k] = a[k] - prev;
        prev = a[k];
    }
    q
}

/// The ground reaction on the stance foot as affine functions of the joint accelerations ω̇.
///
/// Moment about the stance ankle O: M_O = moment·ω̇ + moment0 (N m); vertical force
/// F_y = vertical·ω̇ + vertical0 (N); horizontal force F_x = horizontal·ω̇ + horizontal0 (N).
/// The zero-moment point is x_zmp = M_O / F_y (m, relative to O).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ZmpCoefficients {
    /// ∂M_O/∂ω̇_j, N m s².
    pub moment: [f64; DOF],
    /// M_O at ω̇ = 0, N m.
    pub moment0: f64,
    /// ∂F_y/∂ω̇_j, N s².
    pub vertical: [f64; DOF],
    /// F_y at ω̇ = 0, N.
    pub vertical0: f64,
    /// ∂F_x/∂ω̇_j, N s².
    pub horizontal: [f64; DOF],
    /// F_x at ω̇ = 0, N.
    pub horizontal0: f64,
}

impl ZmpCoefficients {
    /// The moment about O, N m, for accelerations `dw` (rad/s²).
    #[inline]
    pub fn moment_at(&self, dw: &[f64; DOF]) -> f64 {
        dot(&self.moment, dw) + self.moment0
    }

    /// The vertical ground reaction F_y, N, for accelerations `dw`.
    #[inline]
    pub fn vertical_at(&self, dw: &[f64; DOF]) -> f64 {
        dot(&self.vertical, dw) + self.vertical0
    }

    /// The horizontal ground reaction F_x, N, for accelerations `dw`.
    #[inline]
    pub fn horizontal_at(&self, dw: &[f64; DOF]) -> f64 {
        dot(&self.horizontal, dw) + self.horizontal0
    }

    /// x of the zero-moment point, m relative to O, or `None` when F_y ≤ 0 (the foot would lift).
    #[inline]
    pub fn zmp_at(&self, dw: &[f64; DOF]) -> Option<f64> {
        zmp(self.moment_at(dw), self.vertical_at(dw))
    }
}

/// The zero-moment point x_zmp = M_O / F_y (m, relative to O) of a ground reaction with moment
/// `moment` about O (N m) and vertical force `vertical` (N); `None` when F_y ≤ 0 (or NaN):
/// the foot would lift and no ZMP exists. The one definition every part of the project uses.
#[inline]
pub fn zmp(moment: f64, vertical: f64) -> Option<f64> {
    (vertical > 0.0).then(|| moment / vertical)
}

/// The vertical ground reaction as an affine function of the absolute angular accelerations
/// θ̈_k = ω̇_1 + … + ω̇_k (the output of [`BipedModel::absolute_vertical_reaction`]):
/// F_y = vertical·θ̈ + vertical0, N. The plant's integrator stages have θ̈ at hand.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VerticalReaction {
    /// ∂F_y/∂θ̈_k, N s², body k = 1..6.
    pub vertical: [f64; DOF],
    /// F_y at θ̈ = 0, N.
    pub vertical0: f64,
}

impl VerticalReaction {
    /// F_y, N, for absolute angular accelerations `ddtheta` (rad/s²).
    #[inline]
    pub fn at(&self, ddtheta: &[f64; DOF]) -> f64 {
        dot(&self.vertical, ddtheta) + self.vertical0
    }
}

/// Dot product of two 6-vectors.
#[inline]
pub fn dot(a: &[f64; DOF], b: &[f64; DOF]) -> f64 {
    // from the first product, not from 0.0: the same sum (but for the sign of a zero) with one
    // addition fewer, which the compiler may not drop itself (0.0 + x is not x for x = −0.0)
    let mut s = a[0] * b[0];
    for k in 1..DOF {
        s += a[k] * b[k];
    }
    s
}

/// Whether every entry of `x` is finite, with one comparison: x − x is 0 for finite x and NaN
/// for ±∞ and NaN, so the differences sum to 0 exactly when every entry is finite. No branch
/// per entry, unlike `x.iter().all(|v| v.is_finite())` (measured in benches/README.md).
#[inline]
pub fn all_finite<const N: usize>(x: &[f64; N]) -> bool {
    let mut s = 0.0;
    for v in x {
        #[allow(clippy::eq_op)] // v − v is the probe: 0 or NaN
        {
            s += v - v;
        }
    }
    s == 0.0
}

/// Centre of mass of the seven bodies relative to O.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CentreOfMass {
    /// (x, y), m.
    pub position: [f64; 2],
    /// (vx, vy), m/s.
    pub velocity: [f64; 2],
}

/// Kinetic and potential energy, J (potential zero at floor height).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Energy {
    /// ½ Σ (m v² + I θ̇²), J.
    pub kinetic: f64,
    /// Σ m g y, J.
    pub potential: f64,
}

/// Every model term of one control tick (the output of [`BipedModel::tick_terms`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TickTerms {
    /// Task coordinates p: pelvis x, pelvis y (m), trunk θ3 (rad), swing ankle x, y (m),
    /// swing foot θ6 (rad), relative to O.
    pub task: [f64; DOF],
    /// J = ∂p/∂q, row = task coordinate, column = joint.
    pub jacobian: [[f64; DOF]; DOF],
    /// J̇ω, task accelerations at ω̇ = 0 (m/s², rad/s²).
    pub task_bias: [f64; DOF],
    /// M(q) of eq. (1), kg m².
    pub mass: [[f64; DOF]; DOF],
    /// f(q, ω) of eq. (1), N m.
    pub forces: [f64; DOF],
    /// Ground-reaction coefficients (moment, vertical and horizontal force; the ZMP-planes).
    pub zmp: ZmpCoefficients,
}

/// Mass and geometry of one straight segment, as generated from the model file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentParameters {
    /// kg.
    pub mass: f64,
    /// Joint to joint (trunk: hip to top), m.
    pub length: f64,
    /// Centre of mass from the proximal joint (ankle, knee, hip), m.
    pub com: f64,
    /// About the centre of mass, kg m².
    pub inertia: f64,
}

/// Mass and geometry of a foot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootParameters {
    /// kg.
    pub mass: f64,
    /// Centre of mass in the foot frame from the ankle, m.
    pub com_x: f64,
    /// Centre of mass in the foot frame from the ankle, m.
    pub com_y: f64,
    /// About the centre of mass, kg m².
    pub inertia: f64,
}

/// The limits of one joint kind of both legs (see [`JointLimits`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// Smallest and largest anatomical angle, rad.
    pub angle: [f64; 2],
    /// Largest |torque|, N m.
    pub torque: f64,
}

/// The joint limits of both legs, from the model file's `[limits]`. Angles are anatomical, the
/// same for either leg: ankle dorsiflexion (foot angle minus shank angle, + toes up), knee
/// flexion (thigh angle minus shank angle: 0 straight, + the knee in front of the ankle–hip
/// line), hip flexion (thigh angle, hip to knee, minus trunk angle: + the thigh forward). See
/// [`JointLimits::anatomical_sign`] for their relation to q1..q6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Ankle dorsiflexion.
    pub ankle: JointLimit,
    /// Knee flexion.
    pub knee: JointLimit,
    /// Hip flexion.
    pub hip: JointLimit,
}

impl JointLimits {
    /// The anatomical angle of joint k is `ANATOMICAL_SIGN[k] · q_k` (stance ankle, knee, hip,
    /// swing hip, knee, ankle): the two legs' chains run in opposite directions.
    pub const ANATOMICAL_SIGN: [f64; DOF] = [-1.0, 1.0, -1.0, 1.0, -1.0, 1.0];

    /// The limit of joint k = 0..5 (q1..q6).
    pub fn joint(&self, k: usize) -> &JointLimit {
        match k {
            0 | 5 => &self.ankle,
            1 | 4 => &self.knee,
            _ => &self.hip,
        }
    }

    /// The sign s_k with anatomical angle = s_k q_k (see [`Self::ANATOMICAL_SIGN`]).
    pub fn anatomical_sign(k: usize) -> f64 {
        Self::ANATOMICAL_SIGN[k]
    }
}

/// The body parameters a model was generated from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelParameters {
    /// The model's name (its file name in `models/`).
    pub name: &'static str,
    /// The model file's name.
    pub source: &'static str,
    /// SHA-256 of the model file.
    pub source_sha256: &'static str,
    /// m/s², along -y.
    pub gravity: f64,
    /// Lower legs.
    pub shank: SegmentParameters,
    /// Upper legs.
    pub thigh: SegmentParameters,
    /// Trunk.
    pub trunk: SegmentParameters,
    /// Feet.
    pub foot: FootParameters,
    /// Rear footprint edge, m in the foot frame (paper's x_min).
    pub footprint_min: f64,
    /// Front footprint edge, m in the foot frame (paper's x_max).
    pub footprint_max: f64,
    /// Joint angle and torque limits.
    pub limits: JointLimits,
    /// Sum of the seven masses, kg.
    pub total_mass: f64,
}

impl ModelParameters {
    /// Ankle-to-hip length of a straight leg, m.
    pub fn leg_length(&self) -> f64 {
        self.shank.length + self.thigh.length
    }
}

/// A generated biped model: the symbolic derivation of `models/NAME.toml`, as flat functions.
///
/// Every method is implemented by generated straight-line code (see the `@generated` modules
/// of [`crate::models`]); none allocates, loops or calls trigonometric functions.
pub trait BipedModel: Sync {
    /// The parameters the model was generated from.
    fn parameters(&self) -> &'static ModelParameters;
    /// Task coordinates p(q): pelvis x, y (m), trunk θ3 (rad), swing ankle x, y (m), swing foot
    /// θ6 (rad), relative to O.
    fn task_coordinates(&self, trig: &Trig) -> [f64; DOF];
    /// Task Jacobian J = ∂p/∂q (row: task coordinate, column: joint).
    fn task_jacobian(&self, trig: &Trig) -> [[f64; DOF]; DOF];
    /// J̇ω: task accelerations at ω̇ = 0 for joint rates `w` (rad/s).
    fn task_bias(&self, trig: &Trig, w: &[f64; DOF]) -> [f64; DOF];
    /// M(q) of eq. (1), kg m².
    fn mass_matrix(&self, trig: &Trig) -> [[f64; DOF]; DOF];
    /// f(q, ω) of eq. (1), N m: M ω̇ = f + T.
    fn forces(&self, trig: &Trig, w: &[f64; DOF]) -> [f64; DOF];
    /// M_θ(q), kg m²: the mass matrix in the absolute angular rates θ̇_k = ω_1 + … + ω_k
    /// (row and column k = body k): M_θ = Dᵀ M D with D the map θ̈ → ω̇, ω̇_k = θ̈_k − θ̈_(k−1).
    /// The plant's forward dynamics uses it: M_θ θ̈ = f_θ + T_θ, T_θ,k = T_k − T_(k+1).
    fn absolute_mass_matrix(&self, trig: &Trig) -> [[f64; DOF]; DOF];
    /// f_θ(q, ω), N m, per body k: f_θ,k = f_k − f_(k+1) (f_7 = 0), so that M_θ θ̈ = f_θ + T_θ.
    fn absolute_forces(&self, trig: &Trig, w: &[f64; DOF]) -> [f64; DOF];
    /// The vertical ground reaction in the absolute angular accelerations θ̈ (see
    /// [`VerticalReaction`]).
    fn absolute_vertical_reaction(&self, trig: &Trig, w: &[f64; DOF]) -> VerticalReaction;
    /// Ground-reaction (ZMP) coefficients.
    fn zmp_coefficients(&self, trig: &Trig, w: &[f64; DOF]) -> ZmpCoefficients;
    /// Centre of mass, relative to O.
    fn centre_of_mass(&self, trig: &Trig, w: &[f64; DOF]) -> CentreOfMass;
    /// Kinetic and potential energy, J.
    fn energy(&self, trig: &Trig, w: &[f64; DOF]) -> Energy;
    /// Stick-figure points relative to O, m: stance knee, hip, trunk top, swing knee, swing
    /// ankle, swing heel, swing toe, swing-foot centre of mass.
    fn body_points(&self, trig: &Trig) -> [[f64; 2]; 8];
    /// Everything of one control tick (task coordinates, J, J̇ω, M, f, ZMP plane), with
    /// subexpressions shared.
    fn tick_terms(&self, trig: &Trig, w: &[f64; DOF]) -> TickTerms;
    /// M(θ) of the floating-base biped, kg, kg m, kg m², in the coordinates of
    /// [`FLOATING_DOF`]: `trig` of θ1..θ6, `foot` = (sin θ0, cos θ0) of the stance foot.
    fn floating_mass_matrix(
        &self,
        trig: &Trig,
        foot: &[f64; 2],
    ) -> [[f64; FLOATING_DOF]; FLOATING_DOF];
    /// f(θ, u) of the floating-base biped, N and N m, for the absolute rates `rates` =
    /// θ̇0..θ̇6 (rad/s): M u̇ = f + Q (see [`FLOATING_DOF`] for Q of torques and forces).
    fn floating_forces(
        &self,
        trig: &Trig,
        foot: &[f64; 2],
        rates: &[f64; 7],
    ) -> [f64; FLOATING_DOF];
    /// The heel and toe of the stance and the swing foot (in this order) relative to the stance
    /// ankle O, m, each coordinate with its derivatives in θ0..θ6:
    /// `[point][axis] = [p, ∂p/∂θ0, …, ∂p/∂θ6]` (m, m/rad).
    fn floating_contact_points(&self, trig: &Trig, foot: &[f64; 2]) -> [[[f64; 8]; 2]; 4];
}

impl core::fmt::Debug for dyn BipedModel {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "BipedModel({})", self.parameters().name)
    }
}

#[cfg(test)]
mod tests {
    use super::all_finite;

    #[test]
    fn all_finite_is_false_for_any_nan_or_infinity_and_true_otherwise() {
        let finite = [
            0.0,
            -0.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE * 0.5,
            -1e300,
        ];
        assert!(all_finite(&finite));
        assert!(all_finite::<0>(&[]));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..finite.len() {
                let mut x = finite;
                x[k] = bad;
                assert!(!all_finite(&x), "{x:?}");
            }
        }
    }
}
