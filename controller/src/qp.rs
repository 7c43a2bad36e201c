//! A dense, allocation-free quadratic-program solver for the six joint accelerations:
//!
//! min ½ (x − x_d)ᵀ W (x − x_d)  subject to  c_i·x ≥ d_i, i = 1..m (m ≤ [`MAX_ROWS`]),
//!
//! by the dual active-set method of Goldfarb & Idnani ("A numerically stable dual method for
//! solving strictly convex quadratic programs", Math. Programming 27, 1983), as eiquadprog
//! implements it: start at the unconstrained minimum x_d, add the most violated row, take
//! primal and dual steps, drop rows whose multiplier would turn negative. The factors are
//! J = L⁻ᵀ Q and R (Jᵀ N = [R; 0] for the active normals N, W = L Lᵀ), updated by Givens
//! rotations. Every active set it passes through is dual feasible, so a problem with no
//! violated row costs one pass over the rows and no factorisation.
//!
//! Failure is in the type: [`QpError::Infeasible`] when no x satisfies the rows (the row that
//! could not be added is named), [`QpError::IterationLimit`] after a bounded number of steps
//! (degenerate cycling). Never NaN on finite input: every division is by a quantity tested
//! positive first.

use crate::model::{DOF, dot};

/// The most rows a problem may have.
pub const MAX_ROWS: usize = 32;

/// Bound on the primal and dual steps of one solve (each adds or drops one row).
const MAX_STEPS: usize = 4 * MAX_ROWS;

/// Linear inequalities c_i·x ≥ d_i in x ∈ ℝ⁶, stored with ‖c_i‖ = 1 so that a violation is a
/// distance (in the units of x) and rows of different physical units compare.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inequalities {
    normal: [[f64; DOF]; MAX_ROWS],
    bound: [f64; MAX_ROWS],
    len: usize,
}

impl Default for Inequalities {
    fn default() -> Self {
        Inequalities::new()
    }
}

impl Inequalities {
    /// No rows.
    pub const fn new() -> Inequalities {
        Inequalities {
            normal: [[0.0; DOF]; MAX_ROWS],
            bound: [0.0; MAX_ROWS],
            len: 0,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Appends c·x ≥ d and returns its index, or `None` when [`MAX_ROWS`] rows are stored or
    /// the row is not finite. A row with c = 0 is kept as it is: it holds when d ≤ 0 and makes
    /// the problem infeasible otherwise.
    pub fn push(&mut self, c: &[f64; DOF], d: f64) -> Option<usize> {
        let norm = libm::sqrt(dot(c, c));
        // a finite norm means finite entries (short of overflow, caught as infinite)
        if self.len == MAX_ROWS || !d.is_finite() || !norm.is_finite() {
            return None;
        }
        let (c, d) = if norm > 0.0 {
            let inverse = 1.0 / norm;
            (c.map(|v| v * inverse), d * inverse)
        } else {
            (*c, d)
        };
        self.normal[self.len] = c;
        self.bound[self.len] = d;
        self.len += 1;
        Some(self.len - 1)
    }

    /// The normal c_i (unit length unless zero) and bound d_i of row `i`.
    pub fn row(&self, i: usize) -> (&[f64; DOF], f64) {
        (&self.normal[i], self.bound[i])
    }

    /// c_i·x − d_i: negative when row `i` is violated at `x`, a distance in the units of x.
    pub fn slack(&self, i: usize, x: &[f64; DOF]) -> f64 {
        dot(&self.normal[i], x) - self.bound[i]
    }

    /// The smallest slack over all rows at `x` (+∞ without rows).
    pub fn min_slack(&self, x: &[f64; DOF]) -> f64 {
        (0..self.len).fold(f64::INFINITY, |m, i| m.min(self.slack(i, x)))
    }
}

/// The weight W = L Lᵀ (symmetric positive definite), kept as L⁻ᵀ, the solver's start factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weight {
    inverse_factor: [[f64; DOF]; DOF],
}

impl Weight {
    /// W = I: the Euclidean distance in ω̇ (the paper's perpendicular projection).
    pub const IDENTITY: Weight = Weight {
        inverse_factor: [
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        ],
    };

