//! Block *non-linear ctrl* (paper sec. 4): keep the zero-moment point inside the footprint.
//!
//! The ground reaction is affine in ω̇ (see [`crate::model::ZmpCoefficients`]): M_O = A·ω̇ + A0,
//! F_y = C·ω̇ + C0, x_zmp = M_O / F_y. For a fixed x the accelerations giving x_zmp = x form the
//! *ZMP-plane* n·ω̇ = b with n = A - x C, b = x C0 - A0 (the paper's eq. 7, exact: the vertical
//! accelerations in F_y are kept).
//!
//! The algorithm of sec. 4: compute x*_zmp of ω̇; if it is outside [x_min, x_max] (eq. 6), set it
//! to the violated margin and replace ω̇ by projection(ω̇) on that plane, otherwise keep ω̇.
//! The three operators of Fig. 3:
//! - [`Projection::Scale`]: ω̇*₁ = s ω̇, the length changed so that the tip lies in the plane;
//! - [`Projection::Perpendicular`] (default, "the best movement performance"): ω̇*₂ = the foot B
//!   of the perpendicular from the tip A, ω̇ - n (n·ω̇ - b) / |n|²;
//! - [`Projection::Single`]: ω̇*₃, five coordinates unchanged and one adjusted; we adjust the
//!   coordinate k with the largest |n_k| — the one with the most leverage on the ZMP, so the
//!   smallest change, and never a division by a vanishing coefficient.
//!
//! The check also reports F_y: with F_y ≤ 0 the foot would lift off and no ZMP exists.

use crate::blocks::forward_kinematics::TASK_COLUMNS;
use crate::model::{DOF, ZmpCoefficients, dot, zmp};

/// The projection operator of Fig. 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Projection {
    /// Transfer function 1: no check, no projection (the study of sec. 5).
    Off,
    /// ω̇*₁: scale the whole vector.
    Scale,
    /// ω̇*₂: perpendicular projection (default).
    #[default]
    Perpendicular,
    /// ω̇*₃: change only the coordinate with the largest plane coefficient.
    Single,
    /// Our addition: the perpendicular projection restricted to the accelerations that leave
    /// the swing foot's acceleration unchanged (Δω̇ in the null space of the swing-foot rows of
    /// J), so that balancing never disturbs the landing foot.
    SwingProtected,
    /// The generalisation: the nearest ω̇ (weighted) that keeps the ZMP in the footprint, the
    /// floor pushing, the friction cone, the torque and the joint limits
    /// ([`crate::ConstraintConfig`]).
    Constrained,
}

impl Projection {
    /// The code written to `trajectory.csv`'s `projection` column when this operator acted.
    pub fn code(self) -> u8 {
        match self {
            Projection::Off => 0,
            Projection::Scale => 1,
            Projection::Perpendicular => 2,
            Projection::Single => 3,
            Projection::SwingProtected => 4,
            Projection::Constrained => 5,
        }
    }

    /// The name used on the command line and in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Projection::Off => "off",
            Projection::Scale => "scale",
            Projection::Perpendicular => "perpendicular",
            Projection::Single => "single",
            Projection::SwingProtected => "swing-protected",
            Projection::Constrained => "constrained",
        }
    }

    /// Parses a name of [`Projection::name`].
    pub fn from_name(name: &str) -> Option<Projection> {
        [
            Projection::Off,
            Projection::Scale,
            Projection::Perpendicular,
            Projection::Single,
            Projection::SwingProtected,
            Projection::Constrained,
        ]
        .into_iter()
        .find(|p| p.name() == name)
    }
}

/// What the block did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpControl {
    /// ω̇*, rad/s², to be realised by inverse dynamics.
    pub dw: [f64; DOF],
    /// x*_zmp of the unmodified ω̇, m (NaN when F_y ≤ 0 there).
    pub zmp_requested: f64,
    /// x_zmp of ω̇*, m (NaN when F_y ≤ 0).
    pub zmp: f64,
    /// F_y of ω̇*, N.
    pub vertical: f64,
    /// The operator that acted, or `None` when the check passed (or was off).
    pub active: Option<Projection>,
    /// Whether the ZMP of ω̇* is outside the footprint or F_y ≤ 0 (no operator could help).
    pub infeasible: bool,
}

