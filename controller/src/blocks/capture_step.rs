//! The capture step — an addition to sec. 5 for stopping and standing.
//!
//! The paper stops a biped by one step of size 0 and then holds it over its stance foot: the
//! ZMP must bring the centre of mass (CM) to rest inside the footprint. That works only while
//! the CM's capture point ξ = x_cm + ẋ_cm / ω₀ (ω₀ = √(g / y_cm), the linear inverted
//! pendulum's rate; Pratt et al. 2006) lies inside the footprint: with the ZMP held at p the
//! pendulum's ξ moves as ξ̇ = ω₀ (ξ − p), so once ξ is beyond the toe (or heel) no ZMP the
//! foot can make stops the CM, and the biped topples slowly over that edge.
//!
//! The rule: when a step of size 0 (a stop, or standing) has ξ outside the safe interval of the
//! footprint (the ZMP check's, margins taken off), the biped steps instead. With the ZMP held
//! at the nearest safe point p (the toe when ξ is ahead of it, the heel when behind) over the
//! step's time left T, the pendulum's ξ reaches ξ_T = p + (ξ − p) e^(ω₀T); the swing foot is
//! aimed so that ξ_T lies at the middle of the new footprint's safe interval, from which the
//! next stop can bring the CM to rest. The pelvis keeps the stop's targets (over the stance
//! ankle, at rest): eq. (5) then asks for more braking than the foot can give, and the ZMP
//! block holds the ZMP at p. The aim follows the measured state every tick of the step (a push
//! that goes on after the step began lengthens it). The next step is the stop again, checked
//! again. A step longer than [`CaptureStep::max_step`] is cut to it (one step may not capture;
//! the next tries again).
//!
//! While walking ([`CaptureStep::while_walking`]) the reference is the gait itself: in a
//! steady walk each step repeats the last, and ξ at the same fraction of the step is where it
//! was then ([`GaitMemory`]; a walk carries ξ ahead of the foot — that is how the next step
//! begins — by an amount the pendulum does not predict, the swing leg's and trunk's angular
//! momentum being left out). A deviation e grows like the pendulum's, e·e^(ω₀T) by
//! touch-down; what the ZMP cannot take back moves the foot ([`CaptureStep::walking`]): a
//! push forwards lengthens the step, one backwards shortens it. A step from rest has no like
//! step before it: its reference is the paper's targets, with the tolerance the pendulum's
//! error needs ([`CaptureStep::toward_plan`]); other steps after a change of the task
//! parameters keep the paper's rules; the step after a capture step is planned by them again.
//!
use crate::blocks::geometric_parameters::GaitTargets;

/// Settings of the capture step ([`crate::ControllerConfig::capture`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureStep {
    /// Duration of a capture step from standing, s (> 0); one that replaces the rest of a
    /// stop lasts the stop's time left, at least half of this and at most this (the stop of a
    /// 3.5 s step that takes 2.7 s to land aims its foot where ξ would be after e^(ω₀ 2.7) ≈
    /// 7000 times its distance beyond the toe, and the CM runs away first).
    pub duration: f64,
    /// Largest capture step, forwards or backwards, m (> 0).
    pub max_step: f64,
    /// Swing-ankle apex height of a capture step at mid-step, m (≥ 0; a stop's own is
    /// usually 0, which would drag the foot along the floor).
    pub swing_height: f64,
    /// Whether walking steps become capture steps too: when their capture point has left the
    /// last like step's (or, from rest, the paper's targets') by more than the ZMP takes back.
    pub while_walking: bool,
    /// Whether a walking step lands sooner when its capture point runs ahead of the plan's
    /// faster than the ZMP can hold it ([`CaptureStep::early_landing`]; needs
    /// `while_walking`).
    pub early_landing: bool,
    /// Whether a walking step whose end speed the pendulum cannot reach from the measured
    /// state is lengthened until it can ([`CaptureStep::reachable`]; needs `while_walking`).
    pub reach: bool,
    /// The share of the safe footprint kept behind the ZMP the reach rule assumes (∈ [0, 1):
    /// 0 holds the ZMP at the safe heel for the whole step, leaving no authority for anything
    /// else).
    pub reach_reserve: f64,
    /// Whether a stop after a capture step brings the biped to rest where its capture point
    /// is ([`CaptureStep::rest_pelvis`]) instead of over the stance ankle.
    pub rest_aim: bool,
    /// The least time to go of that stop, in the pendulum's time constants 1/ω₀ (≥ 0; the
    /// paper's stop lasts the last step's duration, 0.3 s after a quick capture step).
    pub rest_time: f64,
}

