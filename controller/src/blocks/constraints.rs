//! Block *non-linear ctrl*, generalised: every limit of a real biped as a linear inequality in
//! ω̇, and ω̇* the nearest acceleration (in the weight W) that satisfies them all:
//!
//! ω̇* = argmin ½ (ω̇ − ω̇_des)ᵀ W (ω̇ − ω̇_des)  subject to  the rows below,
//!
//! solved by [`crate::solve_qp`]. The ground reaction is affine in ω̇ (M_O = A·ω̇ + A0,
//! F_y = C·ω̇ + C0, F_x = H·ω̇ + H0, the generated [`crate::ZmpCoefficients`]), and so are the torques
//! T = M ω̇ − f (eq. 1), so every row is exact, not linearised. The rows, in their fixed order
//! (the bit positions of [`ConstrainedControl::active`]):
//! - 0, 1 — the ZMP inside the footprint (eq. 6), M_O − x_min F_y ≥ 0 and x_max F_y − M_O ≥ 0:
//!   the paper's two ZMP-planes (eq. 7) as half-spaces; with F_y > 0 they are x_min ≤ x_zmp ≤ x_max;
//! - 2 — the floor pushes: F_y ≥ F_min > 0;
//! - 3, 4 — Coulomb friction: |F_x| ≤ μ F_y;
//! - 5 + 2k, 6 + 2k — torque limits of joint k: −T_max ≤ T_k ≤ T_max; with the stance foot's
//!   measured normal force F_n ([`ConstraintInputs::stance_load`], a foot force sensor) the
//!   stance ankle's (k = 0) also x_lo F_n ≤ T_1 ≤ x_hi F_n: no more torque than the foot's load
//!   can carry with its own centre of pressure in [x_lo, x_hi] (the foot's mass and the
//!   friction force's lever neglected). The single-support model asks the whole stance-ankle
//!   torque of a foot that has just landed and carries a fraction of the weight; on a
//!   compliant floor that torque turns the foot;
//! - 17 + 2k, 18 + 2k — joint-angle limits of joint k as second-order barriers on the anatomical
//!   angle a = s_k q_k ([`JointLimits::ANATOMICAL_SIGN`]): ä ≥ −2λ ȧ − λ² (a − a_min) and
//!   ä ≤ −2λ ȧ + λ² (a_max − a). Under them a − a_min decays no faster than a critically
//!   damped spring of rate λ, so a joint starting inside its range does not cross its limit
//!   (the gains 2λ and λ² are those of continuous time; with [`ConstraintConfig::barrier_hold`]
//!   the gains of [`BarrierGains::sampled`], whose double pole an answer held over a tick
//!   keeps);
//! - 29, 30 — the swing foot's heel and toe stay above the floor, the same barrier on their
//!   heights h: ḧ ≥ −2λ ḣ − λ² h (h and its derivatives from the task coordinates, the swing
//!   ankle and foot angle: h = y_a + x_p sin θ6, ḧ = ÿ_a + x_p (cos θ6 θ̈6 − sin θ6 θ̇6²)).
//!
//! With only rows 0 and 1 and W = I the solution is the foot of the perpendicular onto the
//! violated ZMP-plane: the paper's ω̇*₂ (Fig. 3's point B; tested).
//!
//! When no ω̇ satisfies every row, classes of rows are given up in a stated order — first the
//! joint-angle and floor-clearance barriers, then the torque limits, then friction — and the result says how many
//! were ([`ConstrainedControl::relaxed`]). Rationale: the contact rows (ZMP, F_min) decide
//! whether the biped stays upright; a joint barrier only slows the approach to a limit, and an
//! actuator saturates whatever is asked. If even the contact rows cannot hold, ω̇ is left as
//! the paper's perpendicular projection would leave it and `infeasible` is set. Never NaN.

use crate::blocks::barrier::BarrierGains;
use crate::blocks::forward_kinematics::{TASK_COLUMNS, leading_sum};
use crate::blocks::inverse_kinematics::TaskJacobianInverse;
use crate::model::{DOF, JointLimits, ModelParameters, TickTerms, dot};
use crate::qp::{
    EqualityRows, Inequalities, InverseFactor, QpError, Weight, holds_to_rounding_at, size,
    solve_on_rows, solve_qp,
};

/// Number of rows of the constraint block.
pub const CONSTRAINT_ROWS: usize = 31;

/// The row classes, in the order they are given up when the rows have no common solution
/// (the last is never given up).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowClass {
    /// Joint-angle and floor-clearance barriers (rows 17..31).
    Kinematics,
    /// Torque limits (rows 5..17).
    Torques,
    /// Friction cone (rows 3, 4).
    Friction,
    /// ZMP inside the footprint and F_y ≥ F_min (rows 0..3).
    Contact,
}

impl RowClass {
    /// The rows of this class.
    pub fn rows(self) -> core::ops::Range<usize> {
        match self {
            RowClass::Contact => 0..3,
            RowClass::Friction => 3..5,
            RowClass::Torques => 5..17,
            RowClass::Kinematics => 17..31,
        }
    }

    /// The class of row `i`.
    pub fn of(i: usize) -> RowClass {
        match i {
            0..3 => RowClass::Contact,
            3..5 => RowClass::Friction,
            5..17 => RowClass::Torques,
            _ => RowClass::Kinematics,
        }
    }
}

/// How ω̇ may be changed: the weight W of the distance ‖ω̇ − ω̇_des‖_W.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Weighting {
    /// W = I (the paper's perpendicular projection, Fig. 3).
    Joint,
    /// W = Jᵀ D J: the change measured in the task accelerations (pelvis x, y, trunk, swing
    /// ankle x, y, swing foot; D = diag of these weights, each > 0): what is given up first is
    /// the task coordinate of the smallest weight. Large swing-foot weights are the
    /// swing-protected projection as a weighting. Where J is singular to working precision (a
    /// leg block's condition number above about 10⁸) the tick uses W = I.
    Task([f64; DOF]),
}

