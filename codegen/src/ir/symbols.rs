//! The symbols of the derivation and the one differential operator it needs.
//!
//! Every expression of the derivation is a polynomial in
//! - `s_k = sin θ_k`, `c_k = cos θ_k`: sine and cosine of the *absolute* angle θ_k of body k,
//! - `a_k = θ_k`: the absolute angle itself (it appears only in the angular task coordinates),
//! - `r_k = θ̇_k`: the absolute angular rate of body k,
//!
//! for k = 1..6 (stance shank, stance thigh, trunk, swing thigh, swing shank, swing foot).
//! The joint angles q and rates ω of paper eq. (1) are relative: θ_k = q_1 + … + q_k and
//! θ̇_k = ω_1 + … + ω_k, so ∂θ_k/∂q_j = 1 for j ≤ k and 0 otherwise. Keeping the absolute
//! sines and cosines as symbols keeps every expression polynomial (six sin/cos pairs per control
//! tick, computed once by the caller) and lets differentiation be exact and cheap:
//! d/dθ_k acts on s_k, c_k, a_k by the chain rule, through Symbolica's symbolic derivative.

use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::symbol;

/// Number of generalized coordinates (joint angles) q1..q6.
pub const DOF: usize = 6;

/// The parameter symbols of the derivation.
#[derive(Clone)]
pub struct Symbols {
    /// sin θ_k.
    pub s: [Symbol; DOF],
    /// cos θ_k.
    pub c: [Symbol; DOF],
    /// θ_k.
    pub a: [Symbol; DOF],
    /// θ̇_k.
    pub r: [Symbol; DOF],
    /// sin θ0, cos θ0 and θ̇0 of the stance foot (floating base).
    pub foot: [Symbol; 3],
}

impl Symbols {
    /// Creates (or looks up) the symbols `biped_s1`..`biped_r6`.
    pub fn new() -> Symbols {
        let make = |prefix: &str| -> [Symbol; DOF] {
            std::array::from_fn(|k| symbol!(&format!("biped_{prefix}{}", k + 1)))
        };
        Symbols {
            s: make("s"),
            c: make("c"),
            a: make("a"),
            r: make("r"),
            foot: [
                symbol!("biped_s0"),
                symbol!("biped_c0"),
                symbol!("biped_r0"),
            ],
        }
    }

    /// The evaluator's parameter list, in the order the emitter binds them:
    /// s1..s6, c1..c6, a1..a6, r1..r6, then s0, c0, r0.
    pub fn parameters(&self) -> Vec<Atom> {
        self.s
            .iter()
            .chain(&self.c)
            .chain(&self.a)
            .chain(&self.r)
            .chain(&self.foot)
            .map(|&x| Atom::var(x))
            .collect()
    }

    /// sin θ0, cos θ0 of the stance foot.
    pub fn foot_sin_cos(&self) -> (Atom, Atom) {
        (Atom::var(self.foot[0]), Atom::var(self.foot[1]))
    }

    /// ∂e/∂θ0 (the stance foot's angle), by the chain rule on s0 and c0.
    pub fn d_foot_angle(&self, e: &Atom) -> Atom {
        let (s0, c0) = self.foot_sin_cos();
        let ds = e.derivative(self.foot[0]);
        let dc = e.derivative(self.foot[1]);
        (&ds * &c0 - &dc * &s0).expand()
    }

    /// de/dt with θ̇0 = r0 and θ̇_k = r_k: Σ_k ∂e/∂θ_k · θ̇_k over the seven body angles.
    pub fn d_time_floating(&self, e: &Atom) -> Atom {
        let r0 = Atom::var(self.foot[2]);
        (self.d_time(e) + self.d_foot_angle(e) * r0).expand()
    }

    /// sin θ_k as an expression (k is 0-based).
    pub fn sin(&self, k: usize) -> Atom {
        Atom::var(self.s[k])
    }

    /// cos θ_k as an expression (k is 0-based).
    pub fn cos(&self, k: usize) -> Atom {
        Atom::var(self.c[k])
    }

    /// θ_k as an expression (k is 0-based).
    pub fn angle(&self, k: usize) -> Atom {
        Atom::var(self.a[k])
    }

    /// θ̇_k as an expression (k is 0-based).
    pub fn rate(&self, k: usize) -> Atom {
        Atom::var(self.r[k])
    }

    /// ∂e/∂θ_k, by the chain rule on s_k, c_k and a_k (k is 0-based).
    pub fn d_angle(&self, e: &Atom, k: usize) -> Atom {
        let ds = e.derivative(self.s[k]);
        let dc = e.derivative(self.c[k]);
        let da = e.derivative(self.a[k]);
        (&ds * &self.cos(k) - &dc * &self.sin(k) + da).expand()
    }

    /// ∂e/∂q_j = Σ_{k ≥ j} ∂e/∂θ_k (j is 0-based).
    pub fn d_joint(&self, e: &Atom, j: usize) -> Atom {
        let mut sum = Atom::num(0);
        for k in j..DOF {
            sum += self.d_angle(e, k);
        }
        sum.expand()
    }

    /// de/dt with every θ̇_k given by the symbol r_k and no other time dependence:
    /// Σ_k ∂e/∂θ_k · θ̇_k.
    pub fn d_time(&self, e: &Atom) -> Atom {
        let mut sum = Atom::num(0);
        for k in 0..DOF {
            sum += self.d_angle(e, k) * self.rate(k);
        }
        sum.expand()
    }
}

impl Default for Symbols {
    fn default() -> Self {
        Symbols::new()
    }
}

/// An exact rational atom for a model parameter: the shortest decimal that round-trips to `x`.
///
/// `x` must be finite (the model is validated before derivation).
pub fn number(x: f64) -> Atom {
    use symbolica::domains::integer::Integer;
    debug_assert!(x.is_finite());
    // `{:e}` prints the shortest round-trip mantissa: "9.81e0", "5e-2", "-1.0833333333333333e-3".
    let text = format!("{x:e}");
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let negative = mantissa.starts_with('-');
    let mantissa = mantissa.trim_start_matches('-');
    let (int_part, frac_part) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits = format!("{int_part}{frac_part}");
    let scale = exponent - frac_part.len() as i32;
    let mut numerator = Integer::from(digits.parse::<i64>().unwrap_or(0));
    if negative {
        numerator = -numerator;
    }
    let ten = Integer::from(10);
    let power = |n: u32| -> Integer {
        let mut p = Integer::from(1);
        for _ in 0..n {
            p = &p * &ten;
        }
        p
    };
    if scale >= 0 {
        Atom::num(&numerator * &power(scale as u32))
    } else {
        Atom::num((numerator, power((-scale) as u32)))
    }
}
