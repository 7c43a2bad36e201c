//! Block *inverse kinematics (accelerations)* (paper sec. 2): ω̇ from the task accelerations.
//!
//! Double differentiation of the forward kinematics gives p̈ = J(q) ω̇ + J̇(q, ω) ω, so
//! ω̇ = J⁻¹ (p̈ - J̇ω). For the task coordinates of this biped J is block lower-triangular:
//! the pelvis depends on q1, q2; the trunk angle is q1 + q2 + q3; the swing ankle depends on
//! q1..q5; the swing-foot angle is q1 + … + q6. So the solve is symbolic in structure, as the
//! paper says: two 2×2 solves (stance leg, swing leg) and two substitutions, about 40 flops.
//!
//! Near a straightened knee a 2×2 block becomes singular. Where its smallest singular value
//! σ_min falls below `epsilon`, the block is solved by damped least squares
//! x = (AᵀA + λ² I)⁻¹ Aᵀ b with λ² = ε² - σ_min², which is exact at σ_min = ε and bounded
//! (|x| ≤ |b| / (2 ε)) as σ_min → 0: no NaN and no unbounded torque; the result is flagged.

use crate::model::DOF;

/// Default singular-value threshold of a leg block, m (a 2×2 leg Jacobian has units m/rad).
pub const EPSILON: f64 = 0.02;

/// The result of the acceleration solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointAccelerations {
    /// ω̇, rad/s², joints q1..q6.
    pub dw: [f64; DOF],
    /// Determinant and squared Frobenius norm of the stance-leg and swing-leg blocks (their
    /// singular values follow: see [`JointAccelerations::sigma_min`]).
    pub blocks: [(f64, f64); 2],
    /// Whether either block was damped (near-singular).
    pub damped: bool,
}

impl JointAccelerations {
    /// Smallest singular values of the stance-leg and swing-leg blocks, m.
    pub fn sigma_min(&self) -> [f64; 2] {
        sigma_min(&self.blocks)
    }
}

/// Smallest singular values of 2×2 blocks given as (determinant, squared Frobenius norm).
pub fn sigma_min(blocks: &[(f64, f64); 2]) -> [f64; 2] {
    blocks.map(|(det, frob)| libm::sqrt(sigma_min2(det, frob)))
}

/// σ_min² of a 2×2 matrix from its determinant and squared Frobenius norm.
#[inline]
fn sigma_min2(det: f64, frob: f64) -> f64 {
    let disc = libm::sqrt((frob * frob - 4.0 * det * det).max(0.0));
    ((frob - disc) * 0.5).max(0.0)
}

/// Solves J ω̇ = `rhs` (rhs = p̈* - J̇ω) for the block structure described above, the rows of
/// the absolute angles (trunk, swing foot) being ones
/// ([`crate::blocks::forward_kinematics::is_absolute_angle`]).
///
/// Never divides by zero; on finite input the output is finite.
#[inline]
pub fn joint_accelerations(
    j: &[[f64; DOF]; DOF],
    rhs: &[f64; DOF],
    epsilon: f64,
) -> JointAccelerations {
    // stance leg: pelvis rows 0, 1 over joints 0, 1
    let (x01, s0, d0) = solve2(
        [[j[0][0], j[0][1]], [j[1][0], j[1][1]]],
        [rhs[0], rhs[1]],
        epsilon,
    );
    // trunk row 2, an absolute angle (J's row: ones, `is_absolute_angle`): w0 + w1 + w2 = rhs2
    let w2 = rhs[2] - x01[0] - x01[1];
    // swing ankle rows 3, 4 over joints 3, 4
    let known = [x01[0], x01[1], w2];
    let r3 = rhs[3] - (j[3][0] * known[0] + j[3][1] * known[1] + j[3][2] * known[2]);
    let r4 = rhs[4] - (j[4][0] * known[0] + j[4][1] * known[1] + j[4][2] * known[2]);
    let (x34, s1, d1) = solve2([[j[3][3], j[3][4]], [j[4][3], j[4][4]]], [r3, r4], epsilon);
    // swing foot row 5, an absolute angle: w0 + … + w5 = rhs5
    let w5 = rhs[5] - (x01[0] + x01[1] + w2 + x34[0] + x34[1]);
    JointAccelerations {
        dw: [x01[0], x01[1], w2, x34[0], x34[1], w5],
        blocks: [s0, s1],
        damped: d0 || d1,
    }
}

/// Solves A x = b for a 2×2 A, damped below σ_min = ε. Returns (x, (det, |A|²_F), damped).
///
/// σ_min ≥ ε ⟺ det² ≥ ε² (|A|²_F - ε²) (from σ_min² = (F - √(F² - 4 det²)) / 2), so the
/// well-conditioned case needs no square root.
#[inline]
fn solve2(a: [[f64; 2]; 2], b: [f64; 2], epsilon: f64) -> ([f64; 2], (f64, f64), bool) {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let frob = a[0][0] * a[0][0] + a[0][1] * a[0][1] + a[1][0] * a[1][0] + a[1][1] * a[1][1];
    let eps2 = epsilon * epsilon;
    if det * det >= eps2 * (frob - eps2) && det != 0.0 {
        let inv = 1.0 / det;
        (
            [
                (a[1][1] * b[0] - a[0][1] * b[1]) * inv,
                (a[0][0] * b[1] - a[1][0] * b[0]) * inv,
            ],
            (det, frob),
            false,
        )
    } else {
        // (AᵀA + λ²I) x = Aᵀ b, λ² = ε² - σ²: the system's eigenvalues are ≥ ε² > 0
        let lambda2 = (eps2 - sigma_min2(det, frob)).max(0.0) + f64::MIN_POSITIVE;
        let n00 = a[0][0] * a[0][0] + a[1][0] * a[1][0] + lambda2;
        let n01 = a[0][0] * a[0][1] + a[1][0] * a[1][1];
        let n11 = a[0][1] * a[0][1] + a[1][1] * a[1][1] + lambda2;
        let g0 = a[0][0] * b[0] + a[1][0] * b[1];
        let g1 = a[0][1] * b[0] + a[1][1] * b[1];
        let inv = 1.0 / (n00 * n11 - n01 * n01);
        (
            [(n11 * g0 - n01 * g1) * inv, (n00 * g1 - n01 * g0) * inv],
            (det, frob),
            true,
        )
    }
}