    /// The weight W with W⁻¹ = M Mᵀ for an invertible `m`, or `None` when `m` is not finite.
    /// The solver starts from any such factor (Goldfarb–Idnani need J₀ J₀ᵀ = W⁻¹; L⁻ᵀ is one):
    /// for W = Jᵀ D J it is J⁻¹ D^(−1/2), with no factorisation. `m` must be invertible (W
    /// positive definite); the caller knows.
    pub fn from_inverse_factor(m: [[f64; DOF]; DOF]) -> Option<Weight> {
        // v · 0 is 0 for finite v and NaN for ±∞ and NaN: one sum tests all 36 entries
        let zero = m.iter().flatten().fold(0.0, |s, v| s + v * 0.0);
        (zero == 0.0).then_some(Weight { inverse_factor: m })
    }

    /// The weight of a symmetric matrix `w` (only its lower triangle is read), or `None` when
    /// it is not positive definite to working precision (a pivot ≤ 1e-14 of the largest
    /// diagonal entry) or not finite.
    pub fn new(w: &[[f64; DOF]; DOF]) -> Option<Weight> {
        let scale = (0..DOF).fold(0.0f64, |m, i| m.max(w[i][i]));
        if !(scale > 0.0 && scale.is_finite()) {
            return None;
        }
        // Cholesky factor L (lower), then L⁻¹ by forward substitution
        let mut l = *w;
        if !cholesky(&mut l, DOF, 1e-14 * scale) {
            return None;
        }
        let mut inv = [[0.0; DOF]; DOF]; // L⁻¹, lower
        for c in 0..DOF {
            inv[c][c] = 1.0 / l[c][c];
            for i in c + 1..DOF {
                let mut s = 0.0;
                for p in c..i {
                    s -= l[i][p] * inv[p][c];
                }
                inv[i][c] = s / l[i][i];
            }
        }
        let inverse_factor = core::array::from_fn(|i| core::array::from_fn(|k| inv[k][i]));
        inverse_factor
            .iter()
            .all(|r: &[f64; DOF]| r.iter().all(|v| v.is_finite()))
            .then_some(Weight { inverse_factor })
    }
}

/// A factor J₀ of the inverse weight, W⁻¹ = J₀ J₀ᵀ, applied to vectors without forming it
/// (for W = Jᵀ D J, J₀ = J⁻¹ D^(−1/2) by J's structure). [`solve_on_active_set`] needs only these
/// two products.
pub trait InverseFactor {
    /// J₀ v.
    fn apply(&self, v: &[f64; DOF]) -> [f64; DOF];
    /// J₀ᵀ c.
    fn apply_transposed(&self, c: &[f64; DOF]) -> [f64; DOF];
}

impl InverseFactor for Weight {
    #[inline]
    fn apply(&self, v: &[f64; DOF]) -> [f64; DOF] {
        core::array::from_fn(|i| dot(&self.inverse_factor[i], v))
    }

    #[inline]
    fn apply_transposed(&self, c: &[f64; DOF]) -> [f64; DOF] {
        let j = &self.inverse_factor;
        core::array::from_fn(|k| (0..DOF).fold(0.0, |s, i| s + j[i][k] * c[i]))
    }
}

/// The solution of a quadratic program.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpSolution {
    /// The minimiser x*.
    pub x: [f64; DOF],
    /// Bit i set: row i is active (holds with equality and carries a multiplier).
    pub active: u32,
    /// The Lagrange multipliers of the active rows (≥ 0), in the order of [`Self::rows`]; with
    /// the unit-normal rows of [`Inequalities`]: W (x* − x_d) = Σ λ_i c_i.
    pub multipliers: [f64; DOF],
    /// The active rows' indices, `active_len` of them.
    pub rows: [u8; DOF],
    /// Number of active rows.
    pub active_len: usize,
    /// Rows added and dropped on the way.
    pub steps: usize,
}

