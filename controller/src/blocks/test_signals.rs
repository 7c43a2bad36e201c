//! Signals for the filters' tests: white noise and a swinging leg's smooth motion.

use crate::model::DOF;

/// A splitmix64 standard normal (Box–Muller), seeded.
pub(crate) struct Normal(pub(crate) u64);

impl Normal {
    /// The next draw.
    pub(crate) fn next(&mut self) -> f64 {
        let mut u = || {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let (u1, u2) = (u(), u());
        libm::sqrt(-2.0 * libm::log(1.0 - u1)) * libm::cos(core::f64::consts::TAU * u2)
    }
}

/// A swinging leg's signal x_i = a sin(2π f t + i), f = 1.5 Hz, and its derivative, at `t` (s).
pub(crate) fn swing(t: f64, a: f64) -> ([f64; DOF], [f64; DOF]) {
    let f = 1.5;
    let phase = |i: usize| core::f64::consts::TAU * f * t + i as f64;
    (
        core::array::from_fn(|i| a * libm::sin(phase(i))),
        core::array::from_fn(|i| a * core::f64::consts::TAU * f * libm::cos(phase(i))),
    )
}
