//! The derivation (the IR): symbolic expressions of every generated function, before optimisation.
//!
//! [`derive()`] turns a [`Model`] into a list of [`FunctionIr`]: for each function to be generated,
//! its name, documentation, inputs and output expressions (Symbolica atoms in the symbols of
//! [`symbols::Symbols`]) and the layout of its return value. Nothing here knows about Rust
//! syntax; [`crate::emit`] does, as bindgen keeps `ir/` apart from `codegen/`.

pub mod chain;
pub mod dynamics;
pub mod floating;
pub mod kinematics;
pub mod symbols;
pub mod zmp;

use symbolica::atom::Atom;

use crate::model::Model;
use chain::Chain;
use symbols::Symbols;

/// What a generated function computes. The emitter gives it its Rust name
/// ([`crate::emit::runtime`]); the derivation knows none.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// The six task coordinates p(q).
    TaskCoordinates,
    /// J = ∂p/∂q.
    TaskJacobian,
    /// J̇ω.
    TaskBias,
    /// M(q) of eq. (1).
    MassMatrix,
    /// f(q, ω) of eq. (1).
    Forces,
    /// M_θ(q), the mass matrix in the absolute angular rates.
    AbsoluteMassMatrix,
    /// f_θ(q, ω), the force vector in the absolute angular rates.
    AbsoluteForces,
    /// The vertical ground reaction as an affine function of the absolute angular accelerations.
    AbsoluteVerticalReaction,
    /// The ground-reaction (ZMP) coefficients.
    ZmpCoefficients,
    /// The centre of mass and its velocity.
    CentreOfMass,
    /// Kinetic and potential energy.
    Energy,
    /// The stick-figure points.
    BodyPoints,
    /// Everything of one control tick, with shared subexpressions.
    TickTerms,
    /// M(θ) of the floating-base biped.
    FloatingMassMatrix,
    /// f(θ, u) of the floating-base biped.
    FloatingForces,
    /// The feet's heel and toe points of the floating-base biped and their derivatives.
    FloatingContactPoints,
}

/// What a generated function takes as input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Inputs {
    /// The trigonometry of the absolute angles θ1..θ6 (and the joint rates ω, if it uses rates).
    Joint,
    /// The same trigonometry, sin θ0 and cos θ0 of the stance foot (and the absolute rates
    /// θ̇0..θ̇6, if it uses rates): the floating-base functions.
    Floating,
}

/// A group of named outputs returned together (the emitter maps it to a runtime struct).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Record {
    /// p, J, J̇ω, M, f and the ground-reaction coefficients of one tick.
    TickTerms,
    /// Moment, vertical and horizontal ground-reaction coefficients.
    ZmpCoefficients,
    /// Vertical ground-reaction coefficients in the absolute angular accelerations.
    VerticalReaction,
    /// Centre-of-mass position and velocity.
    CentreOfMass,
    /// Kinetic and potential energy.
    Energy,
}

/// A named member of a [`Record`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    /// Task coordinates p.
    Task,
    /// Task Jacobian J.
    Jacobian,
    /// J̇ω.
    TaskBias,
    /// Mass matrix M.
    Mass,
    /// Force vector f.
    Forces,
    /// ZMP-plane coefficients.
    Zmp,
    /// ∂M_O/∂ω̇.
    Moment,
    /// M_O at zero acceleration.
    Moment0,
    /// ∂F_y/∂ω̇ (or ∂F_y/∂θ̈).
    Vertical,
    /// F_y at zero acceleration.
    Vertical0,
    /// ∂F_x/∂ω̇.
    Horizontal,
    /// F_x at zero acceleration.
    Horizontal0,
    /// A position.
    Position,
    /// A velocity.
    Velocity,
    /// Kinetic energy.
    Kinetic,
    /// Potential energy.
    Potential,
}

/// How the flat list of output values is assembled into the function's return value.
#[derive(Debug, Clone)]
pub enum Layout {
    /// The output value with this index, an `f64`.
    Value(usize),
    /// A fixed-size array of the given elements.
    Array(Vec<Layout>),
    /// A record of named members.
    Struct(Record, Vec<(Field, Layout)>),
}

/// One function to generate.
pub struct FunctionIr {
    /// What it computes.
    pub name: Quantity,
    /// Documentation: what it computes, frame, units, order of outputs.
    pub doc: String,
    /// Whether the function takes rates (besides the trigonometry of the angles).
    pub uses_rates: bool,
    /// Which inputs it takes.
    pub inputs: Inputs,
    /// The output expressions, indexed by [`Layout::Value`].
    pub outputs: Vec<Atom>,
    /// The layout of the return value.
    pub layout: Layout,
}

/// Collects output expressions and hands out their indices while a layout is built.
#[derive(Default)]
pub struct Outputs {
    exprs: Vec<Atom>,
}

impl Outputs {
    /// Adds one scalar output.
    pub fn value(&mut self, e: Atom) -> Layout {
        self.exprs.push(e);
        Layout::Value(self.exprs.len() - 1)
    }

    /// Adds a vector of outputs.
    pub fn array(&mut self, es: impl IntoIterator<Item = Atom>) -> Layout {
        Layout::Array(es.into_iter().map(|e| self.value(e)).collect())
    }

    /// Adds a full n×n matrix that is symmetric: only the upper triangle becomes outputs.
    pub fn symmetric(&mut self, m: &[Vec<Atom>]) -> Layout {
        let n = m.len();
        let mut index = vec![vec![0usize; n]; n];
        for i in 0..n {
            for j in i..n {
                self.exprs.push(m[i][j].clone());
                index[i][j] = self.exprs.len() - 1;
                index[j][i] = index[i][j];
            }
        }
        Layout::Array(
            index
                .into_iter()
                .map(|row| Layout::Array(row.into_iter().map(Layout::Value).collect()))
                .collect(),
        )
    }

