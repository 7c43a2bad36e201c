//! The ground reaction on the stance foot, the zero-moment point (paper eqs. 6-7), the centre of
//! mass and the energy.
//!
//! Newton–Euler for the whole biped (the ground reaction is the only external force besides
//! gravity, g = (0, -g)): the reaction force is F = Σ_b m_b (a_b - g) and its moment about O
//! (z-component) is M_O = Σ_b [m_b (x_b (a_by + g) - y_b a_bx) + I_b θ̈_b]. The ground pressure is
//! equivalent to F acting at the ZMP (x_zmp, 0), so M_O = x_zmp F_y. Both are linear in ω̇:
//!
//! M_O = A·ω̇ + A0, F_y = C·ω̇ + C0, F_x = H·ω̇ + H0, x_zmp = (A·ω̇ + A0) / (C·ω̇ + C0),
//!
//! exactly, with the vertical accelerations in the denominator. The paper's eq. (7),
//! x_zmp + α0 = Σ α_i ω̇_i, is the same plane for a fixed x_zmp: (A - x_zmp C)·ω̇ = x_zmp C0 - A0.

use symbolica::atom::{Atom, AtomCore};

use super::chain::Chain;
use super::symbols::{DOF, number};
use super::{BodyMotion, Field, FunctionIr, Layout, Outputs, Quantity, Record, turns};
use crate::model::Model;

/// The ground-reaction coefficients and the centre of mass.
pub struct GroundReaction {
    /// A_j: ∂M_O/∂ω̇_j, N m s².
    pub moment: Vec<Atom>,
    /// A0: M_O at ω̇ = 0, N m.
    pub moment0: Atom,
    /// C_j: ∂F_y/∂ω̇_j, N s².
    pub vertical: Vec<Atom>,
    /// C0: F_y at ω̇ = 0, N.
    pub vertical0: Atom,
    /// H_j: ∂F_x/∂ω̇_j, N s².
    pub horizontal: Vec<Atom>,
    /// H0: F_x at ω̇ = 0, N.
    pub horizontal0: Atom,
    /// Centre of mass (x, y), m, and its velocity (vx, vy), m/s.
    pub com: [Atom; 4],
}

impl GroundReaction {
    /// Derives the coefficients.
    pub fn new(model: &Model, chain: &Chain, motions: &[BodyMotion]) -> GroundReaction {
        let g = number(model.gravity);
        let zero = || Atom::num(0);
        let mut moment = vec![zero(); DOF];
        let mut vertical = vec![zero(); DOF];
        let mut horizontal = vec![zero(); DOF];
        let (mut moment0, mut vertical0, mut horizontal0) = (zero(), zero(), zero());
        let mut com = [zero(), zero(), zero(), zero()];
        for (body, motion) in chain.bodies.iter().zip(motions) {
            let m = number(body.mass);
            let [x, y] = &body.com;
            for j in 0..DOF {
                let v = &motion.partial[j];
                let mut a = &m * &(x * &v[1] - y * &v[0]);
                if turns(body.angle, j) {
                    a += number(body.inertia);
                }
                moment[j] = &moment[j] + &a;
                vertical[j] = &vertical[j] + &(&m * &v[1]);
                horizontal[j] = &horizontal[j] + &(&m * &v[0]);
            }
            let [bx, by] = &motion.bias;
            moment0 += &m * &(x * &(by + &g) - y * bx);
            vertical0 += &m * &(by + &g);
            horizontal0 += &m * bx;
            let share = number(body.mass / model.total_mass());
            com[0] = &com[0] + &(&share * x);
            com[1] = &com[1] + &(&share * y);
            com[2] = &com[2] + &(&share * &motion.velocity[0]);
            com[3] = &com[3] + &(&share * &motion.velocity[1]);
        }
        let expand = |v: Vec<Atom>| v.into_iter().map(|e| e.expand()).collect::<Vec<_>>();
        GroundReaction {
            moment: expand(moment),
            moment0: moment0.expand(),
            vertical: expand(vertical),
            vertical0: vertical0.expand(),
            horizontal: expand(horizontal),
            horizontal0: horizontal0.expand(),
            com: com.map(|e| e.expand()),
        }
    }

    /// Adds the ZMP coefficients to `out`, as a `ZmpCoefficients` struct.
    pub fn zmp_layout(&self, out: &mut Outputs) -> Layout {
        Layout::Struct(
            Record::ZmpCoefficients,
            vec![
                (Field::Moment, out.array(self.moment.iter().cloned())),
                (Field::Moment0, out.value(self.moment0.clone())),
                (Field::Vertical, out.array(self.vertical.iter().cloned())),
                (Field::Vertical0, out.value(self.vertical0.clone())),
                (
                    Field::Horizontal,
                    out.array(self.horizontal.iter().cloned()),
                ),
                (Field::Horizontal0, out.value(self.horizontal0.clone())),
            ],
        )
    }

