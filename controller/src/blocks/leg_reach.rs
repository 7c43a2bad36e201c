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

#[cfg(test)]
mod tests {
    use super::*;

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