/// J⁻¹ by the block structure above, applied without forming it: two 2×2 inverses and two
/// reciprocals, then substitutions (about 30 flops per solve, no damping). Rows of J: task
/// coordinates (pelvis x, y, trunk, swing ankle x, y, swing foot); columns: joints q1..q6.
#[derive(Debug, Clone, Copy)]
pub struct TaskJacobianInverse<'a> {
    j: &'a [[f64; DOF]; DOF],
    stance: [[f64; 2]; 2],
    swing: [[f64; 2]; 2],
    inv22: f64,
    inv55: f64,
}

impl<'a> TaskJacobianInverse<'a> {
    /// The inverse of `j`, or `None` when a leg block is singular to working precision
    /// (|det| ≤ 10⁻⁸ of its squared Frobenius norm: a condition number above about 10⁸) or
    /// j22, j55 vanish.
    pub fn new(j: &'a [[f64; DOF]; DOF]) -> Option<Self> {
        let stance = inverse2([[j[0][0], j[0][1]], [j[1][0], j[1][1]]])?;
        let swing = inverse2([[j[3][3], j[3][4]], [j[4][3], j[4][4]]])?;
        if !(j[2][2].abs() > 1e-12 && j[5][5].abs() > 1e-12) {
            return None;
        }
        Some(TaskJacobianInverse {
            j,
            stance,
            swing,
            inv22: 1.0 / j[2][2],
            inv55: 1.0 / j[5][5],
        })
    }

    /// x = J⁻¹ r (r in task units, x in rad/s² for task accelerations).
    #[inline]
    pub fn solve(&self, r: &[f64; DOF]) -> [f64; DOF] {
        let (j, a, b) = (self.j, &self.stance, &self.swing);
        let x0 = a[0][0] * r[0] + a[0][1] * r[1];
        let x1 = a[1][0] * r[0] + a[1][1] * r[1];
        let x2 = (r[2] - j[2][0] * x0 - j[2][1] * x1) * self.inv22;
        let r3 = r[3] - (j[3][0] * x0 + j[3][1] * x1 + j[3][2] * x2);
        let r4 = r[4] - (j[4][0] * x0 + j[4][1] * x1 + j[4][2] * x2);
        let x3 = b[0][0] * r3 + b[0][1] * r4;
        let x4 = b[1][0] * r3 + b[1][1] * r4;
        let partial = j[5][0] * x0 + j[5][1] * x1 + j[5][2] * x2 + j[5][3] * x3 + j[5][4] * x4;
        [x0, x1, x2, x3, x4, (r[5] - partial) * self.inv55]
    }

    /// y = J⁻ᵀ c: the solution of Jᵀ y = c (back substitution, the swing foot first).
    #[inline]
    pub fn solve_transposed(&self, c: &[f64; DOF]) -> [f64; DOF] {
        let (j, a, b) = (self.j, &self.stance, &self.swing);
        let y5 = c[5] * self.inv55;
        let r3 = c[3] - j[5][3] * y5;
        let r4 = c[4] - j[5][4] * y5;
        // the swing block transposed: (Bᵀ)⁻¹ = (B⁻¹)ᵀ
        let y3 = b[0][0] * r3 + b[1][0] * r4;
        let y4 = b[0][1] * r3 + b[1][1] * r4;
        let y2 = (c[2] - j[3][2] * y3 - j[4][2] * y4 - j[5][2] * y5) * self.inv22;
        let r0 = c[0] - (j[2][0] * y2 + j[3][0] * y3 + j[4][0] * y4 + j[5][0] * y5);
        let r1 = c[1] - (j[2][1] * y2 + j[3][1] * y3 + j[4][1] * y4 + j[5][1] * y5);
        let y0 = a[0][0] * r0 + a[1][0] * r1;
        let y1 = a[0][1] * r0 + a[1][1] * r1;
        [y0, y1, y2, y3, y4, y5]
    }

    /// J⁻¹ as a matrix (row i: joint q_{i+1}).
    pub fn matrix(&self) -> [[f64; DOF]; DOF] {
        let mut out = [[0.0; DOF]; DOF];
        for c in 0..DOF {
            let x = self.solve(&core::array::from_fn(|i| if i == c { 1.0 } else { 0.0 }));
            for i in 0..DOF {
                out[i][c] = x[i];
            }
        }
        out
    }
}

/// The inverse of a 2×2 matrix, `None` when |det| ≤ 10⁻⁸ ‖A‖²_F (or not finite).
#[inline]
fn inverse2(a: [[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let frob = a[0][0] * a[0][0] + a[0][1] * a[0][1] + a[1][0] * a[1][0] + a[1][1] * a[1][1];
    if !(det.abs() > 1e-8 * frob) {
        return None;
    }
    let inv = 1.0 / det;
    Some([
        [a[1][1] * inv, -a[0][1] * inv],
        [-a[1][0] * inv, a[0][0] * inv],
    ])
}