impl Default for CaptureStep {
    /// 0.5 s, 0.8 m, 0.02 m, while walking too, landing early, steps lengthened to the
    /// pendulum's reach with 15 % of the footprint in reserve, the stop after a capture step
    /// at the capture point, in at least two time constants: a quick step (during it ξ's distance beyond
    /// the footprint grows e^(ω₀ · 0.5) ≈ 5× at the CM height 0.9 m) as long as the paper's
    /// longest, with the swing clearance of the paper experiment's walking phases.
    fn default() -> Self {
        CaptureStep {
            duration: 0.5,
            max_step: 0.8,
            swing_height: 0.02,
            while_walking: true,
            early_landing: true,
            reach: true,
            reach_reserve: 0.15,
            rest_aim: true,
            rest_time: 2.0,
        }
    }
}

/// The measured state the rule decides on, relative to the stance ankle O.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureState {
    /// CM (x, y), m.
    pub cm: [f64; 2],
    /// CM velocity (ẋ, ẏ), m/s.
    pub cm_velocity: [f64; 2],
    /// Pelvis (hip) x, m.
    pub pelvis: f64,
    /// Gravity, m/s².
    pub gravity: f64,
}

impl CaptureState {
    /// ω₀ = √(g / y_cm), 1/s (`None` with the CM at or below the floor).
    pub fn omega(&self) -> Option<f64> {
        (self.cm[1] > 0.0 && self.gravity > 0.0).then(|| libm::sqrt(self.gravity / self.cm[1]))
    }

    /// The capture point ξ = x + ẋ/ω₀, m.
    pub fn capture_point(&self) -> Option<f64> {
        Some(self.cm[0] + self.cm_velocity[0] / self.omega()?)
    }
}

/// A walking step's touch-down brought forward ([`CaptureStep::early_landing`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarlyLanding {
    /// The time to touch-down, s.
    pub left: f64,
    /// The pelvis end x (m, relative to the stance ankle) and ẋ (m/s) at that touch-down: the
    /// pendulum's CM there, less the CM's present offset from the pelvis.
    pub pelvis: [f64; 2],
}

impl CaptureStep {
    /// The targets of a capture step of `duration` s (the time left) in place of `plan` (a
    /// stop's, or the stop's capture step under way) for `state`, the ZMP held at the point
    /// of `safe` = [x_lo, x_hi] (m, relative to O; the footprint the ZMP may use) nearest the
    /// capture point; `None` when the state has no finite capture point.
    pub fn targets(
        &self,
        plan: &GaitTargets,
        state: &CaptureState,
        safe: [f64; 2],
        duration: f64,
    ) -> Option<GaitTargets> {
        let (omega, xi) = (state.omega()?, state.capture_point()?);
        // the ZMP held where it brakes most: the safe point nearest ξ
        let xi_t = predicted(xi, xi.clamp(safe[0], safe[1]), omega, duration);
        let middle = 0.5 * (safe[0] + safe[1]);
        let longest = self.max_step.max(plan.position[3]);
        let step = (xi_t - middle).clamp(-self.max_step, longest);
        if !step.is_finite() {
            return None;
        }
        let mut out = *plan;
        out.position[3] = step;
        out.duration = duration;
        out.swing_height = self.swing_height.max(plan.swing_height);
        Some(out)
    }