    /// Adds a full matrix, row by row.
    pub fn matrix(&mut self, m: &[Vec<Atom>]) -> Layout {
        Layout::Array(
            m.iter()
                .map(|row| self.array(row.iter().cloned()))
                .collect(),
        )
    }

    /// Finishes a function.
    pub fn finish(
        self,
        name: Quantity,
        doc: String,
        uses_rates: bool,
        layout: Layout,
    ) -> FunctionIr {
        FunctionIr {
            name,
            doc,
            uses_rates,
            inputs: Inputs::Joint,
            outputs: self.exprs,
            layout,
        }
    }

    /// Finishes a floating-base function ([`Inputs::Floating`]).
    pub fn finish_floating(
        self,
        name: Quantity,
        doc: String,
        uses_rates: bool,
        layout: Layout,
    ) -> FunctionIr {
        FunctionIr {
            inputs: Inputs::Floating,
            ..self.finish(name, doc, uses_rates, layout)
        }
    }
}

/// Per-body kinematic quantities shared by the dynamics, ZMP and energy.
pub struct BodyMotion {
    /// ∂r/∂q_j, the partial velocities of the centre of mass (Kane), j = 1..6, m/rad.
    pub partial: Vec<chain::Vec2>,
    /// Velocity of the centre of mass, m/s.
    pub velocity: chain::Vec2,
    /// Velocity-product part of the acceleration, (d/dt)(∂r/∂q) ω, m/s².
    pub bias: chain::Vec2,
}

/// Derives all quantities of `body`'s motion.
pub fn body_motion(sym: &Symbols, com: &chain::Vec2) -> BodyMotion {
    let partial = (0..symbols::DOF)
        .map(|j| [sym.d_joint(&com[0], j), sym.d_joint(&com[1], j)])
        .collect();
    let velocity = [sym.d_time(&com[0]), sym.d_time(&com[1])];
    let bias = [sym.d_time(&velocity[0]), sym.d_time(&velocity[1])];
    BodyMotion {
        partial,
        velocity,
        bias,
    }
}

/// Whether joint j (0-based) turns body angle `angle`: θ_k depends on q_j for j ≤ k.
pub fn turns(angle: Option<usize>, j: usize) -> bool {
    angle.is_some_and(|k| j <= k)
}

/// The complete derivation of one model.
pub struct Derivation {
    /// The functions, in the order they are emitted.
    pub functions: Vec<FunctionIr>,
}

/// Derives every generated function of `model`.
pub fn derive(model: &Model) -> Derivation {
    let sym = Symbols::new();
    let chain = Chain::new(model, &sym);
    let motions: Vec<BodyMotion> = chain
        .bodies
        .iter()
        .map(|b| body_motion(&sym, &b.com))
        .collect();
    let kin = kinematics::TaskKinematics::new(&sym, &chain);
    let dynamics = dynamics::KaneEquations::new(model, &chain, &motions);
    let zmp = zmp::GroundReaction::new(model, &chain, &motions);
    let absolute = dynamics.absolute();
    let floating = floating::FloatingEquations::new(model, &chain, &sym);

    let functions = vec![
        kin.coordinates_fn(),
        kin.jacobian_fn(),
        kin.bias_fn(),
        dynamics.mass_matrix_fn(),
        dynamics.forces_fn(),
        absolute.absolute_mass_matrix_fn(),
        absolute.absolute_forces_fn(),
        zmp.zmp_fn(),
        zmp.absolute_vertical_fn(),
        zmp.centre_of_mass_fn(),
        zmp::energy_fn(model, &chain, &motions),
        kinematics::body_points_fn(&chain),
        tick_terms_fn(&kin, &dynamics, &zmp),
        floating.mass_matrix_fn(),
        floating.forces_fn(),
        floating::contact_points_fn(model, &chain, &sym),
    ];
    Derivation { functions }
}

/// Everything the control tick needs, in one function so that Symbolica's common-subexpression
/// elimination works across M, f, J, J̇ω and the ZMP coefficients.
fn tick_terms_fn(
    kin: &kinematics::TaskKinematics,
    dynamics: &dynamics::KaneEquations,
    zmp: &zmp::GroundReaction,
) -> FunctionIr {
    let mut out = Outputs::default();
    let task = out.array(kin.coordinates.iter().cloned());
    let jacobian = out.matrix(&kin.jacobian);
    let bias = out.array(kin.bias.iter().cloned());
    let mass = out.symmetric(&dynamics.mass);
    let forces = out.array(dynamics.forces.iter().cloned());
    let zmp_layout = zmp.zmp_layout(&mut out);
    out.finish(
        Quantity::TickTerms,
        "Every model term of one control tick, computed together with shared subexpressions: \
         task coordinates, task Jacobian J, J̇ω, mass matrix M, forces f and the ground-reaction \
         coefficients (moment, vertical and horizontal force). Each field equals the function of the same \
         meaning in this module."
            .into(),
        true,
        Layout::Struct(
            Record::TickTerms,
            vec![
                (Field::Task, task),
                (Field::Jacobian, jacobian),
                (Field::TaskBias, bias),
                (Field::Mass, mass),
                (Field::Forces, forces),
                (Field::Zmp, zmp_layout),
            ],
        ),
    )
}
