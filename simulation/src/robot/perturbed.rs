//! Model error without a new model file: the simulated robot's bodies heavier or lighter, and
//! stiffer or softer to turn, than the model file says — the controller keeps the file's.
//!
//! Scaling a body's mass by s_m and its inertia about its centre of mass by s_I, its centre of
//! mass staying where it is, adds a point mass Δm = (s_m − 1) m at that centre of mass and a
//! rotational inertia ΔI = (s_I − 1) I to the body. Both enter every dynamic term linearly, so
//! the perturbed robot is the generated model plus exact corrections: for a point p(θ) of the
//! chain with Jacobian J = ∂p/∂θ and bias J̇θ̇ = −Σ_k v_k θ̇_k² (each body's position is a sum
//! of vectors v_k(θ_k) turning with one angle each),
//!
//! M += Δm Jᵀ J + ΔI e_b e_bᵀ,  f += −Δm Jᵀ (J̇θ̇ + g ŷ),
//!
//! and the ground reaction, the centre of mass and the energy gain the point's share. The
//! geometry (task coordinates, body points, contact points) is unchanged. Tested against the
//! same independent oracles as the generated models (tests/dynamics.rs, tests/floating.rs:
//! kinetic energy body by body, the Lagrangian, a Newton–Euler pass, conservation).

use std::sync::Mutex;

use controller::{
    BipedModel, CentreOfMass, DOF, Energy, FLOATING_DOF, ModelParameters, TickTerms, Trig,
    VerticalReaction, ZmpCoefficients,
};

/// Factors on one body kind's mass and on its inertia about its centre of mass (1: the
/// model file's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyFactors {
    /// Mass factor.
    pub mass: f64,
    /// Inertia factor.
    pub inertia: f64,
}

impl Default for BodyFactors {
    fn default() -> Self {
        BodyFactors {
            mass: 1.0,
            inertia: 1.0,
        }
    }
}

/// The simulated robot's mass error against its model file, per body kind (both legs alike).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MassError {
    /// Both feet.
    pub foot: BodyFactors,
    /// Both shanks.
    pub shank: BodyFactors,
    /// Both thighs.
    pub thigh: BodyFactors,
    /// The trunk.
    pub trunk: BodyFactors,
}

impl MassError {
    /// Whether every factor is 1.
    pub fn is_none(&self) -> bool {
        *self == MassError::default()
    }

    /// The factors of body `b` in chain order (stance foot, stance shank, stance thigh, trunk,
    /// swing thigh, swing shank, swing foot).
    fn body(&self, b: usize) -> BodyFactors {
        match b {
            0 | 6 => self.foot,
            1 | 5 => self.shank,
            2 | 4 => self.thigh,
            _ => self.trunk,
        }
    }
}

/// The most distinct perturbed models one process makes (each lives for the process: the
/// scenarios hold `&'static` models).
pub const MAX_PERTURBED_MODELS: usize = 4096;

/// A generated model with a [`MassError`]: the simulated robot of a scenario with
/// `[plant_error]`.
#[derive(Debug)]
pub struct PerturbedModel {
    base: &'static dyn BipedModel,
    parameters: &'static ModelParameters,
    /// Per body in chain order: the added mass Δm (kg) and inertia ΔI (kg m²).
    extra: [(f64, f64); 7],
}

/// The perturbed models made so far: (base name, factor bits) → model.
static MADE: Mutex<Vec<(&'static str, [u64; 8], &'static PerturbedModel)>> = Mutex::new(Vec::new());

