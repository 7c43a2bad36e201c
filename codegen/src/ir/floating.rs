//! Kane's equations of the free (floating-base) biped: the same seven bodies with the stance
//! foot no longer fixed, for a simulated robot whose feet touch the floor through contact
//! forces instead of a weld.
//!
//! Coordinates, in this order (9): x_O, y_O — the position of the stance ankle O in the floor
//! frame, m; θ0 — the stance foot's absolute angle (0 = level), rad; θ1..θ6 — the absolute
//! angles of the other bodies, as in the fixed-stance equations. Generalized speeds u: their
//! rates (ẋ_O, ẏ_O, θ̇0, θ̇1..θ̇6). The chain is rooted at the stance ankle so that its bodies'
//! positions relative to O are the fixed-stance chain's (they depend on θ1..θ6 only) and the
//! fixed-stance equations are the special case x_O, y_O, θ0 held: rows and columns 4..9 of M
//! are M_θ, and f's are f_θ (tested). Which foot is the "stance" one is a choice of root: the
//! plant re-roots the state at a leg exchange by an exact change of coordinates.
//!
//! For body b with centre of mass r_b = O + ρ_b(θ): the partial velocities are (1, 0) and
//! (0, 1) for ẋ_O and ẏ_O and ∂ρ_b/∂θ_k for θ̇_k; its angle is one coordinate. So
//! M_jl = Σ_b m_b v_b^j · v_b^l + I_b [j = l = angle of b] and
//! f_j = Σ_b m_b (g − a_b|u̇=0) · v_b^j with a_b|u̇=0 = Σ_kl ∂²ρ_b/∂θ_k∂θ_l θ̇_k θ̇_l,
//! such that M u̇ = f + Q for the generalized forces Q of the joint torques and contact forces.

use symbolica::atom::{Atom, AtomCore};

use super::chain::{Chain, Vec2};
use super::symbols::{DOF, Symbols, number};
use super::{FunctionIr, Outputs, Quantity};
use crate::model::Model;

/// Number of floating-base coordinates.
pub const FLOATING_DOF: usize = DOF + 3;

/// M(θ) and f(θ, u) of the floating-base biped.
pub struct FloatingEquations {
    /// The mass matrix, 9×9, symmetric.
    pub mass: Vec<Vec<Atom>>,
    /// The force vector (gravity and velocity products), 9.
    pub forces: Vec<Atom>,
}

impl FloatingEquations {
    /// Derives M and f by Kane's method.
    pub fn new(model: &Model, chain: &Chain, sym: &Symbols) -> FloatingEquations {
        let g = number(model.gravity);
        let n = FLOATING_DOF;
        let mut mass = vec![vec![Atom::num(0); n]; n];
        let mut forces = vec![Atom::num(0); n];
        for (b, body) in chain.bodies.iter().enumerate() {
            let rho = if b == 0 {
                stance_foot_com(model, sym)
            } else {
                body.com.clone()
            };
            let angle = body.angle.map_or(2, |k| 3 + k);
            let mut partial: Vec<Vec2> = vec![
                [Atom::num(1), Atom::num(0)],
                [Atom::num(0), Atom::num(1)],
                [sym.d_foot_angle(&rho[0]), sym.d_foot_angle(&rho[1])],
            ];
            partial.extend((0..DOF).map(|k| [sym.d_angle(&rho[0], k), sym.d_angle(&rho[1], k)]));
            let velocity = [sym.d_time_floating(&rho[0]), sym.d_time_floating(&rho[1])];
            let bias = [
                sym.d_time_floating(&velocity[0]),
                sym.d_time_floating(&velocity[1]),
            ];
            let m = number(body.mass);
            let inertia = number(body.inertia);
            for j in 0..n {
                let vj = &partial[j];
                for l in j..n {
                    let vl = &partial[l];
                    let mut term = &m * &(&vj[0] * &vl[0] + &vj[1] * &vl[1]);
                    if j == angle && l == angle {
                        term += &inertia;
                    }
                    mass[j][l] = &mass[j][l] + &term;
                }
                // gravity (0, −g) and the velocity products
                let gravity = -(&m * &g * &vj[1]);
                let inertial = -(&m * &(&bias[0] * &vj[0] + &bias[1] * &vj[1]));
                forces[j] = &forces[j] + &gravity + &inertial;
            }
        }
        for j in 0..n {
            for l in j..n {
                mass[j][l] = mass[j][l].expand();
            }
            for l in 0..j {
                mass[j][l] = mass[l][j].clone();
            }
            forces[j] = forces[j].expand();
        }
        FloatingEquations { mass, forces }
    }