/// The settings of the constraint block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstraintConfig {
    /// The floor: F_y ≥ this fraction of the weight m g (the model's total mass), ≥ 0.
    pub min_vertical: f64,
    /// Foot–floor friction coefficient μ (≥ 0; `f64::INFINITY` drops the friction rows).
    pub friction: f64,
    /// Barrier rate λ of the joint-angle and swing-sole rows, 1/s.
    pub barrier_rate: f64,
    /// The time T a tick's answer is held (the controller period), s: > 0 gives the barriers
    /// the gains whose closed loop, sampled with the acceleration held over T, has the
    /// continuous barrier's double pole sampled, e^(−λT) ([`BarrierGains::sampled`]: 0.82 λ²
    /// and 0.87 · 2λ at λT = 0.2, dead-beat as λT grows); 0 the continuous gains 2λ and λ²,
    /// which held over T are unstable from λT = 1 on.
    pub barrier_hold: f64,
    /// The joint-angle rows keep this much inside the model's ranges, rad (the drift while a
    /// torque is held between ticks).
    pub angle_margin: f64,
    /// Keep the torque rows.
    pub torques: bool,
    /// Keep the joint-angle rows.
    pub joint_angles: bool,
    /// Keep the swing foot's heel and toe above the floor.
    pub floor_clearance: bool,
    /// The weight W.
    pub weighting: Weighting,
}

impl Default for ConstraintConfig {
    /// F_y ≥ 0.2 m g (the ZMP of a held answer moves by x ΔF_y/F_y between ticks: at 0.1 m g
    /// a 2 % change of F_y over one 1 ms tick took it 4.5 mm from the toe margin past the toe),
    /// μ = 0.6, λ = 200 /s (the barriers act within about |ȧ|/λ of a limit),
    /// continuous barrier gains (`barrier_hold` 0: set it to the controller period, or keep
    /// λ Δt ≤ 0.5 for a controller period Δt), 0.01 rad inside the ranges, all rows on;
    /// W in task space with weights 1 (pelvis x, y), 1 (trunk), 10 (swing ankle x, y),
    /// 10 (swing foot): the balancing change taken from the pelvis and trunk first.
    fn default() -> Self {
        ConstraintConfig {
            min_vertical: 0.2,
            friction: 0.6,
            barrier_rate: 200.0,
            barrier_hold: 0.0,
            angle_margin: 0.01,
            torques: true,
            joint_angles: true,
            floor_clearance: true,
            weighting: Weighting::Task([1.0, 1.0, 1.0, 10.0, 10.0, 10.0]),
        }
    }
}

/// What the constraint block did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ConstrainedControl {
    /// ω̇*, rad/s².
    pub dw: [f64; DOF],
    /// Bit i: row i (module docs) is active (binding) at ω̇*.
    pub active: u32,
    /// Bit i: row i is violated by the requested ω̇.
    pub violated: u32,
    /// Row classes given up, in the order of [`RowClass`] (0: every row holds).
    pub relaxed: u8,
    /// Whether even the contact rows could not hold (ω̇* is then the perpendicular projection's).
    pub infeasible: bool,
    /// The ground reaction and torques of ω̇*.
    pub loads: Loads,
    /// x_zmp of the requested ω̇, m (NaN when its F_y ≤ 0).
    pub requested_zmp: f64,
}

impl ConstrainedControl {
    /// The request `dw` kept, with its loads `loads`: no row violated (yet).
    #[inline(always)]
    fn unchanged(dw: &[f64; DOF], loads: Loads) -> ConstrainedControl {
        ConstrainedControl {
            dw: *dw,
            active: 0,
            violated: 0,
            relaxed: 0,
            infeasible: false,
            loads,
            requested_zmp: crate::model::zmp(loads.moment, loads.vertical).unwrap_or(f64::NAN),
        }
    }
}

/// What an ω̇ demands of the floor and the actuators.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Moment of the ground reaction about the stance ankle, M_O, N m.
    pub moment: f64,
    /// Vertical ground reaction F_y, N.
    pub vertical: f64,
    /// Horizontal ground reaction F_x, N.
    pub horizontal: f64,
    /// Joint torques T = M ω̇ − f (eq. 1), N m.
    pub torques: [f64; DOF],
}

impl Loads {
    /// The loads of `dw` (rad/s²).
    #[inline]
    pub fn new(inputs: &ConstraintInputs, dw: &[f64; DOF]) -> Loads {
        let z = &inputs.terms.zmp;
        Loads {
            moment: z.moment_at(dw),
            vertical: z.vertical_at(dw),
            horizontal: z.horizontal_at(dw),
            torques: core::array::from_fn(|k| {
                dot(&inputs.terms.mass[k], dw) - inputs.terms.forces[k]
            }),
        }
    }
}

/// The measured state and model terms the rows are built from (one tick's).
#[derive(Debug, Clone, Copy)]
pub struct ConstraintInputs<'a> {
    /// Joint angles q, rad.
    pub q: &'a [f64; DOF],
    /// Joint rates ω, rad/s.
    pub w: &'a [f64; DOF],
    /// The model terms at (q, ω) ([`BipedModel::tick_terms`](crate::BipedModel::tick_terms)):
    /// M(q) and f(q, ω) (the torque rows), the ground-reaction coefficients (the contact and
    /// friction rows), the task Jacobian J and J̇ω (for [`Weighting::Task`] and the
    /// floor-clearance rows).
    pub terms: &'a TickTerms,
    /// Task coordinates p and their rates J ω (m, rad, m/s, rad/s).
    pub task: &'a crate::blocks::forward_kinematics::TaskState,
    /// sin θ6 and cos θ6 of the swing foot's angle θ6 = `task.position[5]` (the floor-clearance
    /// rows): `[trig.sin[5], trig.cos[5]]` of the tick's [`crate::Trig`].
    pub foot: [f64; 2],
    /// The footprint [x_min, x_max] the ZMP must stay in, m.
    pub footprint: [f64; 2],
    /// The stance foot's measured load, bounding the stance ankle's torque (rows 5, 6);
    /// `None`: the paper's controller, which measures joint angles and rates only.
    pub stance_load: Option<StanceLoad>,
    /// The swing ankle's height acceleration ÿ_a (m/s²) and the swing foot's angular
    /// acceleration θ̈6 (rad/s²) of the request ω̇ given to [`constrained_ctrl`], J₄·ω̇ + J̇₄ω and
    /// J₅·ω̇ + J̇₅ω (the floor-clearance rows), where the caller has them: eq. (5)'s task
    /// accelerations p̈*₄, p̈*₅ when the acceleration solve was exact. `None`: computed from J.
    /// Only the request's slacks read it ([`slacks`] at any other ω̇ computes them).
    pub swing_acceleration: Option<[f64; 2]>,
}

