//! The push-off hand-over — an addition to the inverse dynamics at a leg exchange, not in the
//! paper (whose exchange is instantaneous: the trailing foot leaves the floor at the landing).
//!
//! On a floor where the landing foot takes the load over some milliseconds (a compliant floor,
//! a real one), the trailing foot still carries most of the weight when the legs are
//! exchanged, and the stance ankle's torque that carried it — the push-off, T₁ of the step's
//! last tick — becomes the swing ankle's T₆ (the chain reversed: T₆ = −T₁). The single-support
//! model of the new step gives that ankle the torque a free foot needs, about 0 N m: the
//! loaded trailing foot loses its push-off in one tick, its shank falls forward about the
//! ankle and the leg is yanked off the floor. The hand-over keeps the push-off in proportion to
//! the load the trailing foot still carries, measured by the soles' force sensors:
//!
//! T₆ = a · T_push + (1 − a) · T₆,model, a = F_trailing / (F_stance + F_trailing) ∈ [0, 1],
//!
//! from the exchange until a falls to [`HANDOVER_END`] (the trailing foot has lifted) or for
//! at most [`HANDOVER_TICKS`] ticks, then the model's torque alone for the rest of the step.
//! Only the swing ankle is blended: its foot is the one on the floor; the knee's and hip's
//! torques of the trailing leg are the new step's (blending them too was measured worse on the
//! contact plant's map, README).

/// The trailing foot's load share below which the hand-over ends: the foot has lifted.
pub const HANDOVER_END: f64 = 0.01;

/// The longest hand-over, in controller ticks (50 ms at 1 kHz). On the contact plant the
/// trailing foot unloads within 30 ms of the exchange (measured on its maps: any bound from 30
/// to 1000 ticks at 1 kHz gave the same runs); the bound keeps a foot that never unloads from
/// pushing for a whole step. In ticks, not seconds: the controller is not told its rate.
pub const HANDOVER_TICKS: u32 = 50;

/// The swing ankle's torque T₆ (N m) during the hand-over: `command` (the model's T₆) blended
/// with the push-off `push` (= −T₁ of the last tick before the exchange) by the trailing foot's
/// share of the measured normal forces `[stance, trailing]` (N); `None` when the share is not
/// above [`HANDOVER_END`] (both loads 0 included) or an input is not finite, which ends the
/// hand-over. A negative load counts as 0.
#[inline]
pub fn push_off_torque(push: f64, command: f64, [stance, trailing]: [f64; 2]) -> Option<f64> {
    // f64::max would read a NaN load as 0
    if !(stance.is_finite() && trailing.is_finite() && push.is_finite()) {
        return None;
    }
    let (stance, trailing) = (stance.max(0.0), trailing.max(0.0));
    let share = trailing / (stance + trailing);
    (share > HANDOVER_END).then_some(share * push + (1.0 - share) * command)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blend's end points and middle: a fully loaded trailing foot keeps the push-off, an
    /// unloaded one ends the hand-over, half the load gives the mean.
    #[test]
    fn the_push_off_is_kept_in_proportion_to_the_trailing_load() {
        assert_eq!(push_off_torque(-100.0, 2.0, [0.0, 700.0]), Some(-100.0));
        assert_eq!(push_off_torque(-100.0, 2.0, [350.0, 350.0]), Some(-49.0));
        let quarter = push_off_torque(-100.0, 2.0, [525.0, 175.0]).unwrap();
        assert!((quarter - (0.25 * -100.0 + 0.75 * 2.0)).abs() < 1e-12);
        assert_eq!(push_off_torque(-100.0, 2.0, [700.0, 0.0]), None);
        assert_eq!(push_off_torque(-100.0, 2.0, [700.0, 0.5]), None);
    }

    /// Neither input nor the loads can make it panic or return a non-finite torque.
    #[test]
    fn degenerate_loads_end_the_hand_over() {
        assert_eq!(push_off_torque(-100.0, 2.0, [0.0, 0.0]), None);
        assert_eq!(push_off_torque(-100.0, 2.0, [f64::NAN, 300.0]), None);
        assert_eq!(push_off_torque(-100.0, 2.0, [300.0, f64::INFINITY]), None);
        assert_eq!(push_off_torque(f64::NAN, 2.0, [300.0, 300.0]), None);
        // a negative (noisy) stance load counts as 0: the trailing foot carries all
        assert_eq!(push_off_torque(-100.0, 2.0, [-5.0, 300.0]), Some(-100.0));
        assert_eq!(push_off_torque(-100.0, 2.0, [300.0, -5.0]), None);
    }
}
