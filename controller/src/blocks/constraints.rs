//! Block *non-linear ctrl*, generalised: every limit of a real biped as a linear inequality in
//! ω̇, and ω̇* the nearest acceleration (in the weight W) that satisfies them all:
//!
//! ω̇* = argmin ½ (ω̇ − ω̇_des)ᵀ W (ω̇ − ω̇_des)  subject to  the rows below,
//!
//! solved by [`crate::solve_qp`]. The ground reaction is affine in ω̇ (M_O = A·ω̇ + A0,
//! F_y = C·ω̇ + C0, F_x = H·ω̇ + H0, the generated [`ZmpCoefficients`]), and so are the torques
//! T = M ω̇ − f (eq. 1), so every row is exact, not linearised. The rows, in their fixed order
//! (the bit positions of [`ConstrainedControl::active`]):
//! - 0, 1 — the ZMP inside the footprint (eq. 6), M_O − x_min F_y ≥ 0 and x_max F_y − M_O ≥ 0:
//!   the paper's two ZMP-planes (eq. 7) as half-spaces; with F_y > 0 they are x_min ≤ x_zmp ≤ x_max;
//! - 2 — the floor pushes: F_y ≥ F_min > 0;
//! - 3, 4 — Coulomb friction: |F_x| ≤ μ F_y;
//! - 5 + 2k, 6 + 2k — torque limits of joint k: −T_max ≤ T_k ≤ T_max;
//! - 17 + 2k, 18 + 2k — joint-angle limits of joint k as second-order barriers on the anatomical
//!   angle a = s_k q_k ([`JointLimits::ANATOMICAL_SIGN`]): ä ≥ −2λ ȧ − λ² (a − a_min) and
//!   ä ≤ −2λ ȧ + λ² (a_max − a). Under them a − a_min decays no faster than a critically
//!   damped spring of rate λ, so a joint starting inside its range does not cross its limit;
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

use crate::model::{DOF, JointLimits, ModelParameters, ZmpCoefficients, dot};
use crate::qp::{Inequalities, QpError, Weight, holds_to_rounding, solve_on_active_set, solve_qp};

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
    /// W = Jᵀ D J + 10⁻⁶ tr(JᵀDJ)/6 · I: the change measured in the task accelerations (pelvis
    /// x, y, trunk, swing ankle x, y, swing foot; D = diag of these weights): what is given up
    /// first is the task coordinate of the smallest weight. Large swing-foot weights are the
    /// swing-protected projection as a weighting.
    Task([f64; DOF]),
}

