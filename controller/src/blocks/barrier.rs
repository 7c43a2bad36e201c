//! The gains of the constraint block's second-order barriers (its joint-angle and swing-sole
//! rows): ḧ ≥ −k_v ḣ − k_p h on the distance h ≥ 0 to a limit, the issue's
//! q̈ ≥ −2λ q̇ − λ² (q − q_min) with its gains chosen for the controller's period.

/// The gains of a second-order barrier ḧ + k_v ḣ + k_p h ≥ 0 (h the distance to a limit: rad
/// for a joint angle, m for a sole point's height).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarrierGains {
    /// k_v, 1/s.
    pub rate: f64,
    /// k_p, 1/s².
    pub stiffness: f64,
}

impl BarrierGains {
    /// The barrier of rate λ (1/s) for answers held `hold` seconds: [`Self::sampled`] if
    /// `hold` > 0, else [`Self::continuous`].
    pub fn new(lambda: f64, hold: f64) -> BarrierGains {
        if hold > 0.0 {
            BarrierGains::sampled(lambda, hold)
        } else {
            BarrierGains::continuous(lambda)
        }
    }

    /// k_v = 2λ, k_p = λ²: on its boundary h decays with the double pole −λ.
    pub fn continuous(lambda: f64) -> BarrierGains {
        BarrierGains {
            rate: 2.0 * lambda,
            stiffness: lambda * lambda,
        }
    }

    /// The gains for an acceleration held over T = `hold` s between ticks (h_{n+1} = h_n +
    /// T ḣ_n + T²/2 ḧ_n, ḣ_{n+1} = ḣ_n + T ḧ_n) with which the sampled closed loop on the
    /// boundary has the continuous barrier's double pole −λ sampled, p = e^(−λT): its matrix
    /// has trace 2 − k_p T²/2 − k_v T = 2p and determinant 1 − k_v T + k_p T²/2 = p², so
    /// k_p = (1 − p)²/T² and k_v = (1 − p)(3 + p)/(2T). They tend to λ² and 2λ as λT → 0
    /// (k_p = λ²(1 − λT + …), k_v = 2λ(1 − 3λT/4 + …)) and to the dead-beat 1/T², 3/(2T) as
    /// λT → ∞; the continuous gains held over T leave the unit circle at λT = 1 (Jury:
    /// 1 + trace + det = 4 − 4λT).
    pub fn sampled(lambda: f64, hold: f64) -> BarrierGains {
        let one_minus_p = -libm::expm1(-lambda * hold); // 1 − p without cancellation
        let p = 1.0 - one_minus_p;
        BarrierGains {
            rate: one_minus_p * (3.0 + p) / (2.0 * hold),
            stiffness: one_minus_p * one_minus_p / (hold * hold),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// h and ḣ after `n` ticks of T on the barrier's boundary (the acceleration of each tick
    /// held over it).
    fn sampled_walk(g: BarrierGains, hold: f64, mut h: f64, mut v: f64, n: usize) -> (f64, f64) {
        for _ in 0..n {
            let a = -g.rate * v - g.stiffness * h;
            (h, v) = (h + hold * v + 0.5 * hold * hold * a, v + hold * a);
        }
        (h, v)
    }

    /// The sampled loop's double pole p: h_n = (c0 + c1 n) pⁿ, so from h0 = 1, ḣ0 = 0 the
    /// sequence obeys h_{n+2} − 2p h_{n+1} + p² h_n = 0 (its characteristic polynomial).
    #[test]
    fn sampled_gains_put_the_held_loop_on_the_sampled_double_pole() {
        for (lambda, hold) in [(200.0, 1e-3), (50.0, 0.01), (200.0, 0.01), (1000.0, 0.01)] {
            let g = BarrierGains::sampled(lambda, hold);
            let p = f64::exp(-lambda * hold);
            let h: [f64; 4] = core::array::from_fn(|n| sampled_walk(g, hold, 1.0, 0.0, n).0);
            for n in 0..2 {
                let residual = h[n + 2] - 2.0 * p * h[n + 1] + p * p * h[n];
                assert!(residual.abs() < 1e-12, "λ {lambda} T {hold}: {residual:e}");
            }
        }
    }

    /// k_p = λ²(1 − λT + …) and k_v = 2λ(1 − 3λT/4 + …): the sampled gains differ from the
    /// continuous ones by those first-order terms, and are the continuous ones at T = 0.
    #[test]
    fn sampled_gains_tend_to_the_continuous_ones() {
        let c = BarrierGains::continuous(200.0);
        for hold in [1e-4, 1e-5, 1e-6] {
            let s = BarrierGains::sampled(200.0, hold);
            let x = 200.0 * hold;
            assert!(
                (1.0 - s.stiffness / c.stiffness - x).abs() < x * x,
                "{s:?} {hold}"
            );
            assert!(
                (1.0 - s.rate / c.rate - 0.75 * x).abs() < x * x,
                "{s:?} {hold}"
            );
        }
        assert_eq!(BarrierGains::new(200.0, 0.0), c);
    }

    /// From rest 1 cm inside a limit, held over 10 ms at λ = 200 /s: the continuous gains
    /// cross it (and diverge), the sampled ones settle without crossing.
    #[test]
    fn held_continuous_barrier_overshoots_and_the_sampled_one_does_not() {
        let (lambda, hold) = (200.0, 0.01);
        let lowest = |g: BarrierGains| {
            (0..200)
                .map(|n| sampled_walk(g, hold, 0.01, 0.0, n).0)
                .fold(f64::INFINITY, f64::min)
        };
        assert!(lowest(BarrierGains::continuous(lambda)) < -1.0);
        let sampled = lowest(BarrierGains::sampled(lambda, hold));
        assert!(sampled >= 0.0, "{sampled}");
    }
}