/// The stance foot's measured load (a foot force sensor) and where its own centre of pressure
/// must stay: the stance ankle's torque is kept within x_lo F_n ≤ T_1 ≤ x_hi F_n.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StanceLoad {
    /// The normal force F_n, N (not finite: ignored; negative: 0).
    pub force: f64,
    /// [x_lo, x_hi], m relative to the stance ankle (+x forward).
    pub footprint: [f64; 2],
}

/// The constant part of the rows, prepared once from a [`ConstraintConfig`] and the model's
/// parameters (limits, mass, footprint): what a tick does not recompute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstraintSet {
    config: ConstraintConfig,
    /// F_min = min_vertical · m g, N.
    min_force: f64,
    /// [−T_max, T_max] of joints q1..q6, N m.
    torque: [[f64; 2]; DOF],
    /// Anatomical ranges with the margin taken off, [a_min, a_max] per joint, rad.
    range: [[f64; 2]; DOF],
    /// The barriers' gains (of `barrier_rate` and `barrier_hold`).
    barrier: BarrierGains,
    /// The barrier terms of the joint-angle rows in the joint angles q (the anatomical sign
    /// folded in): k_p q_min,k and k_p q_max,k, rad/s².
    joint_bounds: [[f64; 2]; DOF],
    /// The swing sole's heel and toe in the foot frame, m.
    sole: [f64; 2],
    /// D^(−1/2) of [`Weighting::Task`] (`None`: W = I, also for a weight that is not > 0).
    task_scale: Option<[f64; DOF]>,
}

impl ConstraintSet {
    /// The rows of `config` for the model of `model`.
    pub fn new(config: &ConstraintConfig, model: &ModelParameters) -> ConstraintSet {
        let limits = &model.limits;
        let barrier = BarrierGains::new(config.barrier_rate, config.barrier_hold);
        let k_p = barrier.stiffness;
        let range: [[f64; 2]; DOF] = core::array::from_fn(|k| {
            let [lo, hi] = limits.joint(k).angle;
            [lo + config.angle_margin, hi - config.angle_margin]
        });
        ConstraintSet {
            config: *config,
            min_force: config.min_vertical * model.total_mass * model.gravity,
            torque: core::array::from_fn(|k| {
                let t_max = limits.joint(k).torque;
                [-t_max, t_max]
            }),
            range,
            barrier,
            joint_bounds: core::array::from_fn(|k| {
                let [lo, hi] = range[k];
                // a = s q: a ≥ a_min is q ≥ a_min for s = 1 and q ≤ −a_min for s = −1
                if JointLimits::anatomical_sign(k) > 0.0 {
                    [k_p * lo, k_p * hi]
                } else {
                    [-k_p * hi, -k_p * lo]
                }
            }),
            sole: [model.footprint_min, model.footprint_max],
            task_scale: match config.weighting {
                Weighting::Joint => None,
                // NaN or ∞ unless the weight is > 0: the ticks then use W = I
                Weighting::Task(d) => Some(d.map(|v| 1.0 / libm::sqrt(v)))
                    .filter(|scale| scale.iter().all(|v| v.is_finite())),
            },
        }
    }

    /// The settings it was prepared from.
    pub fn config(&self) -> &ConstraintConfig {
        &self.config
    }
}

/// The rows c·ω̇ ≥ d of the block in their physical units (not yet scaled to unit normals),
/// built only when the quick check ([`slacks`]) finds a violation and the warm start fails;
/// [`ConstraintRows::inequalities`] scales them for the QP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstraintRows {
    /// c_i, in the fixed order of the module docs.
    pub normal: [[f64; DOF]; CONSTRAINT_ROWS],
    /// d_i.
    pub bound: [f64; CONSTRAINT_ROWS],
}

impl ConstraintRows {
    /// The rows as the QP's unit-normal [`Inequalities`], the rows of the classes in
    /// `given_up` (bit = [`RowClass`] as u8) and any non-finite row replaced by rows that hold.
    pub fn inequalities(&self, given_up: u8) -> Inequalities {
        let mut out = Inequalities::new();
        for i in 0..CONSTRAINT_ROWS {
            let dropped = given_up & (1 << RowClass::of(i) as u8) != 0;
            if dropped || out.push(&self.normal[i], self.bound[i]).is_none() {
                out.push(&[0.0; DOF], -1.0);
            }
        }
        out
    }
}

/// The slacks c_i·ω̇ − d_i of the 31 rows at `dw`, computed from the physical quantities (M_O,
/// F_y, F_x, T, the joint and sole barriers) without building the rows, with the [`Loads`]
/// computed on the way. Equal to [`constraint_rows`]' slacks to rounding (tested); rows
/// switched off have slack 1.
pub fn slacks(
    inputs: &ConstraintInputs,
    set: &ConstraintSet,
    dw: &[f64; DOF],
) -> ([f64; CONSTRAINT_ROWS], Loads) {
    let loads = Loads::new(inputs, dw);
    let mut s = [1.0; CONSTRAINT_ROWS];
    TickRows::new(inputs, set).each_slack((dw, &loads, None), ALL_GROUPS, |i, v| s[i] = v);
    (s, loads)
}

/// The 31 rows c·ω̇ ≥ d of the module docs; rows of classes switched off are zero rows that
/// always hold (c = 0, d = −1), so the bit positions never move.
pub fn constraint_rows(inputs: &ConstraintInputs, set: &ConstraintSet) -> ConstraintRows {
    TickRows::new(inputs, set).all()
}