/// The settings of the constraint block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstraintConfig {
    /// The floor: F_y ≥ this fraction of the weight m g (the model's total mass), ≥ 0.
    pub min_vertical: f64,
    /// Foot–floor friction coefficient μ (≥ 0; `f64::INFINITY` drops the friction rows).
    pub friction: f64,
    /// Barrier rate λ of the joint-angle rows, 1/s.
    pub barrier_rate: f64,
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
    /// F_y ≥ 0.1 m g, μ = 0.6, λ = 200 /s (the barriers act within about |ȧ|/λ of a limit;
    /// keep λ Δt ≤ 0.5 for a controller period Δt), 0.01 rad inside the ranges, all rows on;
    /// W in task space with weights 1 (pelvis x, y), 1 (trunk), 10 (swing ankle x, y),
    /// 10 (swing foot): the balancing change taken from the pelvis and trunk first.
    fn default() -> Self {
        ConstraintConfig {
            min_vertical: 0.1,
            friction: 0.6,
            barrier_rate: 200.0,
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
    pub fn new(inputs: &ConstraintInputs, dw: &[f64; DOF]) -> Loads {
        let z = inputs.reaction;
        Loads {
            moment: z.moment_at(dw),
            vertical: z.vertical_at(dw),
            horizontal: z.horizontal_at(dw),
            torques: core::array::from_fn(|k| dot(&inputs.mass[k], dw) - inputs.forces[k]),
        }
    }
}

/// The measured state and model terms the rows are built from.
#[derive(Debug, Clone, Copy)]
pub struct ConstraintInputs<'a> {
    /// Joint angles q, rad.
    pub q: &'a [f64; DOF],
    /// Joint rates ω, rad/s.
    pub w: &'a [f64; DOF],
    /// M(q).
    pub mass: &'a [[f64; DOF]; DOF],
    /// f(q, ω).
    pub forces: &'a [f64; DOF],
    /// The ground-reaction coefficients.
    pub reaction: &'a ZmpCoefficients,
    /// The task Jacobian J (for [`Weighting::Task`] and the floor-clearance rows).
    pub jacobian: &'a [[f64; DOF]; DOF],
    /// Task coordinates p and their rates J ω (m, rad, m/s, rad/s).
    pub task: &'a crate::blocks::forward_kinematics::TaskState,
    /// J̇ω, m/s², rad/s².
    pub task_bias: &'a [f64; DOF],
    /// The model's parameters (footprint is given separately; limits and mass from here).
    pub model: &'a ModelParameters,
    /// The footprint [x_min, x_max] the ZMP must stay in, m.
    pub footprint: [f64; 2],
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
/// F_y, F_x, T, the joint and sole barriers) without building the rows: the check of a tick
/// whose request violates nothing, with the [`Loads`] it computed on the way. Equal to
/// [`constraint_rows`]' slacks to rounding (tested); rows switched off have slack 1.
pub fn slacks(
    inputs: &ConstraintInputs,
    config: &ConstraintConfig,
    dw: &[f64; DOF],
) -> ([f64; CONSTRAINT_ROWS], Loads) {
    let mut s = [1.0; CONSTRAINT_ROWS];
    let loads = Loads::new(inputs, dw);
    let (moment, vertical) = (loads.moment, loads.vertical);
    s[0] = moment - inputs.footprint[0] * vertical;
    s[1] = inputs.footprint[1] * vertical - moment;
    s[2] = vertical - config.min_vertical * inputs.model.total_mass * inputs.model.gravity;
    if config.friction.is_finite() {
        let horizontal = loads.horizontal;
        s[3] = config.friction * vertical - horizontal;
        s[4] = config.friction * vertical + horizontal;
    }
    let limits = &inputs.model.limits;
    if config.torques {
        for k in 0..DOF {
            let t = loads.torques[k];
            let t_max = limits.joint(k).torque;
            s[5 + 2 * k] = t + t_max;
            s[6 + 2 * k] = t_max - t;
        }
    }
    let lambda = config.barrier_rate;
    if config.joint_angles {
        for k in 0..DOF {
            let sign = JointLimits::anatomical_sign(k);
            let [lo, hi] = limits.joint(k).angle;
            let (a, rate, acc) = (sign * inputs.q[k], sign * inputs.w[k], sign * dw[k]);
            let spring = 2.0 * lambda * rate;
            s[17 + 2 * k] = acc + spring + lambda * lambda * (a - (lo + config.angle_margin));
            s[18 + 2 * k] = -acc - spring + lambda * lambda * ((hi - config.angle_margin) - a);
        }
    }
    if config.floor_clearance {
        let foot = SoleKinematics::new(inputs, dw);
        s[29] = foot.slack(inputs.model.footprint_min, lambda);
        s[30] = foot.slack(inputs.model.footprint_max, lambda);
    }
    (s, loads)
}

/// The swing foot's height terms at one tick, for the slacks of the sole rows.
struct SoleKinematics {
    sin: f64,
    cos: f64,
    /// Ankle height, its rate and acceleration; foot angle rate and acceleration.
    y: [f64; 3],
    angle: [f64; 2],
}

impl SoleKinematics {
    fn new(inputs: &ConstraintInputs, dw: &[f64; DOF]) -> SoleKinematics {
        let (p, v) = (&inputs.task.position, &inputs.task.velocity);
        let (sin, cos) = crate::trig::sin_cos(p[5]);
        let j = inputs.jacobian;
        SoleKinematics {
            sin,
            cos,
            y: [p[4], v[4], dot(&j[4], dw) + inputs.task_bias[4]],
            angle: [v[5], dot(&j[5], dw) + inputs.task_bias[5]],
        }
    }

    /// ḧ + 2λ ḣ + λ² h of the sole point at `x` (foot frame, m).
    fn slack(&self, x: f64, lambda: f64) -> f64 {
        let h = self.y[0] + x * self.sin;
        let rate = self.y[1] + x * self.cos * self.angle[0];
        let acc =
            self.y[2] + x * (self.cos * self.angle[1] - self.sin * self.angle[0] * self.angle[0]);
        acc + 2.0 * lambda * rate + lambda * lambda * h
    }
}

/// The 31 rows c·ω̇ ≥ d of the module docs; rows of classes switched off are zero rows that
/// always hold (c = 0, d = −1), so the bit positions never move.
pub fn constraint_rows(inputs: &ConstraintInputs, config: &ConstraintConfig) -> ConstraintRows {
    let mut rows = ConstraintRows {
        normal: [[0.0; DOF]; CONSTRAINT_ROWS],
        bound: [0.0; CONSTRAINT_ROWS],
    };
    for i in 0..CONSTRAINT_ROWS {
        (rows.normal[i], rows.bound[i]) = constraint_row(inputs, config, i);
    }
    rows
}

/// Row `i` (0..31) of [`constraint_rows`]: (c_i, d_i) with c_i·ω̇ ≥ d_i; a row of a class
/// switched off is (0, −1), which always holds.
pub fn constraint_row(
    inputs: &ConstraintInputs,
    config: &ConstraintConfig,
    i: usize,
) -> ([f64; DOF], f64) {
    let never = ([0.0; DOF], -1.0);
    let z = inputs.reaction;
    let combine = |a: f64, b: f64, u: &[f64; DOF], v: &[f64; DOF]| -> [f64; DOF] {
        core::array::from_fn(|k| a * u[k] + b * v[k])
    };
    let (x_min, x_max) = (inputs.footprint[0], inputs.footprint[1]);
    let limits: &JointLimits = &inputs.model.limits;
    let (lambda, margin) = (config.barrier_rate, config.angle_margin);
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
        2 => {
            let weight = inputs.model.total_mass * inputs.model.gravity;
            (z.vertical, config.min_vertical * weight - z.vertical0)
        }
        // 3, 4: −μ F_y ≤ F_x ≤ μ F_y
        3 | 4 if config.friction.is_finite() => {
            let (mu, side) = (config.friction, if i == 3 { -1.0 } else { 1.0 });
            (
                combine(mu, side, &z.vertical, &z.horizontal),
                -side * z.horizontal0 - mu * z.vertical0,
            )
        }
        // 5 + 2k, 6 + 2k: −T_max ≤ M_k·ω̇ − f_k ≤ T_max
        5..17 if config.torques => {
            let k = (i - 5) / 2;
            let t_max = limits.joint(k).torque;
            if (i - 5).is_multiple_of(2) {
                (inputs.mass[k], inputs.forces[k] - t_max)
            } else {
                (inputs.mass[k].map(|v| -v), -inputs.forces[k] - t_max)
            }
        }
        // 17 + 2k, 18 + 2k: second-order barriers on a = s q_k
        17..29 if config.joint_angles => {
            let k = (i - 17) / 2;
            let s = JointLimits::anatomical_sign(k);
            let [lo, hi] = limits.joint(k).angle;
            let (a, rate) = (s * inputs.q[k], s * inputs.w[k]);
            let mut e = [0.0; DOF];
            if (i - 17).is_multiple_of(2) {
                e[k] = s; // ä = s ω̇_k
                (
                    e,
                    -2.0 * lambda * rate - lambda * lambda * (a - (lo + margin)),
                )
            } else {
                e[k] = -s;
                (
                    e,
                    2.0 * lambda * rate - lambda * lambda * ((hi - margin) - a),
                )
            }
        }
        // 29, 30: heel and toe heights h ≥ 0
        29 | 30 if config.floor_clearance => {
            let x = if i == 29 {
                inputs.model.footprint_min
            } else {
                inputs.model.footprint_max
            };
            sole_barrier(inputs, x, lambda)
        }
        _ => never,
    }
}