/// The algorithm of sec. 4 with footprint `[x_min, x_max]` (m, relative to the stance ankle);
/// `jacobian` is the task Jacobian J of the tick, which [`Projection::SwingProtected`] needs.
///
/// Allocation-free; never divides by zero (a degenerate plane falls back to the perpendicular
/// operator, and a plane with n = 0 leaves ω̇ unchanged and reports `infeasible`).
pub fn nonlinear_ctrl(
    coefficients: &ZmpCoefficients,
    dw: &[f64; DOF],
    x_min: f64,
    x_max: f64,
    projection: Projection,
    jacobian: &[[f64; DOF]; DOF],
) -> ZmpControl {
    let fy = coefficients.vertical_at(dw);
    let requested = zmp(coefficients.moment_at(dw), fy).unwrap_or(f64::NAN);
    let mut out = ZmpControl {
        dw: *dw,
        zmp_requested: requested,
        zmp: requested,
        vertical: fy,
        active: None,
        infeasible: false,
    };
    if projection == Projection::Off {
        out.infeasible = !(fy > 0.0 && requested >= x_min && requested <= x_max);
        return out;
    }
    let Some(target) = violated_margin(coefficients, dw, fy, requested, x_min, x_max) else {
        return out;
    };
    let plane = ZmpPlaneAt::new(coefficients, target, dw);
    if !(plane.nn > 0.0) {
        out.infeasible = true;
        return out;
    }
    let new = match projection {
        Projection::Scale => scale(&plane, dw),
        Projection::SwingProtected => swing_protected(&plane, dw, jacobian),
        Projection::Single => single(&plane, dw),
        Projection::Perpendicular | Projection::Off | Projection::Constrained => {
            perpendicular(&plane, dw)
        }
    };
    // ω̇* lies on the plane of `target`, so M_O = target · F_y there: only F_y is needed
    let fy = coefficients.vertical_at(&new);
    out.dw = new;
    out.zmp = if fy > 0.0 { target } else { f64::NAN };
    out.vertical = fy;
    out.active = Some(projection);
    out.infeasible = !(fy > 0.0);
    out
}

/// The margin of eq. (6) that the ZMP of ω̇ violates, or `None` when it lies inside. With
/// F_y ≤ 0 the ZMP is undefined; the plane of the nearer margin is taken, which, where
/// feasible, also restores a positive F_y.
#[inline]
fn violated_margin(
    coefficients: &ZmpCoefficients,
    dw: &[f64; DOF],
    fy: f64,
    requested: f64,
    x_min: f64,
    x_max: f64,
) -> Option<f64> {
    if !(fy > 0.0) {
        Some(if coefficients.moment_at(dw) >= 0.0 {
            x_max
        } else {
            x_min
        })
    } else if requested < x_min {
        Some(x_min)
    } else if requested > x_max {
        Some(x_max)
    } else {
        None
    }
}

/// The ZMP-plane n·ω̇ = b of one margin (eq. 7) and the residual n·ω̇ − b of the requested ω̇.
struct ZmpPlaneAt {
    n: [f64; DOF],
    b: f64,
    nn: f64,
    residual: f64,
}

impl ZmpPlaneAt {
    #[inline]
    fn new(coefficients: &ZmpCoefficients, target: f64, dw: &[f64; DOF]) -> ZmpPlaneAt {
        let n: [f64; DOF] =
            core::array::from_fn(|k| coefficients.moment[k] - target * coefficients.vertical[k]);
        let b = target * coefficients.vertical0 - coefficients.moment0;
        ZmpPlaneAt {
            nn: dot(&n, &n),
            residual: dot(&n, dw) - b,
            n,
            b,
        }
    }
}

/// ω̇*₂ = ω̇ − n (n·ω̇ − b) / |n|²: the foot B of the perpendicular (Fig. 3).
#[inline]
fn perpendicular(plane: &ZmpPlaneAt, dw: &[f64; DOF]) -> [f64; DOF] {
    // 1 / |n|² depends on the model terms only, not on ω̇: off the chain to ω̇*
    let s = plane.residual * (1.0 / plane.nn);
    core::array::from_fn(|k| dw[k] - s * plane.n[k])
}