/// J_y,a · ω̇: the swing ankle's height row of J over its non-zero columns
/// ([`TASK_COLUMNS`]`[4]`).
#[inline(always)]
fn swing_ankle_row(a: &[f64; DOF], b: &[f64; DOF]) -> f64 {
    let mut sum = a[0] * b[0];
    for k in 1..TASK_COLUMNS[4] {
        sum += a[k] * b[k];
    }
    sum
}

/// The least of the groups' minima, none of which is NaN (one `minsd` each: `f64::min`'s NaN
/// rule costs six instructions more per pair).
#[inline(always)]
fn least_of(m: &[f64; GROUPS]) -> f64 {
    let least = |a: f64, b: f64| if a < b { a } else { b };
    least(least(least(m[0], m[1]), least(m[2], m[3])), m[4])
}

/// The groups of rows the quick check keeps one minimum for (index and bit of a group set):
/// the [`RowClass`]es, the kinematic class split into its joint-angle rows (17..29) and the
/// swing sole's (29, 30), so that a violated sole row does not search the joint-angle rows
/// again.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Group {
    Contact,
    Friction,
    Torques,
    JointAngles,
    Sole,
}

/// The first of the swing sole's rows (29, 30: the kinematic class's last two).
const SOLE_ROW: usize = 29;

impl Group {
    /// The group of row `i`.
    #[inline(always)]
    fn of(i: usize) -> Group {
        match RowClass::of(i) {
            RowClass::Contact => Group::Contact,
            RowClass::Friction => Group::Friction,
            RowClass::Torques => Group::Torques,
            RowClass::Kinematics if i < SOLE_ROW => Group::JointAngles,
            RowClass::Kinematics => Group::Sole,
        }
    }

    /// The first row of the group.
    #[inline(always)]
    fn start(self) -> usize {
        match self {
            Group::Contact => RowClass::Contact.rows().start,
            Group::Friction => RowClass::Friction.rows().start,
            Group::Torques => RowClass::Torques.rows().start,
            Group::JointAngles => RowClass::Kinematics.rows().start,
            Group::Sole => SOLE_ROW,
        }
    }
}

/// Number of [`Group`]s.
const GROUPS: usize = 5;

/// Every [`Group`], as the bit set of [`TickRows::each_slack`].
const ALL_GROUPS: u8 = 0b11111;

/// A slack above −1e-9 of its row's own unit (N, N m, m/s², rad/s²: physically nothing) is
/// no violation.
const UNIT: f64 = -1e-9;

/// One tick's rows: the inputs, the prepared constants and the swing foot angle's sine and
/// cosine, computed once for every evaluation of the sole rows.
#[derive(Clone, Copy)]
struct TickRows<'i, 'a> {
    inputs: &'i ConstraintInputs<'a>,
    set: &'i ConstraintSet,
    /// (sin θ6, cos θ6) of the swing foot's angle θ6.
    foot: (f64, f64),
    /// The stance ankle's torque bounds [lo, hi] of rows 5, 6, N m.
    ankle: [f64; 2],
    /// The joint-angle barriers' terms of the state, k_v ω_k + k_p q_k, rad/s²: the rows' slacks
    /// at an ω̇ are ω̇_k + this less the bounds.
    joint_state: [f64; DOF],
}

impl<'i, 'a> TickRows<'i, 'a> {
    #[inline(always)]
    fn new(inputs: &'i ConstraintInputs<'a>, set: &'i ConstraintSet) -> Self {
        let foot = (inputs.foot[0], inputs.foot[1]);
        let [t_min, t_max] = set.torque[0];
        let ankle = match inputs.stance_load {
            Some(StanceLoad { force, footprint }) if force.is_finite() => {
                let load = force.max(0.0);
                [
                    (footprint[0] * load).max(t_min),
                    (footprint[1] * load).min(t_max),
                ]
            }
            _ => [t_min, t_max],
        };
        let (k_v, k_p) = (set.barrier.rate, set.barrier.stiffness);
        TickRows {
            inputs,
            set,
            foot,
            ankle,
            joint_state: core::array::from_fn(|k| k_v * inputs.w[k] + k_p * inputs.q[k]),
        }
    }

    /// The smallest slack of each row [`Group`] (index: `Group as usize`; +∞ for a group
    /// switched off): the quick check of a request that violates nothing, without storing the
    /// slacks (a NaN slack may be passed over: finite input has finite slacks).
    #[inline(always)]
    fn lowest_by_group(&self, at: At) -> [f64; GROUPS] {
        let mut m = [f64::INFINITY; GROUPS];
        self.each_slack(at, ALL_GROUPS, |i, v| {
            // a group's first row replaces the +∞ outright (i is a constant where this is
            // inlined: no comparison with ∞ is compiled)
            let group = Group::of(i);
            let first = i == group.start();
            let m = &mut m[group as usize];
            *m = if first || v < *m { v } else { *m };
        });
        m
    }

    /// The smallest slack (+∞ with every row off).
    #[inline(always)]
    fn lowest(&self, at: At) -> f64 {
        least_of(&self.lowest_by_group(at))
    }

    /// Bit i set: row i, of a group in `groups` (bit = `Group as u8`), has a slack `at` ω̇
    /// that is not ≥ `bound` (below it, or NaN).
    #[inline(always)]
    fn below(&self, at: At, bound: f64, groups: u8) -> u32 {
        let mut bits = 0u32;
        self.each_slack(at, groups, |i, v| {
            if !(v >= bound) {
                bits |= 1 << i;
            }
        });
        bits
    }