    /// The step (m from O) of a walking capture step, or `None` while the step holds: `step`
    /// is the planned step, `deviation` the measured capture point less the last step's at
    /// the same fraction of the step (m; [`GaitMemory::deviation`]), `left` s the time to
    /// touch-down. Over the time left the pendulum's deviation grows to e·g (g = e^(ω₀·left)),
    /// of which a ZMP moved by up to half the safe length h from where the last step had it
    /// takes back h·(g − 1); what remains, D, moves the foot (L = step + D), so that at
    /// touch-down the capture point is where the gait had it, relative to the new foot. A
    /// capture step begins only for D > h/2 (the next step's ZMP takes back some of a
    /// deviation at touch-down too: smaller ones are left to the paper's rules). Cut to
    /// [−max_step, max(max_step, step)]. `engaged`: a capture step is under way, and its aim
    /// follows the state (back to `step` once D = 0).
    pub fn walking(
        &self,
        step: f64,
        deviation: f64,
        state: &CaptureState,
        safe: [f64; 2],
        left: f64,
        engaged: bool,
    ) -> Option<f64> {
        let half = 0.5 * (safe[1] - safe[0]);
        // |e| ≤ h/2 leaves at most h/2 whatever g ≥ 1 (the steady walk: no exponential)
        if !engaged && !(deviation.abs() > 0.5 * half) {
            return None;
        }
        let omega = state.omega()?;
        let grow = libm::exp(omega * left.max(0.0));
        let remains = (deviation.abs() * grow - half * (grow - 1.0)).max(0.0);
        // the next step's ZMP takes back part of a deviation at touch-down too: a capture step
        // begins only for more than h/2 left
        if !remains.is_finite() || !engaged && remains <= 0.5 * half {
            return None;
        }
        let moved = step + remains.copysign(deviation);
        Some(moved.clamp(-self.max_step, self.max_step.max(step)))
    }

    /// The step (m from O) of a walking capture step from rest (the first step, or the first
    /// after a stop: no like step before it), or `None` while the plan holds: the paper's targets `plan` (pelvis end x and ẋ) put the capture point at
    /// touch-down at ξ* = pelvis end x + (x_cm − x_pelvis) + ẋ_end/ω₀; over the time left `left`
    /// s a ZMP in `safe` (m) reaches any ξ_T between the one with the ZMP held at the toe and
    /// the one with it at the heel. While ξ* is within h (half the safe length) of that range
    /// the plan holds — the pendulum leaves out the swing leg's and trunk's angular momentum,
    /// and steady walks land up to 0.13 m off their targets; beyond, the foot is moved by the
    /// shortfall, cut to [−max_step, max(max_step, step)]. `engaged`: a capture step is under
    /// way, its aim follows the state.
    pub fn toward_plan(
        &self,
        plan: &GaitTargets,
        step: f64,
        state: &CaptureState,
        safe: [f64; 2],
        left: f64,
        engaged: bool,
    ) -> Option<f64> {
        let (omega, xi) = (state.omega()?, state.capture_point()?);
        let planned = touch_down_capture_point(plan, state, omega);
        let toe = predicted(xi, safe[1], omega, left);
        let heel = predicted(xi, safe[0], omega, left);
        let shortfall = planned.clamp(toe.min(heel), toe.max(heel)) - planned;
        if !shortfall.is_finite() || !engaged && shortfall.abs() <= 0.5 * (safe[1] - safe[0]) {
            return None;
        }
        Some((step + shortfall).clamp(-self.max_step, self.max_step.max(step)))
    }

    /// The touch-down of a walking step brought forward, or `None` while the plan's time
    /// holds. A long, slow step carries the centre of mass past the footprint's safe toe with
    /// much of the step left: the pendulum then diverges, ξ̇ =
    /// ω₀ (ξ − p) with the ZMP held at the toe p, and by the planned touch-down its capture
    /// point is far beyond the one the plan lands with,
    /// ξ* = pelvis end x + (x_cm − x_pelvis) + ẋ_end/ω₀ ([`CaptureStep::toward_plan`]).
    /// The rule: when the capture point is past the
    /// toe and, with the ZMP held there over the time left `left` (s), would pass ξ* by more
    /// than h (half the safe length of `safe`, m; the tolerance the pendulum's error needs),
    /// the foot lands at the time τ ≥ `floor` (s) at which ξ reaches ξ*, and the pelvis is
    /// aimed at the pendulum's CM at τ, so that eq. (5) asks the braking the foot gives and no
    /// more. Evaluated every tick, it moves a landing it brought forward again only when the
    /// state runs ahead of the new plan by more than h too (following the state every tick
    /// did worse on the stability maps; README, "Robustness").
    pub fn early_landing(
        &self,
        plan: &GaitTargets,
        state: &CaptureState,
        safe: [f64; 2],
        left: f64,
        floor: f64,
    ) -> Option<EarlyLanding> {
        let (omega, xi) = (state.omega()?, state.capture_point()?);
        let offset = state.cm[0] - state.pelvis;
        let planned = touch_down_capture_point(plan, state, omega);
        let (toe, half) = (safe[1], 0.5 * (safe[1] - safe[0]));
        let ahead = predicted(xi, toe, omega, left) > planned + half;
        if !(xi > toe && planned > xi && ahead) {
            return None;
        }
        // ξ(τ) = ξ*: toe + (ξ − toe) e^(ω₀τ) = ξ*
        let tau = (libm::log((planned - toe) / (xi - toe)) / omega).max(floor);
        if !(tau < left) {
            return None;
        }
        let [x, v] = pendulum(state, toe, omega, tau);
        let pelvis = [x - offset, v];
        pelvis
            .iter()
            .all(|p| p.is_finite())
            .then_some(EarlyLanding { left: tau, pelvis })
    }