    /// Adds the centre of mass to `out`, as a `CentreOfMass` struct.
    pub fn com_layout(&self, out: &mut Outputs) -> Layout {
        Layout::Struct(
            Record::CentreOfMass,
            vec![
                (
                    Field::Position,
                    out.array([self.com[0].clone(), self.com[1].clone()]),
                ),
                (
                    Field::Velocity,
                    out.array([self.com[2].clone(), self.com[3].clone()]),
                ),
            ],
        )
    }

    /// `zmp_coefficients(trig, w) -> ZmpCoefficients`.
    pub fn zmp_fn(&self) -> FunctionIr {
        let mut out = Outputs::default();
        let layout = self.zmp_layout(&mut out);
        out.finish(
            Quantity::ZmpCoefficients,
            "Ground reaction on the stance foot as affine functions of ω̇: moment about the \
             stance ankle O, M_O = moment·ω̇ + moment0 (N m); vertical force F_y = vertical·ω̇ + \
             vertical0 (N); horizontal force F_x = horizontal·ω̇ + horizontal0 (N). \
             x_zmp = M_O / F_y (m, relative to O)."
                .into(),
            true,
            layout,
        )
    }

    /// `absolute_vertical_reaction(trig, w) -> VerticalReaction`: F_y as an affine function
    /// of the absolute angular accelerations θ̈ (θ̈_k = ω̇_1 + … + ω̇_k). With ω̇ = D θ̈
    /// (ω̇_k = θ̈_k − θ̈_(k−1)), C·ω̇ = Σ_k (C_k − C_(k+1)) θ̈_k, C_7 = 0: the plant's
    /// integrator stages have θ̈ at hand.
    pub fn absolute_vertical_fn(&self) -> FunctionIr {
        let mut out = Outputs::default();
        let next = |k: usize| {
            self.vertical
                .get(k + 1)
                .cloned()
                .unwrap_or_else(|| Atom::num(0))
        };
        let vertical = (0..DOF).map(|k| (&self.vertical[k] - &next(k)).expand());
        let layout = Layout::Struct(
            Record::VerticalReaction,
            vec![
                (Field::Vertical, out.array(vertical)),
                (Field::Vertical0, out.value(self.vertical0.clone())),
            ],
        );
        out.finish(
            Quantity::AbsoluteVerticalReaction,
            "Vertical ground reaction on the stance foot as an affine function of the absolute \
             angular accelerations θ̈_k = ω̇_1 + … + ω̇_k (body k = 1..6): \
             F_y = vertical·θ̈ + vertical0 (N; vertical in N s²)."
                .into(),
            true,
            layout,
        )
    }

    /// `centre_of_mass(trig, w) -> CentreOfMass`.
    pub fn centre_of_mass_fn(&self) -> FunctionIr {
        let mut out = Outputs::default();
        let layout = self.com_layout(&mut out);
        out.finish(
            Quantity::CentreOfMass,
            "Centre of mass of all seven bodies relative to O: position (x, y) in m and \
             velocity (vx, vy) in m/s."
                .into(),
            true,
            layout,
        )
    }
}

/// `energy(trig, w) -> Energy`: kinetic and potential energy, J.
pub fn energy_fn(model: &Model, chain: &Chain, motions: &[BodyMotion]) -> FunctionIr {
    use super::symbols::Symbols;
    let sym = Symbols::new();
    let g = number(model.gravity);
    let half = number(0.5);
    let mut kinetic = Atom::num(0);
    let mut potential = Atom::num(0);
    for (body, motion) in chain.bodies.iter().zip(motions) {
        let m = number(body.mass);
        let [vx, vy] = &motion.velocity;
        kinetic += &half * &m * &(vx * vx + vy * vy);
        if let Some(k) = body.angle {
            kinetic += &half * &number(body.inertia) * &sym.rate(k) * &sym.rate(k);
        }
        potential += &m * &g * &body.com[1];
    }
    let mut out = Outputs::default();
    let layout = Layout::Struct(
        Record::Energy,
        vec![
            (Field::Kinetic, out.value(kinetic.expand())),
            (Field::Potential, out.value(potential.expand())),
        ],
    );
    out.finish(
        Quantity::Energy,
        "Kinetic energy ½ Σ (m v² + I θ̇²) and potential energy Σ m g y (zero at floor height) \
         of all seven bodies, J."
            .into(),
        true,
        layout,
    )
}