    /// Calls `f(i, slack_i)` for every row i of a group switched on and in `groups` (bit =
    /// `Group as u8`), in order, `at` ω̇.
    #[inline(always)]
    fn each_slack(&self, (dw, loads, swing): At, groups: u8, mut f: impl FnMut(usize, f64)) {
        let (inputs, set) = (self.inputs, self.set);
        let config = &set.config;
        let has = |group: Group| groups & (1 << group as u8) != 0;
        let (moment, vertical) = (loads.moment, loads.vertical);
        if has(Group::Contact) {
            f(0, moment - inputs.footprint[0] * vertical);
            f(1, inputs.footprint[1] * vertical - moment);
            f(2, vertical - set.min_force);
        }
        if has(Group::Friction) && config.friction.is_finite() {
            let horizontal = loads.horizontal;
            f(3, config.friction * vertical - horizontal);
            f(4, config.friction * vertical + horizontal);
        }
        if has(Group::Torques) && config.torques {
            for k in 0..DOF {
                let t = loads.torques[k];
                let [lo, hi] = self.torque_bounds(k);
                f(5 + 2 * k, t - lo);
                f(6 + 2 * k, hi - t);
            }
        }
        if has(Group::JointAngles) && config.joint_angles {
            for k in 0..DOF {
                // q̈ + k_v q̇ + k_p q ≥ k_p q_min and ≤ k_p q_max; the anatomical lower bound is
                // q's lower bound where s = 1, its upper where s = −1
                let b = dw[k] + self.joint_state[k];
                let [lo, hi] = set.joint_bounds[k];
                let (above, below) = (b - lo, hi - b);
                if JointLimits::anatomical_sign(k) > 0.0 {
                    f(17 + 2 * k, above);
                    f(18 + 2 * k, below);
                } else {
                    f(17 + 2 * k, below);
                    f(18 + 2 * k, above);
                }
            }
        }
        if has(Group::Sole) && config.floor_clearance {
            // ḧ + k_v ḣ + k_p h is affine in the sole point x: heel and toe from one pair
            let swing = swing.unwrap_or_else(|| swing_acceleration(inputs, dw));
            let [at_ankle, per_metre] =
                SoleKinematics::new(inputs, self.foot, swing).slack(set.barrier);
            f(29, at_ankle + set.sole[0] * per_metre);
            f(30, at_ankle + set.sole[1] * per_metre);
        }
    }

    /// The bounds [lo, hi] of joint k's torque, N m: ±T_max, the stance ankle's within its
    /// load's.
    #[inline(always)]
    fn torque_bounds(&self, k: usize) -> [f64; 2] {
        if k == 0 {
            self.ankle
        } else {
            self.set.torque[k]
        }
    }

    /// All 31 rows.
    fn all(&self) -> ConstraintRows {
        let mut out = ConstraintRows {
            normal: [[0.0; DOF]; CONSTRAINT_ROWS],
            bound: [0.0; CONSTRAINT_ROWS],
        };
        for i in 0..CONSTRAINT_ROWS {
            (out.normal[i], out.bound[i]) = self.row(i);
        }
        out
    }

    /// Row `i` (0..31): (c_i, d_i) with c_i·ω̇ ≥ d_i; a row of a class switched off (or `i` ≥
    /// 31) is (0, −1), which always holds.
    fn row(&self, i: usize) -> ([f64; DOF], f64) {
        let (inputs, set) = (self.inputs, self.set);
        let config = &set.config;
        let never = ([0.0; DOF], -1.0);
        let z = &inputs.terms.zmp;
        let combine = |a: f64, b: f64, u: &[f64; DOF], v: &[f64; DOF]| -> [f64; DOF] {
            core::array::from_fn(|k| a * u[k] + b * v[k])
        };
        let (x_min, x_max) = (inputs.footprint[0], inputs.footprint[1]);
        let gains = set.barrier;
        match i {
            // 0, 1: x_min F_y ≤ M_O ≤ x_max F_y
            0 => (
                combine(1.0, -x_min, &z.moment, &z.vertical),
                x_min * z.vertical0 - z.moment0,
            ),
            1 => (
                combine(x_max, -1.0, &z.vertical, &z.moment),
                z.moment0 - x_max * z.vertical0,
            ),
            // 2: F_y ≥ F_min
            2 => (z.vertical, set.min_force - z.vertical0),
            // 3, 4: −μ F_y ≤ F_x ≤ μ F_y
            3 | 4 if config.friction.is_finite() => {
                let (mu, side) = (config.friction, if i == 3 { -1.0 } else { 1.0 });
                (
                    combine(mu, side, &z.vertical, &z.horizontal),
                    -side * z.horizontal0 - mu * z.vertical0,
                )
            }
            // 5 + 2k, 6 + 2k: lo ≤ M_k·ω̇ − f_k ≤ hi (±T_max; the stance ankle's by its load)
            5..17 if config.torques => {
                let k = (i - 5) / 2;
                let [lo, hi] = self.torque_bounds(k);
                if (i - 5).is_multiple_of(2) {
                    (inputs.terms.mass[k], inputs.terms.forces[k] + lo)
                } else {
                    (
                        inputs.terms.mass[k].map(|v| -v),
                        -inputs.terms.forces[k] - hi,
                    )
                }
            }
            // 17 + 2k, 18 + 2k: second-order barriers on a = s q_k
            17..29 if config.joint_angles => {
                let k = (i - 17) / 2;
                let s = JointLimits::anatomical_sign(k);
                let [lo, hi] = set.range[k];
                let (a, rate) = (s * inputs.q[k], s * inputs.w[k]);
                let mut e = [0.0; DOF];
                if (i - 17).is_multiple_of(2) {
                    e[k] = s; // ä = s ω̇_k
                    (e, -gains.rate * rate - gains.stiffness * (a - lo))
                } else {
                    e[k] = -s;
                    (e, gains.rate * rate - gains.stiffness * (hi - a))
                }
            }
            // 29, 30: heel and toe heights h ≥ 0
            29 | 30 if config.floor_clearance => self.sole_row(set.sole[i - 29]),
            _ => never,
        }
    }

    /// ∂h/∂θ6 = x cos θ6 of the swing-foot sole point at `x` (foot frame, m): its height h is
    /// y_a + x sin θ6, so its row is a row of task accelerations, Jᵀ (e₄ + x cos θ6 e₅)
    /// ([`Self::sole_row`], and its closed form in the warm start, [`transposed_row`]).
    #[inline(always)]
    fn sole_slope(&self, x: f64) -> f64 {
        x * self.foot.1
    }