    /// `floating_mass_matrix(trig, foot) -> [[f64; 9]; 9]`.
    pub fn mass_matrix_fn(&self) -> FunctionIr {
        let mut out = Outputs::default();
        let layout = out.symmetric(&self.mass);
        out.finish_floating(
            Quantity::FloatingMassMatrix,
            format!(
                "Mass matrix M(θ) of the floating-base biped, 9×9, {ORDER}; entries in kg, kg m \
                 and kg m². Symmetric positive definite."
            ),
            false,
            layout,
        )
    }

    /// `floating_forces(trig, foot, rates) -> [f64; 9]`.
    pub fn forces_fn(&self) -> FunctionIr {
        let mut out = Outputs::default();
        let layout = out.array(self.forces.iter().cloned());
        out.finish_floating(
            Quantity::FloatingForces,
            format!(
                "Force vector f(θ, u) of the floating-base biped (gravity and velocity products), \
                 {ORDER}; N (x_O, y_O) and N m; so that M u̇ = f + Q: a joint torque T_k (k = 1..6, q_k = θ_k − θ_(k−1)) \
                 gives Q = +T_k at θ_k and −T_k at θ_(k−1); a force F at a point p gives \
                 Q = (∂p/∂(x_O, y_O, θ))ᵀ F."
            ),
            true,
            layout,
        )
    }
}

/// `floating_contact_points(trig, foot) -> [[[f64; 8]; 2]; 4]`: the heel and toe of both feet
/// relative to O with their derivatives in θ0..θ6.
pub fn contact_points_fn(model: &Model, chain: &Chain, sym: &Symbols) -> FunctionIr {
    let (s0, c0) = sym.foot_sin_cos();
    let stance = |x: f64| -> Vec2 {
        let x = number(x);
        [(&c0 * &x).expand(), (&s0 * &x).expand()]
    };
    let points = [
        stance(model.footprint_min),
        stance(model.footprint_max),
        chain.swing_heel.clone(),
        chain.swing_toe.clone(),
    ];
    let mut out = Outputs::default();
    let layout = super::Layout::Array(
        points
            .iter()
            .map(|p| {
                super::Layout::Array(
                    p.iter()
                        .map(|axis| {
                            let mut values = vec![axis.clone(), sym.d_foot_angle(axis)];
                            values.extend((0..DOF).map(|k| sym.d_angle(axis, k)));
                            out.array(values)
                        })
                        .collect(),
                )
            })
            .collect(),
    );
    out.finish_floating(
        Quantity::FloatingContactPoints,
        "The contact points of the floating-base biped: stance heel, stance toe, swing heel, \
         swing toe (the footprint's ends at the sole), each as [x, y] relative to the stance \
         ankle O (m), each coordinate followed by its derivatives in θ0..θ6 (m/rad): \
         `[point][axis] = [p, ∂p/∂θ0, …, ∂p/∂θ6]`. In the floor frame a point is O + p; its \
         velocity (ẋ_O, ẏ_O) + Σ_k ∂p/∂θ_k θ̇_k, and a force F there is the generalized force \
         (F_x, F_y, Σ_axis F_axis ∂p_axis/∂θ0, …)."
            .into(),
        false,
        layout,
    )
}

/// The coordinate order of the floating-base functions, for their documentation.
const ORDER: &str = "in the order x_O, y_O (the stance ankle's position in the floor frame, m), \
θ0 (the stance foot's absolute angle, rad), θ1..θ6 (the absolute angles of the stance shank, \
stance thigh, trunk, swing thigh, swing shank, swing foot)";

/// The stance foot's centre of mass relative to its ankle, rotated by θ0.
fn stance_foot_com(model: &Model, sym: &Symbols) -> Vec2 {
    let (s0, c0) = sym.foot_sin_cos();
    let (x, y) = (number(model.foot.com_x), number(model.foot.com_y));
    [
        (&c0 * &x - &s0 * &y).expand(),
        (&s0 * &x + &c0 * &y).expand(),
    ]
}