/// ω̇*₁ = s ω̇ with n·(s ω̇) = b; the perpendicular projection when ω̇ is (nearly) parallel to
/// the plane, where no scaling reaches it.
#[inline]
fn scale(plane: &ZmpPlaneAt, dw: &[f64; DOF]) -> [f64; DOF] {
    let nd = plane.residual + plane.b; // n·ω̇
    let parallel_tolerance = 1e-9 * libm::sqrt(plane.nn) * (1.0 + libm::sqrt(dot(dw, dw)));
    if nd.abs() > parallel_tolerance {
        let s = plane.b / nd;
        dw.map(|v| v * s)
    } else {
        perpendicular(plane, dw)
    }
}

/// ω̇*₃: only the coordinate k with the largest |n_k| changes.
#[inline]
fn single(plane: &ZmpPlaneAt, dw: &[f64; DOF]) -> [f64; DOF] {
    let mut k = 0;
    for i in 1..DOF {
        if plane.n[i].abs() > plane.n[k].abs() {
            k = i;
        }
    }
    let mut new = *dw;
    new[k] -= plane.residual / plane.n[k];
    new
}

/// The perpendicular projection in the null space of the swing-foot rows of J:
/// ω̇* = ω̇ − (n·ω̇ − b) P n / (nᵀ P n); the perpendicular one where that space misses n.
#[inline]
fn swing_protected(plane: &ZmpPlaneAt, dw: &[f64; DOF], j: &[[f64; DOF]; DOF]) -> [f64; DOF] {
    match swing_null_space(j, &plane.n, plane.nn) {
        // P n = v / det, nᵀ P n = vn / det
        Some((v, vn)) => {
            let s = plane.residual * (1.0 / vn); // the reciprocal waits for J only
            core::array::from_fn(|k| dw[k] - s * v[k])
        }
        None => perpendicular(plane, dw),
    }
}

/// P n with P = I − Jcᵀ (Jc Jcᵀ)⁻¹ Jc, the orthogonal projector onto the null space of Jc, the
/// swing-foot rows 3..6 of the task Jacobian `j` (swing ankle x, y and foot angle): the part of
/// `n` (in ω̇ space) that leaves the swing foot's acceleration unchanged.
///
/// Returned scaled, without a division: (v, v·n) with v = det G · P n, G = Jc Jcᵀ, from the
/// adjugate of G (P n = n − Jcᵀ adj(G) Jc n / det G, and nᵀ P n = |n|² − cᵀ adj(G) c / det G
/// with c = Jc n), so the caller's one division is the only one on the chain to ω̇*. `None`
/// when G is singular to working precision (det below 1e-12 of the product of its diagonal,
/// which bounds it) or n lies (nearly, 1e-12 of |n|²) in the row space of Jc.
#[inline]
fn swing_null_space(j: &[[f64; DOF]; DOF], n: &[f64; DOF], nn: f64) -> Option<([f64; DOF], f64)> {
    let (r0, r1, r2) = (&j[3], &j[4], &j[5]);
    // the swing-ankle rows do not depend on q6 (J's structure, see TASK_COLUMNS)
    let ankle = |a: &[f64; DOF], b: &[f64; DOF]| -> f64 {
        let mut s = 0.0;
        for k in 0..TASK_COLUMNS[3] {
            s += a[k] * b[k];
        }
        s
    };
    let (g00, g01, g02) = (ankle(r0, r0), ankle(r0, r1), ankle(r0, r2));
    let (g11, g12, g22) = (ankle(r1, r1), ankle(r1, r2), dot(r2, r2));
    let c = [ankle(r0, n), ankle(r1, n), dot(r2, n)];
    let a00 = g11 * g22 - g12 * g12;
    let a01 = g02 * g12 - g01 * g22;
    let a02 = g01 * g12 - g02 * g11;
    let a11 = g00 * g22 - g02 * g02;
    let a12 = g01 * g02 - g00 * g12;
    let a22 = g00 * g11 - g01 * g01;
    let det = g00 * a00 + g01 * a01 + g02 * a02;
    let y = [
        a00 * c[0] + a01 * c[1] + a02 * c[2],
        a01 * c[0] + a11 * c[1] + a12 * c[2],
        a02 * c[0] + a12 * c[1] + a22 * c[2],
    ]; // adj(G) c
    let vn = nn * det - (c[0] * y[0] + c[1] * y[1] + c[2] * y[2]);
    if !(det > 1e-12 * g00 * g11 * g22 && vn > 1e-12 * nn * det) {
        return None;
    }
    let v = core::array::from_fn(|k| det * n[k] - (r0[k] * y[0] + r1[k] * y[1] + r2[k] * y[2]));
    Some((v, vn))
}