    /// The barrier row ḧ ≥ −k_v ḣ − k_p h of the swing-foot sole point at `x` (foot frame, m).
    fn sole_row(&self, x: f64) -> ([f64; DOF], f64) {
        let inputs = self.inputs;
        let gains = self.set.barrier;
        let (p, v) = (&inputs.task.position, &inputs.task.velocity);
        let (s, slope) = (self.foot.0, self.sole_slope(x));
        let h = p[4] + x * s;
        let h_rate = v[4] + slope * v[5];
        let j = inputs.terms.jacobian;
        // ḧ = (J_4 + x cos θ6 J_5)·ω̇ + bias_4 + x cos θ6 bias_5 − x sin θ6 θ̇6²
        let row = core::array::from_fn(|k| j[4][k] + slope * j[5][k]);
        let offset =
            inputs.terms.task_bias[4] + slope * inputs.terms.task_bias[5] - x * s * v[5] * v[5];
        (row, -gains.rate * h_rate - gains.stiffness * h - offset)
    }
}

/// The swing ankle's height acceleration ÿ_a and the foot's θ̈6 of `dw`: J₄·ω̇ + J̇₄ω (over
/// J₄'s non-zero columns) and J₅·ω̇ + J̇₅ω.
#[inline(always)]
fn swing_acceleration(inputs: &ConstraintInputs, dw: &[f64; DOF]) -> [f64; 2] {
    let (j, bias) = (&inputs.terms.jacobian, &inputs.terms.task_bias);
    // θ6 is an absolute angle: J₅'s ones (`is_absolute_angle`)
    [
        swing_ankle_row(&j[4], dw) + bias[4],
        leading_sum(dw, DOF) + bias[5],
    ]
}

/// An ω̇ the slacks are evaluated at: ω̇, its [`Loads`] and, if known, its swing-foot
/// accelerations ([`ConstraintInputs::swing_acceleration`]; `None`: from J).
type At<'d> = (&'d [f64; DOF], &'d Loads, Option<[f64; 2]>);

/// The swing foot's height terms at one tick, for the slacks of the sole rows.
struct SoleKinematics {
    sin: f64,
    cos: f64,
    /// Ankle height, its rate and acceleration; foot angle rate and acceleration.
    y: [f64; 3],
    angle: [f64; 2],
}

impl SoleKinematics {
    /// From the tick's task state, the foot angle's (sin, cos) and `swing` = [ÿ_a, θ̈6].
    #[inline(always)]
    fn new(inputs: &ConstraintInputs, (sin, cos): (f64, f64), swing: [f64; 2]) -> SoleKinematics {
        let (p, v) = (&inputs.task.position, &inputs.task.velocity);
        SoleKinematics {
            sin,
            cos,
            y: [p[4], v[4], swing[0]],
            angle: [v[5], swing[1]],
        }
    }

    /// ḧ + k_v ḣ + k_p h of the sole point at x (foot frame, m) as [its value at the ankle, its
    /// change per metre of x]: h = y_a + x sin θ6, ḣ = ẏ_a + x cos θ6 θ̇6,
    /// ḧ = ÿ_a + x (cos θ6 θ̈6 − sin θ6 θ̇6²).
    #[inline(always)]
    fn slack(&self, gains: BarrierGains) -> [f64; 2] {
        let (y, a) = (&self.y, &self.angle);
        let (k_v, k_p) = (gains.rate, gains.stiffness);
        let at_ankle = y[2] + k_v * y[1] + k_p * y[0];
        let per_metre =
            (self.cos * a[1] - self.sin * a[0] * a[0]) + k_v * (self.cos * a[0]) + k_p * self.sin;
        [at_ankle, per_metre]
    }
}

/// The weight W of [`Weighting`] at one tick, as the factor J₀ = J⁻¹ D^(−1/2) of W⁻¹ =
/// (Jᵀ D J)⁻¹ applied by J's block structure ([`Weighting::Task`]), or W = I ([`Weighting::Joint`],
/// and where J is singular to working precision or a weight is not positive).
#[derive(Debug, Clone, Copy)]
enum Metric<'a> {
    Identity,
    Task(TaskJacobianInverse<'a>, &'a [f64; DOF]),
}

impl<'a> Metric<'a> {
    fn new(set: &'a ConstraintSet, jacobian: &'a [[f64; DOF]; DOF]) -> Metric<'a> {
        let Some(scale) = &set.task_scale else {
            return Metric::Identity;
        };
        match TaskJacobianInverse::new(jacobian) {
            Some(inverse) => Metric::Task(inverse, scale),
            None => Metric::Identity,
        }
    }

    /// J₀ᵀ c of a row of task accelerations, c = Jᵀ e: D^(−1/2) e in the task metric, where
    /// J⁻ᵀ Jᵀ e = e needs no substitution (`None` for W = I, where J₀ᵀ c = c).
    #[inline(always)]
    fn task_row(&self, e: &[f64; DOF]) -> Option<[f64; DOF]> {
        match self {
            Metric::Identity => None,
            Metric::Task(_, scale) => Some(core::array::from_fn(|r| scale[r] * e[r])),
        }
    }

    /// The dense factor for the full solve; W = I if it is not finite.
    fn weight(&self) -> Weight {
        match self {
            Metric::Identity => Weight::IDENTITY,
            Metric::Task(inverse, scale) => {
                let m = inverse.matrix();
                Weight::from_inverse_factor(core::array::from_fn(|i| {
                    core::array::from_fn(|r| m[i][r] * scale[r])
                }))
                .unwrap_or(Weight::IDENTITY)
            }
        }
    }
}

impl InverseFactor for Metric<'_> {
    #[inline]
    fn apply(&self, v: &[f64; DOF]) -> [f64; DOF] {
        match self {
            Metric::Identity => *v,
            Metric::Task(inverse, scale) => {
                inverse.solve(&core::array::from_fn(|r| scale[r] * v[r]))
            }
        }
    }

    #[inline]
    fn apply_transposed(&self, c: &[f64; DOF]) -> [f64; DOF] {
        match self {
            Metric::Identity => *c,
            Metric::Task(inverse, scale) => {
                let y = inverse.solve_transposed(c);
                core::array::from_fn(|r| scale[r] * y[r])
            }
        }
    }
}

