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
    /// stop lasts the stop's time left, at least half of this.
    pub duration: f64,
    /// Largest capture step, forwards or backwards, m (> 0).
    pub max_step: f64,
    /// Swing-ankle apex height of a capture step at mid-step, m (≥ 0; a stop's own is
    /// usually 0, which would drag the foot along the floor).
    pub swing_height: f64,
    /// Whether walking steps become capture steps too: when their capture point has left the
    /// last like step's (or, from rest, the paper's targets') by more than the ZMP takes back.
    pub while_walking: bool,
}

impl Default for CaptureStep {
    /// 0.5 s, 0.8 m, 0.02 m, while walking too: a quick step (during it ξ's distance beyond
    /// the footprint grows e^(ω₀ · 0.5) ≈ 5× at the CM height 0.9 m) as long as the paper's
    /// longest, with the swing clearance of the paper experiment's walking phases.
    fn default() -> Self {
        CaptureStep {
            duration: 0.5,
            max_step: 0.8,
            swing_height: 0.02,
            while_walking: true,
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
}

impl CaptureStep {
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
        let planned = plan.position[0] + (state.cm[0] - state.pelvis) + plan.velocity[0] / omega;
        let toe = predicted(xi, safe[1], omega, left);
        let heel = predicted(xi, safe[0], omega, left);
        let shortfall = planned.clamp(toe.min(heel), toe.max(heel)) - planned;
        if !shortfall.is_finite() || !engaged && shortfall.abs() <= 0.5 * (safe[1] - safe[0]) {
            return None;
        }
        Some((step + shortfall).clamp(-self.max_step, self.max_step.max(step)))
    }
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

/// The pendulum's ξ after `time` s from `xi` with the ZMP held at `zmp` (m, 1/s, s).
fn predicted(xi: f64, zmp: f64, omega: f64, time: f64) -> f64 {
    zmp + (xi - zmp) * libm::exp(omega * time.max(0.0))
}
