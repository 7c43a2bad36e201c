//! Forward kinematics of the six task coordinates (the geometric gait parameters) and their
//! double differentiation: p̈ = J(q) ω̇ + J̇(q, ω) ω (paper sec. 2, block *inverse kinematics
//! (accelerations)*).
//!
//! Task coordinates, relative to the stance ankle O, in this order:
//! 1 pelvis (hip) x, m · 2 pelvis y, m · 3 trunk absolute angle θ3, rad ·
//! 4 swing ankle x, m · 5 swing ankle y, m · 6 swing foot absolute angle θ6, rad.

use symbolica::atom::Atom;

use super::chain::{Chain, Vec2};
use super::symbols::{DOF, Symbols};
use super::{FunctionIr, Layout, Outputs, Quantity};

/// The task coordinates p(q), their Jacobian J = ∂p/∂q and J̇ω.
pub struct TaskKinematics {
    /// p(q), six expressions.
    pub coordinates: Vec<Atom>,
    /// `J[i][j]` = ∂p_i/∂q_j.
    pub jacobian: Vec<Vec<Atom>>,
    /// (J̇ ω)_i = Σ_k Σ_l ∂²p_i/∂θ_k∂θ_l θ̇_k θ̇_l, the acceleration of p_i when ω̇ = 0.
    pub bias: Vec<Atom>,
}

impl TaskKinematics {
    /// Derives p, J and J̇ω from the chain.
    pub fn new(sym: &Symbols, chain: &Chain) -> TaskKinematics {
        let coordinates = vec![
            chain.hip[0].clone(),
            chain.hip[1].clone(),
            sym.angle(2),
            chain.swing_ankle[0].clone(),
            chain.swing_ankle[1].clone(),
            sym.angle(5),
        ];
        let jacobian = coordinates
            .iter()
            .map(|p| (0..DOF).map(|j| sym.d_joint(p, j)).collect())
            .collect();
        let bias = coordinates
            .iter()
            .map(|p| sym.d_time(&sym.d_time(p)))
            .collect();
        TaskKinematics {
            coordinates,
            jacobian,
            bias,
        }
    }

    /// `task_coordinates(trig) -> [f64; 6]`.
    pub fn coordinates_fn(&self) -> FunctionIr {
        let mut out = Outputs::default();
        let layout = out.array(self.coordinates.iter().cloned());
        out.finish(
            Quantity::TaskCoordinates,
            format!(
                "Task coordinates p(q) relative to the stance ankle O: {TASK_ORDER}. \
                 Units m and rad."
            ),
            false,
            layout,
        )
    }

    /// `task_jacobian(trig) -> [[f64; 6]; 6]`.
    pub fn jacobian_fn(&self) -> FunctionIr {
        let mut out = Outputs::default();
        let layout = out.matrix(&self.jacobian);
        out.finish(
            Quantity::TaskJacobian,
            format!(
                "Task Jacobian J(q) = ∂p/∂q, row i = task coordinate i ({TASK_ORDER}), \
                 column j = joint q_j. Units m/rad (position rows) and 1 (angle rows)."
            ),
            false,
            layout,
        )
    }

    /// `task_bias(trig, w) -> [f64; 6]`.
    pub fn bias_fn(&self) -> FunctionIr {
        let mut out = Outputs::default();
        let layout = out.array(self.bias.iter().cloned());
        out.finish(
            Quantity::TaskBias,
            format!(
                "J̇(q, ω) ω: the task accelerations when ω̇ = 0, so that p̈ = J ω̇ + J̇ω. \
                 Order as the task coordinates ({TASK_ORDER}); units m/s² and rad/s²."
            ),
            true,
            layout,
        )
    }
}

/// The order of the task coordinates, for documentation.
pub const TASK_ORDER: &str = "[pelvis x, pelvis y, trunk angle θ3, swing ankle x, swing ankle y, \
                              swing foot angle θ6]";

/// `body_points(trig) -> [[f64; 2]; 8]`: the joints of the stick figure.
pub fn body_points_fn(chain: &Chain) -> FunctionIr {
    let mut out = Outputs::default();
    let points: [&Vec2; 8] = [
        &chain.stance_knee,
        &chain.hip,
        &chain.trunk_top,
        &chain.swing_knee,
        &chain.swing_ankle,
        &chain.swing_heel,
        &chain.swing_toe,
        &chain.bodies[6].com,
    ];
    let layout = Layout::Array(
        points
            .iter()
            .map(|p| out.array([p[0].clone(), p[1].clone()]))
            .collect(),
    );
    out.finish(
        Quantity::BodyPoints,
        "Points of the stick figure, (x, y) in m relative to the stance ankle O: \
         [stance knee, hip, trunk top, swing knee, swing ankle, swing heel, swing toe, \
         swing foot centre of mass]. The stance ankle is (0, 0); the stance foot is fixed."
            .into(),
        false,
        layout,
    )
}