    /// The time to touch-down (s) of a walking step lengthened until the pendulum can reach
    /// its end speed, or `None` while it can (or no length would do). The paper hands a step
    /// its speed whole: standing, told to take 0.2 m steps at 0.8 m/s, the biped must reach
    /// the pelvis end speed 1.2 m/s within 0.25 s, when the CM's speed can grow at most to
    /// v(τ) = ω₀ (x − p) sinh(ω₀τ) + ẋ cosh(ω₀τ) with the ZMP held at p — at the safe heel of
    /// `safe` (m) 0.15 m/s from rest. The rule takes p at [`CaptureStep::reach_reserve`] of
    /// the safe length ahead of the heel (authority kept for the rest), keeps the step's size `step` (m) and
    /// lengthens its time, so that the speed asked at touch-down, max(1.5 step / T,
    /// `exchange`) over the step's whole time T = `elapsed` + τ (s; `exchange`: the
    /// exchange-speed rule's pelvis end speed, m/s, 0 without it), is what the pendulum
    /// reaches in the time left τ; lengthened to at most [`REACH_LONGEST`] × the time left
    /// `left` (s), found by bisection to 1 µs. The next step asks again, from its own state:
    /// a standing start becomes a run of longer, slower steps whose speed grows as fast as the
    /// foot lets it.
    pub fn reachable(
        &self,
        state: &CaptureState,
        safe: [f64; 2],
        left: f64,
        elapsed: f64,
        step: f64,
        exchange: f64,
    ) -> Option<f64> {
        let omega = state.omega()?;
        // reach − ask with the ZMP held at `zmp`, increasing in τ (the ask falls, the reach
        // grows)
        let short_with = |zmp: f64, tau: f64| {
            pendulum(state, zmp, omega, tau)[1] - (1.5 * step / (elapsed + tau)).max(exchange)
        };
        // out of reach even with the ZMP at the safe heel: lengthened so that it is in reach
        // with the reserve kept
        let short_at_heel = short_with(safe[0], left);
        let zmp = safe[0] + self.reach_reserve * (safe[1] - safe[0]);
        let short = |tau: f64| short_with(zmp, tau);
        let longest = REACH_LONGEST * left;
        let bracketed = short_at_heel < 0.0 && short(longest) >= 0.0;
        if !(left > 0.0 && longest.is_finite() && step > 0.0 && bracketed) {
            return None;
        }
        // short(left) < 0 too: the reserve only asks for more
        let (mut lo, mut hi) = (left, longest);
        // at most 64 halvings (a bounded loop whatever the input)
        for _ in 0..64 {
            if hi - lo <= 1e-6 {
                break;
            }
            let mid = 0.5 * (lo + hi);
            if short(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(hi)
    }

    /// The pelvis x (m, relative to the stance ankle) at which a stop after a capture step
    /// brings the biped to rest, or `None` with the capture point outside `safe` (m; the
    /// capture rule steps again then). The paper's stop holds the pelvis over the ankle: after
    /// a capture step that lands the capture point inside the new footprint with the CM
    /// behind the ankle, eq. (5) asks for the pelvis at the ankle within the stop's time, the ZMP goes to the heel to
    /// push the CM on, ξ leaves the toe and the biped steps again, and again (README,
    /// "Robustness"). With the ZMP held at ξ the pendulum's CM comes to rest at ξ: the pelvis
    /// is aimed there, less the CM's present offset from it, and the stop is given at least
    /// [`CaptureStep::rest_time`] time constants 1/ω₀ (the pendulum's approach to ξ is
    /// exponential; eq. (5) asked to arrive within the last step's 0.3 s brakes late, beyond
    /// what the toe gives, and ξ leaves again).
    pub fn rest_pelvis(state: &CaptureState, safe: [f64; 2]) -> Option<f64> {
        let xi = state.capture_point()?;
        (safe[0] <= xi && xi <= safe[1]).then(|| xi - (state.cm[0] - state.pelvis))
    }
}

/// The longest lengthening of [`CaptureStep::reachable`]: this many times the time left.
pub const REACH_LONGEST: f64 = 4.0;

/// The linear inverted pendulum's CM (x m, ẋ m/s) after `time` s from `state` with the ZMP
/// held at `zmp` (m): ẍ = ω₀² (x − zmp).
fn pendulum(state: &CaptureState, zmp: f64, omega: f64, time: f64) -> [f64; 2] {
    let (x, v) = (state.cm[0] - zmp, state.cm_velocity[0]);
    let (cosh, sinh) = (libm::cosh(omega * time), libm::sinh(omega * time));
    [
        zmp + x * cosh + v / omega * sinh,
        x * omega * sinh + v * cosh,
    ]
}

/// Samples of the capture point over a step, relative to its stance ankle (m), by fraction of
/// the step: what a steady gait does again in the next step, the reference a push is measured
/// against. Fixed size, no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitMemory {
    /// The reference — the last step's samples (NaN: none, or it was a capture step) and its
    /// (step size m, duration s).
    last: ([f64; GAIT_SAMPLES], [f64; 2]),
    /// The step under way.
    current: ([f64; GAIT_SAMPLES], [f64; 2]),
}

/// Samples of [`GaitMemory`] per step.
pub const GAIT_SAMPLES: usize = 64;

impl Default for GaitMemory {
    fn default() -> Self {
        let none = ([f64::NAN; GAIT_SAMPLES], [f64::NAN; 2]);
        GaitMemory {
            last: none,
            current: none,
        }
    }
}

impl GaitMemory {
    /// A new step of `size` m lasting `duration` s begins; the one before it becomes the
    /// reference if it was `whole` (walked by the gait's rules), else there is none (a step
    /// after a capture step keeps the paper's rules: compared with an older step, a gait
    /// that is not quite periodic chained capture steps, measured).
    pub fn begin(&mut self, size: f64, duration: f64, whole: bool) {
        self.last = if whole {
            self.current
        } else {
            GaitMemory::default().last
        };
        self.current = ([f64::NAN; GAIT_SAMPLES], [size, duration]);
    }