/// The barrier row ḧ ≥ −2λ ḣ − λ² h of the swing-foot sole point at `x` (foot frame, m).
fn sole_barrier(inputs: &ConstraintInputs, x: f64, lambda: f64) -> ([f64; DOF], f64) {
    let (p, v) = (&inputs.task.position, &inputs.task.velocity);
    let (s, c) = crate::trig::sin_cos(p[5]);
    let h = p[4] + x * s;
    let h_rate = v[4] + x * c * v[5];
    let j = inputs.jacobian;
    // ḧ = (J_4 + x cos θ6 J_5)·ω̇ + bias_4 + x cos θ6 bias_5 − x sin θ6 θ̇6²
    let row = core::array::from_fn(|k| j[4][k] + x * c * j[5][k]);
    let offset = inputs.task_bias[4] + x * c * inputs.task_bias[5] - x * s * v[5] * v[5];
    (row, -2.0 * lambda * h_rate - lambda * lambda * h - offset)
}

/// The weight of [`Weighting`] at this tick; `None` when J is too close to singular for
/// JᵀDJ (then the caller uses W = I).
fn weight(weighting: &Weighting, jacobian: &[[f64; DOF]; DOF]) -> Option<Weight> {
    match weighting {
        Weighting::Joint => Some(Weight::IDENTITY),
        Weighting::Task(d) => {
            let mut w = [[0.0; DOF]; DOF];
            for i in 0..DOF {
                for k in 0..=i {
                    let mut s = 0.0;
                    for r in 0..DOF {
                        s += jacobian[r][i] * d[r] * jacobian[r][k];
                    }
                    w[i][k] = s;
                    w[k][i] = s;
                }
            }
            let trace = (0..DOF).map(|i| w[i][i]).sum::<f64>();
            for i in 0..DOF {
                w[i][i] += 1e-6 * trace / DOF as f64;
            }
            Weight::new(&w)
        }
    }
}