impl PerturbedModel {
    /// `base` with `error`, made once per process for each distinct pair (`None` after
    /// [`MAX_PERTURBED_MODELS`] distinct ones).
    pub fn get(
        base: &'static dyn BipedModel,
        error: &MassError,
    ) -> Option<&'static PerturbedModel> {
        let b = base.parameters();
        let key: [u64; 8] = [
            error.foot.mass,
            error.foot.inertia,
            error.shank.mass,
            error.shank.inertia,
            error.thigh.mass,
            error.thigh.inertia,
            error.trunk.mass,
            error.trunk.inertia,
        ]
        .map(f64::to_bits);
        let mut made = MADE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(m) = made.iter().find(|m| m.0 == b.name && m.1 == key) {
            return Some(m.2);
        }
        if made.len() >= MAX_PERTURBED_MODELS {
            return None;
        }
        let model: &'static PerturbedModel = Box::leak(Box::new(PerturbedModel::new(base, error)));
        made.push((b.name, key, model));
        Some(model)
    }

    fn new(base: &'static dyn BipedModel, error: &MassError) -> PerturbedModel {
        let b = base.parameters();
        let mut p = *b;
        let scale = |s: &mut controller::SegmentParameters, f: BodyFactors| {
            s.mass *= f.mass;
            s.inertia *= f.inertia;
        };
        scale(&mut p.shank, error.shank);
        scale(&mut p.thigh, error.thigh);
        scale(&mut p.trunk, error.trunk);
        p.foot.mass *= error.foot.mass;
        p.foot.inertia *= error.foot.inertia;
        p.total_mass = 2.0 * (p.foot.mass + p.shank.mass + p.thigh.mass) + p.trunk.mass;
        let (masses, inertias) = (
            [b.foot.mass, b.shank.mass, b.thigh.mass, b.trunk.mass],
            [
                b.foot.inertia,
                b.shank.inertia,
                b.thigh.inertia,
                b.trunk.inertia,
            ],
        );
        let kind = [0, 1, 2, 3, 2, 1, 0];
        let extra = core::array::from_fn(|body| {
            let f = error.body(body);
            let k = kind[body];
            ((f.mass - 1.0) * masses[k], (f.inertia - 1.0) * inertias[k])
        });
        PerturbedModel {
            base,
            parameters: Box::leak(Box::new(p)),
            extra,
        }
    }

    /// The model without the error.
    pub fn base(&self) -> &'static dyn BipedModel {
        self.base
    }
}

/// Sines and cosines of the absolute angles θ0..θ6 (θ0: the stance foot, 0 on the welded foot).
struct Angles {
    sin: [f64; 7],
    cos: [f64; 7],
}

impl Angles {
    fn new(trig: &Trig, foot: [f64; 2]) -> Angles {
        Angles {
            sin: core::array::from_fn(|k| if k == 0 { foot[0] } else { trig.sin[k - 1] }),
            cos: core::array::from_fn(|k| if k == 0 { foot[1] } else { trig.cos[k - 1] }),
        }
    }

    /// R(θ_k) u.
    fn turned(&self, k: usize, u: [f64; 2]) -> [f64; 2] {
        let (s, c) = (self.sin[k], self.cos[k]);
        [c * u[0] - s * u[1], s * u[0] + c * u[1]]
    }
}

/// A body's centre of mass relative to O: its position, ∂/∂θ_k (k = 0..6) and the bias
/// Σ_k ∂²p/∂θ_k² θ̇_k² for absolute rates θ̇.
struct Point {
    p: [f64; 2],
    d: [[f64; 2]; 7],
    bias: [f64; 2],
}