/// Why a quadratic program has no solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpError {
    /// No x satisfies every row: `row` could not be added to the rows active then (`active`,
    /// a bit set like [`QpSolution::active`]).
    Infeasible {
        /// The row that could not be satisfied.
        row: usize,
        /// The rows active when it failed.
        active: u32,
    },
    /// More than the bounded number of steps (degenerate cycling); never seen in the tests.
    IterationLimit,
}

/// The active set and its factors.
struct ActiveSet {
    j: [[f64; DOF]; DOF],
    r: [[f64; DOF]; DOF],
    rows: [u8; DOF],
    u: [f64; DOF],
    q: usize,
    mask: u32,
}

impl ActiveSet {
    /// d = Jᵀ n.
    #[inline]
    fn project(&self, n: &[f64; DOF]) -> [f64; DOF] {
        core::array::from_fn(|k| (0..DOF).fold(0.0, |s, i| s + self.j[i][k] * n[i]))
    }

    /// The primal step direction z = J₂ d₂ (columns q.. of J).
    #[inline]
    fn primal_direction(&self, d: &[f64; DOF]) -> [f64; DOF] {
        core::array::from_fn(|i| (self.q..DOF).fold(0.0, |s, k| s + self.j[i][k] * d[k]))
    }

    /// The dual step direction r = R⁻¹ d₁ (back substitution; R's diagonal is non-zero).
    #[inline]
    fn dual_direction(&self, d: &[f64; DOF]) -> [f64; DOF] {
        let mut r = [0.0; DOF];
        for i in (0..self.q).rev() {
            let mut s = d[i];
            for k in i + 1..self.q {
                s -= self.r[i][k] * r[k];
            }
            r[i] = s / self.r[i][i];
        }
        r
    }

    /// Makes row `p` (with Jᵀ c_p = `d` and multiplier `u`) active: rotates `d[q+1..]` to zero.
    /// `false` when c_p depends on the active normals (no rotation leaves `d[q]` ≠ 0).
    fn add(&mut self, p: usize, mut d: [f64; DOF], u: f64) -> bool {
        for k in (self.q + 1..DOF).rev() {
            let (a, b) = (d[k - 1], d[k]);
            let h = libm::hypot(a, b);
            if !(h > 0.0) || b == 0.0 {
                continue;
            }
            let (cs, sn) = (a / h, b / h);
            d[k - 1] = h;
            d[k] = 0.0;
            for row in self.j.iter_mut() {
                let (x, y) = (row[k - 1], row[k]);
                row[k - 1] = cs * x + sn * y;
                row[k] = cs * y - sn * x;
            }
        }
        if !(d[self.q].abs() > 0.0) {
            return false;
        }
        for i in 0..=self.q {
            self.r[i][self.q] = d[i];
        }
        self.rows[self.q] = p as u8;
        self.u[self.q] = u;
        self.q += 1;
        self.mask |= 1 << p;
        true
    }

    /// Drops the active row at position `l`, restoring R's triangle by Givens rotations on its
    /// rows (and J's columns).
    fn drop(&mut self, l: usize) {
        self.mask &= !(1 << self.rows[l]);
        for c in l..self.q - 1 {
            for i in 0..DOF {
                self.r[i][c] = self.r[i][c + 1];
            }
            self.rows[c] = self.rows[c + 1];
            self.u[c] = self.u[c + 1];
        }
        self.q -= 1;
        for i in 0..DOF {
            self.r[i][self.q] = 0.0;
        }
        for k in l..self.q {
            let (a, b) = (self.r[k][k], self.r[k + 1][k]);
            let h = libm::hypot(a, b);
            if !(h > 0.0) || b == 0.0 {
                continue;
            }
            let (cs, sn) = (a / h, b / h);
            for c in k..self.q {
                let (x, y) = (self.r[k][c], self.r[k + 1][c]);
                self.r[k][c] = cs * x + sn * y;
                self.r[k + 1][c] = cs * y - sn * x;
            }
            self.r[k + 1][k] = 0.0;
            for row in self.j.iter_mut() {
                let (x, y) = (row[k], row[k + 1]);
                row[k] = cs * x + sn * y;
                row[k + 1] = cs * y - sn * x;
            }
        }
    }
}

