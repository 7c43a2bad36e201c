//! Kane's equations of the 7-body chain: M(q) ω̇ = f(q, ω) + T (paper eq. 1).
//!
//! Generalized speeds ω_j = q̇_j (eq. 2). For every body b with centre of mass r_b, mass m_b,
//! inertia I_b and absolute angle θ_k(b):
//! - partial velocities v_b^j = ∂r_b/∂q_j and partial angular velocities ∂θ̇_k/∂ω_j = [j ≤ k];
//! - generalized inertia forces F*_j = -Σ_b (m_b a_b · v_b^j + I_b θ̈_k [j ≤ k]),
//!   with a_b = Σ_l v_b^l ω̇_l + (velocity-product terms);
//! - generalized active forces F_j = Σ_b m_b g · v_b^j + T_j: a joint torque T_j acts with +T_j on
//!   the body after joint j and -T_j on the body before it, and θ_after - θ_before = q_j,
//!   so its generalized force is exactly T_j.
//!
//! Kane's F_j + F*_j = 0 gives M_jl = Σ_b m_b v_b^j · v_b^l + I_b [j ≤ k][l ≤ k] and
//! f_j = Σ_b m_b (g - a_b|ω̇=0) · v_b^j. The stance foot does not move and drops out.

use symbolica::atom::{Atom, AtomCore};

use super::chain::Chain;
use super::symbols::{DOF, number};
use super::{BodyMotion, FunctionIr, Outputs, Quantity, turns};
use crate::model::Model;

/// M(q) and f(q, ω).
pub struct KaneEquations {
    /// The mass matrix, 6×6, symmetric.
    pub mass: Vec<Vec<Atom>>,
    /// The force vector f (gravity and velocity products), 6.
    pub forces: Vec<Atom>,
}

impl KaneEquations {
    /// Derives M and f by Kane's method.
    pub fn new(model: &Model, chain: &Chain, motions: &[BodyMotion]) -> KaneEquations {
        let g = number(model.gravity);
        let mut mass = vec![vec![Atom::num(0); DOF]; DOF];
        let mut forces = vec![Atom::num(0); DOF];
        for (body, motion) in chain.bodies.iter().zip(motions) {
            if body.angle.is_none() {
                continue; // the stance foot is fixed
            }
            let m = number(body.mass);
            let inertia = number(body.inertia);
            for j in 0..DOF {
                let vj = &motion.partial[j];
                for l in j..DOF {
                    let vl = &motion.partial[l];
                    let mut term = &m * &(&vj[0] * &vl[0] + &vj[1] * &vl[1]);
                    if turns(body.angle, j) && turns(body.angle, l) {
                        term += &inertia;
                    }
                    mass[j][l] = &mass[j][l] + &term;
                }
                // gravity g = (0, -g): m g·v^j = -m g v^j_y; velocity products: -m a|ω̇=0 · v^j
                let gravity = -(&m * &g * &vj[1]);
                let inertial = -(&m * &(&motion.bias[0] * &vj[0] + &motion.bias[1] * &vj[1]));
                forces[j] = &forces[j] + &gravity + &inertial;
            }
        }
        for j in 0..DOF {
            for l in j..DOF {
                mass[j][l] = mass[j][l].expand();
            }
            for l in 0..j {
                mass[j][l] = mass[l][j].clone();
            }
            forces[j] = forces[j].expand();
        }
        KaneEquations { mass, forces }
    }