/// The centre of mass of body `b` (chain order) at `angles` with absolute rates `rates`.
fn centre(par: &ModelParameters, b: usize, angles: &Angles, rates: &[f64; 7]) -> Point {
    let (sh, tg, tr, ft) = (par.shank, par.thigh, par.trunk, par.foot);
    let up = |l: f64| [0.0, l];
    let foot = [ft.com_x, ft.com_y];
    // the chain's vectors (angle, vector in that body's upright frame) up to body b
    let terms: &[(usize, [f64; 2])] = match b {
        0 => &[(0, foot)],
        1 => &[(1, up(sh.com))],
        2 => &[(1, up(sh.length)), (2, up(tg.com))],
        3 => &[(1, up(sh.length)), (2, up(tg.length)), (3, up(tr.com))],
        4 => &[
            (1, up(sh.length)),
            (2, up(tg.length)),
            (4, up(-(tg.length - tg.com))),
        ],
        5 => &[
            (1, up(sh.length)),
            (2, up(tg.length)),
            (4, up(-tg.length)),
            (5, up(-(sh.length - sh.com))),
        ],
        _ => &[
            (1, up(sh.length)),
            (2, up(tg.length)),
            (4, up(-tg.length)),
            (5, up(-sh.length)),
            (6, foot),
        ],
    };
    let mut out = Point {
        p: [0.0; 2],
        d: [[0.0; 2]; 7],
        bias: [0.0; 2],
    };
    for &(k, u) in terms {
        let v = angles.turned(k, u);
        let w2 = rates[k] * rates[k];
        for a in 0..2 {
            out.p[a] += v[a];
            out.bias[a] -= v[a] * w2;
        }
        // ∂/∂θ (R(θ) u) = R(θ + π/2) u
        out.d[k][0] -= v[1];
        out.d[k][1] += v[0];
    }
    out
}

/// The fixed-stance Jacobian column sums: ∂p/∂q_j = Σ_(k ≥ j) ∂p/∂θ_k (k = 1..6).
fn joint_jacobian(point: &Point) -> [[f64; DOF]; 2] {
    let mut j = [[0.0; DOF]; 2];
    for a in 0..2 {
        let mut sum = 0.0;
        for k in (0..DOF).rev() {
            sum += point.d[k + 1][a];
            j[a][k] = sum;
        }
    }
    j
}

impl PerturbedModel {
    /// The fixed-stance corrections at `trig`, rates `w`: (body, Δm, ΔI, point, ∂p/∂q),
    /// bodies with an error only.
    fn points(&self, trig: &Trig, w: &[f64; DOF]) -> impl Iterator<Item = Correction> + '_ {
        let angles = Angles::new(trig, [0.0, 1.0]);
        let theta = controller::absolute(w);
        let rates: [f64; 7] = core::array::from_fn(|k| if k == 0 { 0.0 } else { theta[k - 1] });
        let base = self.base.parameters();
        (0..7)
            .filter(|&b| self.extra[b] != (0.0, 0.0))
            .map(move |b| {
                let point = centre(base, b, &angles, &rates);
                Correction {
                    body: b,
                    mass: self.extra[b].0,
                    inertia: self.extra[b].1,
                    jacobian: joint_jacobian(&point),
                    point,
                }
            })
    }
}

struct Correction {
    body: usize,
    mass: f64,
    inertia: f64,
    point: Point,
    jacobian: [[f64; DOF]; 2],
}

impl Correction {
    /// ∂p/∂θ_k, k = 1..6 (the welded foot's θ0 held).
    fn theta_jacobian(&self) -> [[f64; DOF]; 2] {
        core::array::from_fn(|a| core::array::from_fn(|k| self.point.d[k + 1][a]))
    }

    /// ∂θ_b/∂q_j: 1 for the joints below body b (none for the welded stance foot).
    fn turns(&self, j: usize) -> f64 {
        if j < self.body { 1.0 } else { 0.0 }
    }

    fn add_mass(&self, m: &mut [[f64; DOF]; DOF]) {
        let j = &self.jacobian;
        for r in 0..DOF {
            for c in 0..DOF {
                m[r][c] += self.mass * (j[0][r] * j[0][c] + j[1][r] * j[1][c])
                    + self.inertia * self.turns(r) * self.turns(c);
            }
        }
    }

    fn add_forces(&self, f: &mut [f64; DOF], g: f64) {
        let (j, b) = (&self.jacobian, &self.point.bias);
        for r in 0..DOF {
            f[r] -= self.mass * (j[0][r] * b[0] + j[1][r] * (b[1] + g));
        }
    }