/// The constraint block: ω̇* of the module docs for the requested `dw`; `hint` is the previous
/// tick's [`ConstrainedControl::active`] (warm start). Allocation-free; at most four solves.
pub fn constrained_ctrl(
    inputs: &ConstraintInputs,
    config: &ConstraintConfig,
    dw: &[f64; DOF],
    hint: u32,
) -> ConstrainedControl {
    let (slack, loads) = slacks(inputs, config, dw);
    let mut violated = 0u32;
    for (i, s) in slack.iter().enumerate() {
        // a negative slack is a violation only beyond 1e-9 of the row's own unit (N, N m,
        // m/s², rad/s²: physically nothing) and beyond the solver's tolerance on its row: rows
        // at their bound to rounding (a swing foot at rest on the floor, its height's rounding
        // amplified by λ²) are no violation
        if *s < -1e-9 {
            let (c, d) = constraint_row(inputs, config, i);
            if !holds_to_rounding(&c, d, dw) {
                violated |= 1 << i;
            }
        }
    }
    let mut out = ConstrainedControl {
        dw: *dw,
        active: 0,
        violated,
        relaxed: 0,
        infeasible: false,
        loads,
        requested_zmp: crate::model::zmp(loads.moment, loads.vertical).unwrap_or(f64::NAN),
    };
    if violated == 0 {
        return out;
    }
    out.solve(inputs, config, dw, hint);
    out
}

/// The solution on the active set `hint` and its loads, if it is this tick's solution: its
/// multipliers ≥ 0 and every row holds (a row whose slack is negative is checked again against
/// its own rounding, 1e-12 of |c·x| + |d|).
fn warm_start(
    inputs: &ConstraintInputs,
    config: &ConstraintConfig,
    w: &Weight,
    dw: &[f64; DOF],
    hint: u32,
) -> Option<([f64; DOF], Loads)> {
    if hint == 0 || hint.count_ones() as usize > DOF {
        return None;
    }
    let (mut normals, mut bounds, mut n) = ([[0.0; DOF]; DOF], [0.0; DOF], 0);
    for i in (0..CONSTRAINT_ROWS).filter(|i| hint & (1 << i) != 0) {
        (normals[n], bounds[n]) = constraint_row(inputs, config, i);
        n += 1;
    }
    let (x, true) = solve_on_active_set(w, dw, &normals[..n], &bounds[..n], (1 << n) - 1)? else {
        return None;
    };
    let (slack, loads) = slacks(inputs, config, &x);
    let holds = (0..CONSTRAINT_ROWS).all(|i| {
        slack[i] >= 0.0 || {
            let (c, d) = constraint_row(inputs, config, i);
            let cx = dot(&c, &x);
            cx - d >= -1e-12 * (cx.abs() + d.abs())
        }
    });
    holds.then_some((x, loads))
}

impl ConstrainedControl {
    /// The QP of the module docs for the request `dw`, relaxing classes in order.
    fn solve(
        &mut self,
        inputs: &ConstraintInputs,
        config: &ConstraintConfig,
        dw: &[f64; DOF],
        hint: u32,
    ) {
        let out = self;
        let w = weight(&config.weighting, inputs.jacobian).unwrap_or(Weight::IDENTITY);
        // warm start: the previous tick's active set, if it is still this tick's (KKT: its
        // multipliers ≥ 0 and every row holds at its solution), is the answer without a QP
        if let Some((x, loads)) = warm_start(inputs, config, &w, dw, hint) {
            out.dw = x;
            out.active = hint;
            out.loads = loads;
            return;
        }
        let raw = constraint_rows(inputs, config);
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
                    return;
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
    }
}