/// The constraint block: ω̇* of the module docs for the requested `dw`; `hint` is the previous
/// tick's [`ConstrainedControl::active`] (warm start). Allocation-free; at most four solves.
pub fn constrained_ctrl(
    inputs: &ConstraintInputs,
    set: &ConstraintSet,
    dw: &[f64; DOF],
    hint: u32,
) -> ConstrainedControl {
    let loads = Loads::new(inputs, dw);
    // a negative slack is a violation only beyond 1e-9 of the row's own unit (UNIT) and beyond
    // the solver's tolerance on its row: rows at their bound to rounding (a swing foot at rest
    // on the floor, its height's rounding amplified by λ²) are no violation
    let rows = TickRows::new(inputs, set);
    let lowest = rows.lowest_by_group((dw, &loads, inputs.swing_acceleration));
    if least_of(&lowest) >= UNIT {
        // the common tick: built in place, nothing moved
        return ConstrainedControl::unchanged(dw, loads);
    }
    // the groups with a slack below the threshold, the only ones searched for violated rows
    let groups = (0..GROUPS).fold(0u8, |c, k| c | (u8::from(lowest[k] < UNIT) << k));
    violated((inputs, set), dw, loads, hint, groups)
}

/// [`constrained_ctrl`] once the quick check has found a row below its bound at `dw` (whose
/// loads are `loads`) in the row groups `groups` (bit = `Group as u8`). Not inlined: the
/// common tick does not carry its frame (nor stores its rows' state for it).
#[inline(never)]
fn violated(
    (inputs, set): (&ConstraintInputs, &ConstraintSet),
    dw: &[f64; DOF],
    loads: Loads,
    hint: u32,
    groups: u8,
) -> ConstrainedControl {
    let rows = &TickRows::new(inputs, set);
    // the weight's factor first: its divisions depend on J alone and run beside the search
    let metric = Metric::new(set, &inputs.terms.jacobian);
    let negative = rows.below((dw, &loads, inputs.swing_acceleration), UNIT, groups);
    // the rows of the warm start's active set, built once: a violated row is most often one
    // of them (the request pushes against the limit it pushed against a tick ago)
    let hinted = HintRows::new(rows, hint, dw);
    let mut bits = negative;
    let dw_size = size(dw);
    let mut violated = 0u32;
    while bits != 0 {
        let i = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        let holds = match hinted.row(i) {
            // its slack at the request is minus its residual there
            Some((c, d, residual)) => holds_to_rounding_at(c, d, -residual, dw_size),
            None => {
                let (c, d) = rows.row(i);
                holds_to_rounding_at(&c, d, dot(&c, dw) - d, dw_size)
            }
        };
        if !holds {
            violated |= 1 << i;
        }
    }
    let out = ConstrainedControl {
        violated,
        ..ConstrainedControl::unchanged(dw, loads)
    };
    if violated == 0 {
        return out;
    }
    // warm start: the previous tick's active set, if it is still this tick's (KKT: its
    // multipliers ≥ 0 and every row holds at its solution), is the answer without a QP
    if let Some((x, loads)) = warm_start(rows, &metric, dw, &hinted) {
        return ConstrainedControl {
            dw: x,
            active: hinted.hint,
            loads,
            ..out
        };
    }
    out.solved(rows, &metric, hinted.hint, dw)
}

/// The rows of a warm start's active set (at most six; none when the hint has more), with
/// their residuals at the request.
struct HintRows {
    hint: u32,
    /// The rows' indices (0..31), in the order of `normals`.
    index: [u8; DOF],
    normals: [[f64; DOF]; DOF],
    bounds: [f64; DOF],
    /// d_a − c_a·ω̇ at the request ω̇: the violation check's slack (negated) and the
    /// equality solve's right-hand side.
    residual: [f64; DOF],
    len: usize,
}

impl HintRows {
    /// The rows of `hint` and their residuals at the request `dw`.
    fn new(rows: &TickRows, hint: u32, dw: &[f64; DOF]) -> HintRows {
        let mut out = HintRows {
            hint: 0,
            index: [0; DOF],
            normals: [[0.0; DOF]; DOF],
            bounds: [0.0; DOF],
            residual: [0.0; DOF],
            len: 0,
        };
        if hint.count_ones() as usize > DOF {
            return out;
        }
        out.hint = hint;
        let mut bits = hint;
        while bits != 0 {
            let i = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let (c, d) = rows.row(i);
            out.residual[out.len] = d - dot(&c, dw);
            (out.normals[out.len], out.bounds[out.len]) = (c, d);
            out.index[out.len] = i as u8;
            out.len += 1;
        }
        out
    }

    /// Row `i` and its residual at the request, if it is one of the hint's.
    fn row(&self, i: usize) -> Option<(&[f64; DOF], f64, f64)> {
        if self.hint & (1 << i) == 0 {
            return None;
        }
        let k = (self.hint & ((1 << i) - 1)).count_ones() as usize;
        Some((&self.normals[k], self.bounds[k], self.residual[k]))
    }
}

/// The hint's rows as the warm start's equality solve reads them, J₀ᵀ c by
/// [`transposed_row`] in the tick's metric.
struct WarmRows<'h, 'i, 'a> {
    hinted: &'h HintRows,
    rows: &'h TickRows<'i, 'a>,
    metric: &'h Metric<'h>,
}

impl EqualityRows for WarmRows<'_, '_, '_> {
    fn len(&self) -> usize {
        self.hinted.len
    }

    #[inline(always)]
    fn residual(&self, a: usize) -> f64 {
        self.hinted.residual[a]
    }

    #[inline(always)]
    fn transposed(&self, a: usize) -> [f64; DOF] {
        let h = self.hinted;
        transposed_row(self.rows, self.metric, h.index[a], &h.normals[a])
    }
}

