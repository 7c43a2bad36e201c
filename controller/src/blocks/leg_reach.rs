//! The leg reach — an addition to sec. 5's pelvis height.
//!
//! Sec. 5 ends every step with the pelvis at x = s/2 over the stance ankle O, at the commanded
//! height h, and the landing ankle at x = s on the floor: at the leg exchange both legs span
//! d = √((s/2)² + h²). With long steps that is nearly the whole leg — 0.985 of it for 0.8 m steps
//! at h = 0.9 m with 1 m legs — and the swing ankle, which on eq. (5)'s path runs ahead of the
//! hip before it lands, reaches the leg's full length before touch-down: the knee's barrier then
//! holds a straight swing leg and the constraint block pays for it with the ZMP (README,
//! "Robustness").
//!
//! The rule: the pelvis end height is at most the one at which both legs span the fraction ρ of
//! their length L (shank and thigh) at the exchange, h ≤ √((ρ L)² − (s/2)²), so that the knees
//! stay bent. Steps short enough for the commanded height are left alone.
//!
//! The lower the pelvis, the more the stance ankle bends: at the exchange the stance leg trails
//! the hip by s/2 with its foot flat, and its shank leans forward by the ankle's dorsiflexion.
//! The end height is therefore at least [`ankle_reach_height`], where that lean is the ankle's
//! largest dorsiflexion: an end pose inside the knee's range must not leave the ankle's.

/// The pelvis end height (m above the stance ankle) for a step of `step` m commanded at
/// `height` m: at most `height`, and at most the height at which both legs of length `leg` (m)
/// span `reach` × `leg` at the leg exchange. `height` when no height would (a step longer than
/// the reach allows: the scenario check refuses such steps).
pub fn leg_reach_height(height: f64, step: f64, leg: f64, reach: f64) -> f64 {
    let span = reach * leg;
    let half = 0.5 * step;
    let square = span * span - half * half;
    if square > 0.0 {
        height.min(libm::sqrt(square))
    } else {
        height
    }
}

/// The lowest pelvis height (m above the stance ankle) at which the stance leg of a step of
/// `step` m, trailing the hip by `step`/2 at the leg exchange with its foot flat and its knee
/// bent forward, has its ankle's dorsiflexion (the shank's forward lean from the vertical) at
/// most `dorsiflexion` rad. Shank and thigh lengths `shank`, `thigh` (m). Above it the lean is
/// smaller (the leg straightens and stands up). The knee on the shank leaning by exactly
/// `dorsiflexion`, the hip a thigh's length above it: h = b cos θ + √(a² − (s/2 − b sin θ)²);
/// none when the hip at s/2 is out of the thigh's reach from that knee.
pub fn ankle_reach_height(step: f64, shank: f64, thigh: f64, dorsiflexion: f64) -> Option<f64> {
    let (sin, cos) = (libm::sin(dorsiflexion), libm::cos(dorsiflexion));
    let ahead = 0.5 * step - shank * sin;
    let square = thigh * thigh - ahead * ahead;
    (square >= 0.0).then(|| shank * cos + libm::sqrt(square))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At the height the bound gives, the knee found from the two legs' lengths (the triangle
    /// ankle–knee–hip, knee in front) puts the shank at the given lean; 1 mm higher the lean is
    /// smaller, 1 mm lower larger.
    #[test]
    fn the_stance_shank_leans_by_the_dorsiflexion_at_the_bound() {
        let lean = |step: f64, h: f64, b: f64, a: f64| {
            // hip at (s/2, h) from the ankle; the shank's angle to the ankle–hip line by the
            // law of cosines, added to the line's lean
            let d = (0.25 * step * step + h * h).sqrt();
            (0.5 * step / h).atan() + ((b * b + d * d - a * a) / (2.0 * b * d)).acos()
        };
        for (step, b, a, theta) in [
            (0.8, 0.5, 0.5, 0.7),
            (0.6, 0.45, 0.5, 0.5),
            (0.7, 0.5, 0.45, 0.6),
        ] {
            let h = ankle_reach_height(step, b, a, theta).unwrap();
            assert!((lean(step, h, b, a) - theta).abs() < 1e-9, "step {step}");
            assert!(lean(step, h + 1e-3, b, a) < theta);
            assert!(lean(step, h - 1e-3, b, a) > theta);
        }
        assert_eq!(ankle_reach_height(2.0, 0.5, 0.5, 0.7), None);
    }

    /// The end pose the rule gives puts the hip at ρ L from both ankles (O and the landing
    /// ankle at x = s), measured with the hip's own coordinates; a height already below it is
    /// kept.
    #[test]
    fn both_legs_span_the_reach_at_the_exchange() {
        for (step, reach) in [(0.8, 0.96), (0.7, 0.9), (0.6, 0.8)] {
            let h = leg_reach_height(0.95, step, 1.0, reach);
            let hip = [0.5 * step, h];
            for ankle in [[0.0, 0.0], [step, 0.0]] {
                let d = ((hip[0] - ankle[0]).powi(2) + (hip[1] - ankle[1]).powi(2)).sqrt();
                assert!((d - reach).abs() < 1e-12, "step {step}: {d}");
            }
        }
        assert_eq!(leg_reach_height(0.9, 0.4, 1.0, 0.96), 0.9);
        assert_eq!(leg_reach_height(0.9, 2.5, 1.0, 0.96), 0.9);
    }
}