    /// Records ξ (m) at `fraction` ∈ [0, 1) of the step under way and returns its deviation
    /// from the reference step's at the same fraction, if that step was the same (size and
    /// duration within 1 µm and 1 µs).
    pub fn deviation(&mut self, fraction: f64, xi: f64) -> Option<f64> {
        if !(0.0..1.0).contains(&fraction) || !xi.is_finite() {
            return None;
        }
        let k = ((fraction * GAIT_SAMPLES as f64) as usize).min(GAIT_SAMPLES - 1);
        if self.current.0[k].is_nan() {
            self.current.0[k] = xi;
        }
        let (same_size, same_time) = (
            (self.last.1[0] - self.current.1[0]).abs() <= 1e-6,
            (self.last.1[1] - self.current.1[1]).abs() <= 1e-6,
        );
        let before = self.last.0[k];
        (same_size && same_time && before.is_finite()).then_some(xi - before)
    }
}

/// The capture point the paper's targets `plan` put at touch-down, m:
/// ξ* = pelvis end x + (x_cm − x_pelvis) + ẋ_end/ω₀, the CM's offset from the pelvis taken
/// from `state`.
fn touch_down_capture_point(plan: &GaitTargets, state: &CaptureState, omega: f64) -> f64 {
    plan.position[0] + (state.cm[0] - state.pelvis) + plan.velocity[0] / omega
}

/// The pendulum's ξ after `time` s from `xi` with the ZMP held at `zmp` (m, 1/s, s).
fn predicted(xi: f64, zmp: f64, omega: f64, time: f64) -> f64 {
    zmp + (xi - zmp) * libm::exp(omega * time.max(0.0))
}
