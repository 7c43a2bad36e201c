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

/// Solves J ω̇ = `rhs` (rhs = p̈* - J̇ω) for the block structure described above.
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
    // reciprocals of J alone, computed while the leg solves run: no division waits for them
    let (inv22, inv55) = (1.0 / j[2][2], 1.0 / j[5][5]);
    // trunk row 2: j20 w0 + j21 w1 + j22 w2 = rhs2 (j22 = 1)
    let w2 = (rhs[2] - j[2][0] * x01[0] - j[2][1] * x01[1]) * inv22;
    // swing ankle rows 3, 4 over joints 3, 4
    let known = [x01[0], x01[1], w2];
    let r3 = rhs[3] - (j[3][0] * known[0] + j[3][1] * known[1] + j[3][2] * known[2]);
    let r4 = rhs[4] - (j[4][0] * known[0] + j[4][1] * known[1] + j[4][2] * known[2]);
    let (x34, s1, d1) = solve2([[j[3][3], j[3][4]], [j[4][3], j[4][4]]], [r3, r4], epsilon);
    let partial =
        j[5][0] * x01[0] + j[5][1] * x01[1] + j[5][2] * w2 + j[5][3] * x34[0] + j[5][4] * x34[1];
    let w5 = (rhs[5] - partial) * inv55;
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