    /// The same equations with the absolute angular rates u_k = θ̇_k as generalized speeds
    /// (Kane's method allows any; these make the plant's forward dynamics cheapest):
    /// θ = T q with T_kj = [j ≤ k] and T⁻¹ = D (q_k = θ_k − θ_(k−1)), so
    /// M_θ = Dᵀ M D, M_θ,kl = M_kl − M_(k+1)l − M_k(l+1) + M_(k+1)(l+1), and f_θ = Dᵀ f,
    /// f_θ,k = f_k − f_(k+1) (indices past 6 give 0); the joint torques act as T_θ = Dᵀ T.
    /// In these speeds each entry of M_θ is a constant times cos(θ_k − θ_l) (plus a sine term
    /// for the foot's offset centre of mass), a far shorter polynomial than M's.
    pub fn absolute(&self) -> KaneEquations {
        let m = |k: usize, l: usize| -> Atom {
            if k < DOF && l < DOF {
                self.mass[k][l].clone()
            } else {
                Atom::num(0)
            }
        };
        let f = |k: usize| -> Atom {
            if k < DOF {
                self.forces[k].clone()
            } else {
                Atom::num(0)
            }
        };
        let mass = (0..DOF)
            .map(|k| {
                (0..DOF)
                    .map(|l| (m(k, l) - m(k + 1, l) - m(k, l + 1) + m(k + 1, l + 1)).expand())
                    .collect()
            })
            .collect();
        let forces = (0..DOF).map(|k| (f(k) - f(k + 1)).expand()).collect();
        KaneEquations { mass, forces }
    }

    /// `mass_matrix(trig) -> [[f64; 6]; 6]`.
    pub fn mass_matrix_fn(&self) -> FunctionIr {
        self.mass_fn(
            Quantity::MassMatrix,
            "Mass matrix M(q) of eq. (1), kg m², row and column j = joint q_j (q1 stance ankle, \
             q2 stance knee, q3 stance hip, q4 swing hip, q5 swing knee, q6 swing ankle). \
             Symmetric positive definite.",
        )
    }

    /// `forces(trig, w) -> [f64; 6]`.
    pub fn forces_fn(&self) -> FunctionIr {
        self.force_fn(
            Quantity::Forces,
            "Force vector f(q, ω) of eq. (1), N m, per joint q1..q6: gravity and velocity \
             products (Coriolis, centrifugal), so that M ω̇ = f + T.",
        )
    }

    /// `absolute_mass_matrix(trig) -> [[f64; 6]; 6]`, of equations from [`Self::absolute`].
    pub fn absolute_mass_matrix_fn(&self) -> FunctionIr {
        self.mass_fn(
            Quantity::AbsoluteMassMatrix,
            "Mass matrix M_θ(q) in the absolute angular rates θ̇_k = ω_1 + … + ω_k, kg m², row and \
             column k = body k (stance shank, stance thigh, trunk, swing thigh, swing shank, swing \
             foot): M_θ θ̈ = f_θ + T_θ with T_θ,k = T_k − T_(k+1). Equals Dᵀ M D, where \
             D maps θ̈ to ω̇ (ω̇_k = θ̈_k − θ̈_(k−1)). Symmetric positive definite.",
        )
    }

    /// `absolute_forces(trig, w) -> [f64; 6]`, of equations from [`Self::absolute`].
    pub fn absolute_forces_fn(&self) -> FunctionIr {
        self.force_fn(
            Quantity::AbsoluteForces,
            "Force vector f_θ(q, ω) in the absolute angular rates, N m, per body k = 1..6: \
             f_θ,k = f_k − f_(k+1) (f of `forces`, f_7 = 0), so that M_θ θ̈ = f_θ + T_θ.",
        )
    }

    /// The mass matrix as a function of the trigonometry of q (upper triangle as outputs).
    fn mass_fn(&self, name: Quantity, doc: &str) -> FunctionIr {
        let mut out = Outputs::default();
        let layout = out.symmetric(&self.mass);
        out.finish(name, doc.into(), false, layout)
    }

    /// The force vector as a function of the trigonometry of q and the rates ω.
    fn force_fn(&self, name: Quantity, doc: &str) -> FunctionIr {
        let mut out = Outputs::default();
        let layout = out.array(self.forces.iter().cloned());
        out.finish(name, doc.into(), true, layout)
    }
}