    fn add_reaction(&self, z: &mut ZmpCoefficients, g: f64) {
        let (j, b, p) = (&self.jacobian, &self.point.bias, &self.point.p);
        let m = self.mass;
        for k in 0..DOF {
            z.moment[k] += m * (p[0] * j[1][k] - p[1] * j[0][k]) + self.inertia * self.turns(k);
            z.vertical[k] += m * j[1][k];
            z.horizontal[k] += m * j[0][k];
        }
        z.moment0 += m * (p[0] * (b[1] + g) - p[1] * b[0]);
        z.vertical0 += m * (b[1] + g);
        z.horizontal0 += m * b[0];
    }
}

impl BipedModel for PerturbedModel {
    fn parameters(&self) -> &'static ModelParameters {
        self.parameters
    }

    fn task_coordinates(&self, trig: &Trig) -> [f64; DOF] {
        self.base.task_coordinates(trig)
    }

    fn task_jacobian(&self, trig: &Trig) -> [[f64; DOF]; DOF] {
        self.base.task_jacobian(trig)
    }

    fn task_bias(&self, trig: &Trig, w: &[f64; DOF]) -> [f64; DOF] {
        self.base.task_bias(trig, w)
    }

    fn mass_matrix(&self, trig: &Trig) -> [[f64; DOF]; DOF] {
        let mut m = self.base.mass_matrix(trig);
        for c in self.points(trig, &[0.0; DOF]) {
            c.add_mass(&mut m);
        }
        m
    }

    fn forces(&self, trig: &Trig, w: &[f64; DOF]) -> [f64; DOF] {
        let mut f = self.base.forces(trig, w);
        let g = self.parameters.gravity;
        for c in self.points(trig, w) {
            c.add_forces(&mut f, g);
        }
        f
    }

    fn absolute_mass_matrix(&self, trig: &Trig) -> [[f64; DOF]; DOF] {
        let mut m = self.base.absolute_mass_matrix(trig);
        for c in self.points(trig, &[0.0; DOF]) {
            let j = c.theta_jacobian();
            for r in 0..DOF {
                for k in 0..DOF {
                    m[r][k] += c.mass * (j[0][r] * j[0][k] + j[1][r] * j[1][k]);
                }
            }
            if c.body > 0 {
                m[c.body - 1][c.body - 1] += c.inertia;
            }
        }
        m
    }

    fn absolute_forces(&self, trig: &Trig, w: &[f64; DOF]) -> [f64; DOF] {
        let mut f = self.base.absolute_forces(trig, w);
        let g = self.parameters.gravity;
        for c in self.points(trig, w) {
            let (j, b) = (c.theta_jacobian(), &c.point.bias);
            for r in 0..DOF {
                f[r] -= c.mass * (j[0][r] * b[0] + j[1][r] * (b[1] + g));
            }
        }
        f
    }

    fn absolute_vertical_reaction(&self, trig: &Trig, w: &[f64; DOF]) -> VerticalReaction {
        let mut v = self.base.absolute_vertical_reaction(trig, w);
        let g = self.parameters.gravity;
        for c in self.points(trig, w) {
            let j = c.theta_jacobian();
            for k in 0..DOF {
                v.vertical[k] += c.mass * j[1][k];
            }
            v.vertical0 += c.mass * (c.point.bias[1] + g);
        }
        v
    }

    fn zmp_coefficients(&self, trig: &Trig, w: &[f64; DOF]) -> ZmpCoefficients {
        let mut z = self.base.zmp_coefficients(trig, w);
        let g = self.parameters.gravity;
        for c in self.points(trig, w) {
            c.add_reaction(&mut z, g);
        }
        z
    }

    fn centre_of_mass(&self, trig: &Trig, w: &[f64; DOF]) -> CentreOfMass {
        let base = self.base.centre_of_mass(trig, w);
        let m0 = self.base.parameters().total_mass;
        let mut sum = [
            m0 * base.position[0],
            m0 * base.position[1],
            m0 * base.velocity[0],
            m0 * base.velocity[1],
        ];
        for c in self.points(trig, w) {
            let v = [
                controller::dot(&c.jacobian[0], w),
                controller::dot(&c.jacobian[1], w),
            ];
            for (s, x) in sum.iter_mut().zip([c.point.p[0], c.point.p[1], v[0], v[1]]) {
                *s += c.mass * x;
            }
        }
        let m = self.parameters.total_mass;
        CentreOfMass {
            position: [sum[0] / m, sum[1] / m],
            velocity: [sum[2] / m, sum[3] / m],
        }
    }

    fn energy(&self, trig: &Trig, w: &[f64; DOF]) -> Energy {
        let mut e = self.base.energy(trig, w);
        let g = self.parameters.gravity;
        let theta = controller::absolute(w);
        for c in self.points(trig, w) {
            let v = [
                controller::dot(&c.jacobian[0], w),
                controller::dot(&c.jacobian[1], w),
            ];
            let rate = if c.body == 0 { 0.0 } else { theta[c.body - 1] };
            e.kinetic += 0.5 * c.mass * (v[0] * v[0] + v[1] * v[1]) + 0.5 * c.inertia * rate * rate;
            e.potential += c.mass * g * c.point.p[1];
        }
        e
    }

    fn body_points(&self, trig: &Trig) -> [[f64; 2]; 8] {
        self.base.body_points(trig)
    }

    fn tick_terms(&self, trig: &Trig, w: &[f64; DOF]) -> TickTerms {
        let mut t = self.base.tick_terms(trig, w);
        let g = self.parameters.gravity;
        for c in self.points(trig, w) {
            c.add_mass(&mut t.mass);
            c.add_forces(&mut t.forces, g);
            c.add_reaction(&mut t.zmp, g);
        }
        t
    }

    fn floating_mass_matrix(
        &self,
        trig: &Trig,
        foot: &[f64; 2],
    ) -> [[f64; FLOATING_DOF]; FLOATING_DOF] {
        let mut m = self.base.floating_mass_matrix(trig, foot);
        let angles = Angles::new(trig, *foot);
        for (b, &(mass, inertia)) in self.extra.iter().enumerate() {
            let point = centre(self.base.parameters(), b, &angles, &[0.0; 7]);
            let j = floating_jacobian(&point);
            for r in 0..FLOATING_DOF {
                for c in 0..FLOATING_DOF {
                    m[r][c] += mass * (j[0][r] * j[0][c] + j[1][r] * j[1][c]);
                }
            }
            m[2 + b][2 + b] += inertia;
        }
        m
    }

    fn floating_forces(
        &self,
        trig: &Trig,
        foot: &[f64; 2],
        rates: &[f64; 7],
    ) -> [f64; FLOATING_DOF] {
        let mut f = self.base.floating_forces(trig, foot, rates);
        let angles = Angles::new(trig, *foot);
        let g = self.parameters.gravity;
        for (b, &(mass, _)) in self.extra.iter().enumerate() {
            let point = centre(self.base.parameters(), b, &angles, rates);
            let j = floating_jacobian(&point);
            for r in 0..FLOATING_DOF {
                f[r] -= mass * (j[0][r] * point.bias[0] + j[1][r] * (point.bias[1] + g));
            }
        }
        f
    }

    fn floating_contact_points(&self, trig: &Trig, foot: &[f64; 2]) -> [[[f64; 8]; 2]; 4] {
        self.base.floating_contact_points(trig, foot)
    }
}

/// ∂(O + p)/∂(x_O, y_O, θ0..θ6) of a point.
fn floating_jacobian(point: &Point) -> [[f64; FLOATING_DOF]; 2] {
    core::array::from_fn(|a| {
        core::array::from_fn(|r| match r {
            0 => f64::from(u8::from(a == 0)),
            1 => f64::from(u8::from(a == 1)),
            _ => point.d[r - 2][a],
        })
    })
}
