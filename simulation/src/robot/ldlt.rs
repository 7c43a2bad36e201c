//! LDLᵀ factorisation of a mass matrix (6×6 of the fixed-stance biped, 9×9 of the floating
//! base), for the forward dynamics M ω̇ = f + T.
//!
//! M = L D Lᵀ with L unit lower-triangular and D diagonal: the square-root-free form of
//! Cholesky, as stable for a symmetric positive definite matrix, with one division per column
//! and no square root. The factor is kept apart from the
//! solve so that stages of the integrator at the same q share it (see
//! [`crate::rkn_step`]). Fixed size, fully unrolled by the compiler, no allocation.

use controller::DOF;

/// The factors of M = L D Lᵀ of a symmetric positive definite N×N matrix (N = 6 unless
/// given).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ldlt<const N: usize = DOF> {
    /// L below the diagonal (row, column); the unit diagonal and the upper part are not used.
    l: [[f64; N]; N],
    /// 1 / D_jj.
    inv_d: [f64; N],
}

impl<const N: usize> Ldlt<N> {
    /// Factorises the symmetric `m` (only its lower triangle is read); `None` unless every
    /// pivot D_jj is positive, i.e. unless `m` is positive definite (NaN entries give `None`).
    /// Always inlined into its callers, the integrator's stages and the tick (benches/README.md).
    #[inline(always)]
    pub fn new(m: &[[f64; N]; N]) -> Option<Ldlt<N>> {
        // right-looking: a[i][k] holds the Schur complement of the columns done so far
        let mut a = *m;
        let mut inv_d = [0.0; N];
        for j in 0..N {
            let d = a[j][j];
            if !(d > 0.0) {
                return None;
            }
            let inv = 1.0 / d;
            inv_d[j] = inv;
            for i in j + 1..N {
                let s = a[i][j]; // = L_ij D_jj
                for k in j + 1..i {
                    a[i][k] -= s * a[k][j]; // a[k][j] is L_kj already (k < i)
                }
                // s² / D_jj as (s s) · (1 / D_jj): s² is formed while the division runs, so the
                // next pivot waits for one product and one difference after it (the pivots'
                // chain is the factorisation's latency; benches/README.md)
                a[i][i] -= (s * s) * inv;
                a[i][j] = s * inv;
            }
        }
        Some(Ldlt { l: a, inv_d })
    }

    /// Solves M x = b; `None` if x is not finite (M nearly singular in floating point).
    #[inline]
    pub fn solve(&self, b: &[f64; N]) -> Option<[f64; N]> {
        let x = self.solve_unchecked(b);
        controller::all_finite(&x).then_some(x)
    }

    /// [`Self::solve`] without the finiteness check: a non-finite b or a numerically singular M
    /// gives NaN or ∞ entries, for a caller that checks the end of a longer computation (the
    /// integrator checks the state it returns).
    #[inline]
    pub fn solve_unchecked(&self, b: &[f64; N]) -> [f64; N] {
        let l = &self.l;
        // L z = b, then y = D⁻¹ z, then Lᵀ x = y
        let mut x = *b;
        for i in 1..N {
            let mut s = x[i];
            for k in 0..i {
                s -= l[i][k] * x[k];
            }
            x[i] = s;
        }
        for i in 0..N {
            x[i] *= self.inv_d[i];
        }
        for i in (0..N.saturating_sub(1)).rev() {
            let mut s = x[i];
            for k in i + 1..N {
                s -= l[k][i] * x[k];
            }
            x[i] = s;
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A = Bᵀ B + I for a fixed B: symmetric positive definite, not diagonally dominant.
    fn spd() -> [[f64; DOF]; DOF] {
        let b: [[f64; DOF]; DOF] =
            core::array::from_fn(|i| core::array::from_fn(|j| ((i * 7 + j * 3) % 5) as f64 - 2.0));
        core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                (0..DOF).map(|k| b[k][i] * b[k][j]).sum::<f64>() + if i == j { 1.0 } else { 0.0 }
            })
        })
    }

    #[test]
    fn solves_a_symmetric_positive_definite_system() {
        let a = spd();
        let x: [f64; DOF] = [1.0, -2.0, 0.5, 3.0, -1.5, 0.25];
        let b: [f64; DOF] = core::array::from_fn(|i| (0..DOF).map(|j| a[i][j] * x[j]).sum());
        let got = Ldlt::new(&a).unwrap().solve(&b).unwrap();
        for i in 0..DOF {
            assert!((got[i] - x[i]).abs() < 1e-12, "{got:?} vs {x:?}");
        }
    }

    #[test]
    fn reads_only_the_lower_triangle() {
        let a = spd();
        let mut lower = a;
        for (i, row) in lower.iter_mut().enumerate() {
            for v in row.iter_mut().skip(i + 1) {
                *v = f64::NAN;
            }
        }
        let b = [1.0; DOF];
        assert_eq!(
            Ldlt::new(&a).unwrap().solve(&b),
            Ldlt::new(&lower).unwrap().solve(&b)
        );
    }

    #[test]
    fn refuses_indefinite_and_nan_matrices() {
        let mut a = spd();
        a[3][3] = -1.0;
        assert!(Ldlt::new(&a).is_none());
        let mut a = spd();
        a[4][2] = f64::NAN;
        assert!(Ldlt::new(&a).is_none());
        // singular (rank 5): the last pivot is 0 in exact arithmetic
        let mut a = [[0.0; DOF]; DOF];
        for (i, row) in a.iter_mut().enumerate().take(DOF - 1) {
            row[i] = 1.0;
        }
        assert!(Ldlt::new(&a).is_none());
    }
}