/// The tolerance of row `i` at `x`: a slack above −tolerance counts as holding (rounding in
/// c·x − d is of the order of ε (|d| + ‖x‖) for a unit normal c).
#[inline]
fn tolerance(rows: &Inequalities, i: usize, x: &[f64; DOF]) -> f64 {
    tolerance_at(rows, i, size(x))
}

/// [`tolerance`] with max |x_k| given.
#[inline]
fn tolerance_at(rows: &Inequalities, i: usize, size: f64) -> f64 {
    1e-11 * (1.0 + rows.bound[i].abs() + size)
}

/// Whether c·x ≥ d holds at an x to the solver's rounding tolerance (the row scaled to a unit
/// normal, as [`Inequalities`] stores it), given its slack c·x − d there and max |x_k|
/// (`size`): a row that fails this is one the solver would add.
pub(crate) fn holds_to_rounding_at(c: &[f64; DOF], d: f64, slack: f64, size: f64) -> bool {
    let norm = libm::sqrt(dot(c, c));
    if !(norm > 0.0) {
        return d <= 0.0 || !d.is_finite();
    }
    // the unit-normal test slack/‖c‖ < −1e-11 (1 + |d|/‖c‖ + max|x|), multiplied by ‖c‖
    !(slack < -1e-11 * (norm + d.abs() + norm * size))
}

/// max |x_k|.
#[inline]
pub(crate) fn size(x: &[f64; DOF]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The row to add next: the most violated row not in `skip`, the rows of `hint` first (the
/// previous solve's active set: any violated row may be added, so preferring them changes the
/// path, not the answer). `None` when every row holds to its [`tolerance`].
#[inline]
fn most_violated(
    rows: &Inequalities,
    x: &[f64; DOF],
    skip: u32,
    hint: u32,
) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64, bool)> = None;
    let size = size(x);
    for i in 0..rows.len {
        if skip & (1 << i) != 0 {
            continue;
        }
        let s = rows.slack(i, x);
        if !(s < -tolerance_at(rows, i, size)) {
            continue;
        }
        let hinted = hint & (1 << i) != 0;
        let better = match best {
            None => true,
            Some((_, bs, bh)) => (hinted && !bh) || (hinted == bh && s < bs),
        };
        if better {
            best = Some((i, s, hinted));
        }
    }
    best.map(|(i, s, _)| (i, s))
}

/// Solves min ½ (x − `target`)ᵀ W (x − `target`) subject to `rows`; `hint` (a bit set of row
/// indices, e.g. the previous tick's [`QpSolution::active`]) orders the additions.
///
/// Allocation-free; at most [`MAX_ROWS`] rows are read and at most 4 × [`MAX_ROWS`] steps taken.
pub fn solve_qp(
    weight: &Weight,
    target: &[f64; DOF],
    rows: &Inequalities,
    hint: u32,
) -> Result<QpSolution, QpError> {
    let mut x = *target;
    let mut set = ActiveSet {
        j: weight.inverse_factor,
        r: [[0.0; DOF]; DOF],
        rows: [0; DOF],
        u: [0.0; DOF],
        q: 0,
        mask: 0,
    };
    let mut steps = 0;
    // rows that depend on the active ones and hold to rounding (e.g. an equality written as
    // two inequalities): treated as holding
    let mut held = 0u32;
    while let Some((p, mut slack)) = most_violated(rows, &x, set.mask | held, hint) {
        let np = rows.normal[p];
        let mut u_plus = 0.0;
        loop {
            steps += 1;
            if steps > MAX_STEPS {
                return Err(QpError::IterationLimit);
            }
            let d = set.project(&np);
            let z = set.primal_direction(&d);
            let r = set.dual_direction(&d);
            // partial step: the largest that keeps every multiplier ≥ 0
            let mut t1 = f64::INFINITY;
            let mut l = usize::MAX;
            for k in 0..set.q {
                if r[k] > 0.0 && set.u[k] / r[k] < t1 {
                    t1 = set.u[k] / r[k];
                    l = k;
                }
            }
            // full step: the one that makes row p hold; none when c_p is (W-)dependent on the
            // active normals
            let zn = dot(&z, &np);
            let t2 = if zn > 1e-12 * dot(&d, &d) {
                -slack / zn
            } else {
                f64::INFINITY
            };
            if t1 == f64::INFINITY && t2 == f64::INFINITY {
                if slack > -1e3 * tolerance(rows, p, &x) {
                    held |= 1 << p;
                    break;
                }
                return Err(QpError::Infeasible {
                    row: p,
                    active: set.mask,
                });
            }
            let t = t1.min(t2);
            for k in 0..set.q {
                set.u[k] -= t * r[k];
            }
            u_plus += t;
            if t2 == f64::INFINITY {
                set.drop(l); // a step in the dual space only
                continue;
            }
            for i in 0..DOF {
                x[i] += t * z[i];
            }
            if t2 <= t1 {
                if !set.add(p, d, u_plus) {
                    return Err(QpError::Infeasible {
                        row: p,
                        active: set.mask,
                    });
                }
                break;
            }
            set.drop(l);
            slack = rows.slack(p, &x);
        }
    }
    Ok(QpSolution {
        x,
        active: set.mask,
        multipliers: set.u,
        rows: set.rows,
        active_len: set.q,
        steps,
    })
}