/// J₀ᵀ c of row `i` (0..31) of normal `c`: the sole rows are rows of task accelerations,
/// c = Jᵀ (e₄ + x cos θ6 e₅) ([`TickRows::sole_slope`]), whose J₀ᵀ c = D^(−1/2) (e₄ + x cos θ6
/// e₅) needs no substitution; every other row by [`InverseFactor::apply_transposed`].
#[inline(always)]
fn transposed_row(rows: &TickRows, metric: &Metric, i: u8, c: &[f64; DOF]) -> [f64; DOF] {
    let sole = rows.set.config.floor_clearance;
    let at = match i {
        29 if sole => rows.set.sole[0],
        30 if sole => rows.set.sole[1],
        _ => return metric.apply_transposed(c),
    };
    let e = [0.0, 0.0, 0.0, 0.0, 1.0, rows.sole_slope(at)];
    metric
        .task_row(&e)
        .unwrap_or_else(|| metric.apply_transposed(c))
}

/// The solution on the active set `hint` and its loads, if it is this tick's solution: its
/// multipliers ≥ 0 and every row holds (a row whose slack is below −1e-9 is checked again
/// against its own rounding, 1e-12 of |c·x| + |d|).
fn warm_start(
    rows: &TickRows,
    metric: &Metric,
    dw: &[f64; DOF],
    hinted: &HintRows,
) -> Option<([f64; DOF], Loads)> {
    if hinted.hint == 0 {
        return None;
    }
    let warm = WarmRows {
        hinted,
        rows,
        metric,
    };
    let (x, true) = solve_on_rows(metric, dw, &warm)? else {
        return None;
    };
    // as in the quick check, a slack above −1e-9 of the row's unit holds (the active rows are
    // at their bounds to rounding); one below is checked against its own rounding
    let loads = Loads::new(rows.inputs, &x);
    if rows.lowest((&x, &loads, None)) < UNIT {
        let mut negative = rows.below((&x, &loads, None), UNIT, ALL_GROUPS);
        while negative != 0 {
            let i = negative.trailing_zeros() as usize;
            negative &= negative - 1;
            let (c, d) = rows.row(i);
            let cx = dot(&c, &x);
            if !(cx - d >= -1e-12 * (cx.abs() + d.abs())) {
                return None;
            }
        }
    }
    Some((x, loads))
}

impl ConstrainedControl {
    /// The QP of the module docs for the request `dw` (warm-started from the active set
    /// `hint`), relaxing classes in order: `self` (the request unchanged, its violated rows
    /// marked) made the block's result.
    #[inline(never)]
    fn solved(
        self,
        tick: &TickRows,
        metric: &Metric,
        hint: u32,
        dw: &[f64; DOF],
    ) -> ConstrainedControl {
        let mut out = self;
        let inputs = tick.inputs;
        let w = metric.weight();
        let raw = tick.all();
        let order = [RowClass::Kinematics, RowClass::Torques, RowClass::Friction];
        let mut given_up = 0u8;
        let mut rows = raw.inequalities(given_up);
        for relaxed in 0..=order.len() {
            match solve_qp(&w, dw, &rows, hint) {
                Ok(s) => {
                    out.dw = s.x;
                    out.active = s.active;
                    out.relaxed = relaxed as u8;
                    out.loads = Loads::new(inputs, &out.dw);
                    return out;
                }
                Err(QpError::Infeasible { .. }) | Err(QpError::IterationLimit) => {
                    if let Some(class) = order.get(relaxed) {
                        given_up |= 1 << *class as u8;
                        rows = raw.inequalities(given_up);
                    }
                }
            }
        }
        // not even the contact rows hold: the paper's perpendicular projection onto the violated
        // ZMP-plane (rows 0 or 1), or ω̇ unchanged
        out.relaxed = order.len() as u8;
        out.infeasible = true;
        let plane = if rows.slack(0, dw) < rows.slack(1, dw) {
            0
        } else {
            1
        };
        let (c, d) = rows.row(plane);
        let s = dot(c, dw) - d;
        if s < 0.0 && dot(c, c) > 0.0 {
            out.dw = core::array::from_fn(|k| dw[k] - s * c[k] / dot(c, c));
        }
        out.loads = Loads::new(inputs, &out.dw);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blocks::forward_kinematics::forward_kinematics;
    use crate::model::Trig;

    /// The sole rows' J₀ᵀ c in closed form, D^(−1/2) (e₄ + x cos θ6 e₅), is the substitution's
    /// J₀ᵀ c of the rows as built (J⁻ᵀ Jᵀ e = e), heel and toe apart, on bent-knee states of
    /// every model; the other rows go through the substitution itself.
    #[test]
    fn the_sole_rows_transposed_product_in_closed_form_is_the_substitutions() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = |lo: f64, hi: f64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            lo + (hi - lo) * (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for model in crate::models::ALL {
            let set = ConstraintSet::new(&ConstraintConfig::default(), model.parameters());
            let mut checked = 0;
            for _ in 0..200 {
                let mut q: [f64; DOF] = core::array::from_fn(|_| uniform(-0.6, 0.6));
                (q[1], q[4]) = (uniform(0.2, 1.2), -uniform(0.2, 1.2));
                let w: [f64; DOF] = core::array::from_fn(|_| uniform(-2.0, 2.0));
                let trig = Trig::new(&q);
                let terms = model.tick_terms(&trig, &w);
                let task = forward_kinematics(&terms, &w);
                let inputs = ConstraintInputs {
                    q: &q,
                    w: &w,
                    terms: &terms,
                    task: &task,
                    foot: [trig.sin[5], trig.cos[5]],
                    footprint: [-0.05, 0.2],
                    stance_load: None,
                    swing_acceleration: None,
                };
                let rows = TickRows::new(&inputs, &set);
                let metric = Metric::new(&set, &terms.jacobian);
                let Metric::Task(..) = metric else { continue };
                for i in 0..CONSTRAINT_ROWS {
                    let (c, _) = rows.row(i);
                    let (closed, product) = (
                        transposed_row(&rows, &metric, i as u8, &c),
                        metric.apply_transposed(&c),
                    );
                    let size = product.iter().fold(1.0f64, |s, v| s.max(v.abs()));
                    for k in 0..DOF {
                        assert!(
                            (closed[k] - product[k]).abs() <= 1e-12 * size,
                            "{}: row {i}, {closed:?} vs {product:?}",
                            model.parameters().name
                        );
                    }
                }
                checked += 1;
            }
            assert!(checked > 150, "{checked} states in the task metric");
        }
    }
}