/// The minimiser of ½ (x − `target`)ᵀ W (x − `target`) subject to c_i·x = d_i for every row
/// given (`normals` and `bounds`, at most six rows, not necessarily unit length), and whether
/// its multipliers are all ≥ 0. W is given by a factor of its inverse (`factor`: a [`Weight`],
/// or any [`InverseFactor`]).
///
/// With the rows of the inequality problem's active set, this is its solution: the warm start
/// of a tick whose active set did not change. `None` when the rows are (nearly) dependent,
/// more than six, or `bounds` is shorter than `normals`. The caller checks the other rows at x.
pub fn solve_on_active_set<F: InverseFactor + ?Sized>(
    factor: &F,
    target: &[f64; DOF],
    normals: &[[f64; DOF]],
    bounds: &[f64],
) -> Option<([f64; DOF], bool)> {
    if bounds.len() < normals.len() {
        return None;
    }
    let rows = GivenRows {
        factor,
        target,
        normals,
        bounds,
    };
    solve_on_rows(factor, target, &rows)
}

/// The rows c_a·x = d_a of an equality solve ([`solve_on_rows`]), as the solve reads them.
pub(crate) trait EqualityRows {
    /// Number of rows.
    fn len(&self) -> usize;
    /// d_a − c_a·x_d, row `a`'s residual at the target x_d.
    fn residual(&self, a: usize) -> f64;
    /// J₀ᵀ c_a for the factor J₀ of the solve (a caller that knows it in closed form, a row of
    /// task accelerations c = Jᵀ e with J₀ᵀ c = D^(−1/2) e, gives it instead of the product).
    fn transposed(&self, a: usize) -> [f64; DOF];
}

/// The rows of [`solve_on_active_set`]: normals and bounds as given, J₀ᵀ c by the factor.
struct GivenRows<'r, F: ?Sized> {
    factor: &'r F,
    target: &'r [f64; DOF],
    normals: &'r [[f64; DOF]],
    bounds: &'r [f64],
}

impl<F: InverseFactor + ?Sized> EqualityRows for GivenRows<'_, F> {
    fn len(&self) -> usize {
        self.normals.len()
    }

    #[inline(always)]
    fn residual(&self, a: usize) -> f64 {
        self.bounds[a] - dot(&self.normals[a], self.target)
    }

    #[inline(always)]
    fn transposed(&self, a: usize) -> [f64; DOF] {
        self.factor.apply_transposed(&self.normals[a])
    }
}

/// [`solve_on_active_set`] on `rows` (at most six).
#[inline]
pub(crate) fn solve_on_rows<F: InverseFactor + ?Sized>(
    factor: &F,
    target: &[f64; DOF],
    rows: &impl EqualityRows,
) -> Option<([f64; DOF], bool)> {
    // one body per row count, its loops of fixed length (unrolled, no index checks); the
    // arithmetic is the same in every one
    match rows.len() {
        0 => Some((*target, true)),
        1 => on_rows::<F, 1>(factor, target, rows),
        2 => on_rows::<F, 2>(factor, target, rows),
        3 => on_rows::<F, 3>(factor, target, rows),
        4 => on_rows::<F, 4>(factor, target, rows),
        5 => on_rows::<F, 5>(factor, target, rows),
        6 => on_rows::<F, 6>(factor, target, rows),
        _ => None,
    }
}

/// [`solve_on_rows`] for exactly `Q` rows.
#[inline]
fn on_rows<F: InverseFactor + ?Sized, const Q: usize>(
    factor: &F,
    target: &[f64; DOF],
    rows: &impl EqualityRows,
) -> Option<([f64; DOF], bool)> {
    // g_a = J₀ᵀ c_a, so that C W⁻¹ Cᵀ = G Gᵀ; (G Gᵀ) λ = d − C x_d by Cholesky
    let mut g = [[0.0; DOF]; Q];
    for (a, g) in g.iter_mut().enumerate() {
        *g = rows.transposed(a);
    }
    let mut m = [[0.0; Q]; Q];
    for a in 0..Q {
        for b in 0..=a {
            m[a][b] = dot(&g[a], &g[b]);
        }
    }
    let mut rhs: [f64; Q] = core::array::from_fn(|a| rows.residual(a));
    if !cholesky_solve(&mut m, &mut rhs) {
        return None;
    }
    let lambda = rhs;
    // x = x_d + J₀ (Gᵀ λ)
    let mut v = [0.0; DOF];
    for a in 0..Q {
        for k in 0..DOF {
            v[k] += g[a][k] * lambda[a];
        }
    }
    let step = factor.apply(&v);
    let x = core::array::from_fn(|i| target[i] + step[i]);
    let scale = lambda.iter().fold(0.0f64, |s, l| s.max(l.abs()));
    let dual_feasible = lambda.iter().all(|l| *l >= -1e-12 * (1.0 + scale));
    Some((x, dual_feasible))
}

/// Solves the symmetric positive definite system `m` b' = `b` in place of `b` (lower triangle
/// of `m` read, overwritten by its Cholesky factor); `false` when a pivot is ≤ 1e-12 of the
/// largest diagonal entry. One reciprocal per pivot; the substitutions multiply.
#[inline]
fn cholesky_solve<const N: usize>(m: &mut [[f64; N]; N], b: &mut [f64; N]) -> bool {
    let floor = 1e-12 * (0..N).fold(0.0f64, |s, i| s.max(m[i][i]));
    let mut inverse = [0.0; N];
    for i in 0..N {
        for k in 0..i {
            let s = (0..k).fold(m[i][k], |s, p| s - m[i][p] * m[k][p]);
            m[i][k] = s * inverse[k];
        }
        let s = (0..i).fold(m[i][i], |s, p| s - m[i][p] * m[i][p]);
        if !(s > floor) {
            return false;
        }
        inverse[i] = 1.0 / libm::sqrt(s);
    }
    for i in 0..N {
        let s = (0..i).fold(b[i], |s, p| s - m[i][p] * b[p]);
        b[i] = s * inverse[i];
    }
    for i in (0..N).rev() {
        let s = (i + 1..N).fold(b[i], |s, p| s - m[p][i] * b[p]);
        b[i] = s * inverse[i];
    }
    true
}

/// The Cholesky factor L (lower, in place of the lower triangle of the leading n×n block of
/// `m`); `false` when a pivot is not above `floor` (not positive definite to that precision).
fn cholesky(m: &mut [[f64; DOF]; DOF], n: usize, floor: f64) -> bool {
    for i in 0..n {
        for k in 0..=i {
            let mut s = m[i][k];
            for p in 0..k {
                s -= m[i][p] * m[k][p];
            }
            if i == k {
                if !(s > floor) {
                    return false;
                }
                m[i][i] = libm::sqrt(s);
            } else {
                m[i][k] = s / m[k][k];
            }
        }
    }
    true
}
