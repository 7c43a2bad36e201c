//! The control algorithm of Fig. 2, composed from the blocks of [`crate::blocks`].
//!
//! One control tick ([`Controller::tick`]) maps the measured state (q, ω) and the time t to the
//! six joint torques: forward kinematics → eq. (5) per task coordinate → acceleration inverse
//! kinematics → ZMP check and projection → inverse dynamics. It allocates nothing and calls the
//! generated model once ([`BipedModel::tick_terms`]).
//!
//! Between ticks the controller keeps the plan of the current step (start, end, targets). The
//! step ends at its planned end time: the caller (the robot or the simulation) swaps the legs and
//! calls [`Controller::begin_step`], which takes the task parameters last given to
//! [`Controller::set_task`] — so task parameters may change at any moment and take effect at the
//! next step.

use crate::blocks::capture_step::{CaptureState, CaptureStep, GaitMemory};
use crate::blocks::constraints::{
    ConstrainedControl, ConstraintConfig, ConstraintInputs, ConstraintSet, StanceLoad,
    constrained_ctrl,
};
use crate::blocks::ctrl::{DT_MIN, Horizon};
use crate::blocks::dwell::{dwell_go, dwell_horizon, dwell_point, dwells};
use crate::blocks::exchange_speed::exchange_speed;
use crate::blocks::forward_kinematics::{TaskState, forward_kinematics};
use crate::blocks::geometric_parameters::{
    GaitTargets, TaskParameters, TrunkRule, geometric_parameters,
};
use crate::blocks::inverse_dynamics::inverse_dynamics;
use crate::blocks::inverse_kinematics::{EPSILON, joint_accelerations};
use crate::blocks::leg_reach::{ankle_reach_height, leg_reach_height};
use crate::blocks::mass_estimate::{MassDistribution, MassEstimate};
use crate::blocks::model_observer::{ModelError, ModelObserver};
use crate::blocks::nonlinear_ctrl::{Projection, ZmpControl, nonlinear_ctrl};
use crate::blocks::push_off::{HANDOVER_TICKS, push_off_torque};
use crate::blocks::task_change::TaskChange;
use crate::blocks::tracking::{TaskSample, tracking_law};
use crate::model::{BipedModel, DOF, TickTerms, Trig, dot, zmp};

/// The task coordinates of the posture ([`ControllerConfig::posture_horizon`]): pelvis y,
/// trunk θ3, swing foot θ6.
const POSTURE: [usize; 3] = [1, 2, 5];

/// The capture rule waits this long after a step begins, s ([`Controller::replan_capture`]).
pub const CAPTURE_SETTLE: f64 = 0.05;

/// Settings of the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerConfig {
    /// The projection operator of sec. 4 ([`Projection::Off`]: the block's transfer function 1).
    pub projection: Projection,
    /// Floor of the remaining time in eq. (5), s (paper: 0.01).
    pub dt_min: f64,
    /// Singular-value threshold of the acceleration inverse kinematics, m.
    pub ik_epsilon: f64,
    /// The footprint used by the ZMP check is shrunk by this much at both edges, m (a guard for
    /// the drift of the ZMP while a torque is held between two ticks).
    pub zmp_margin: f64,
    /// How the trunk's end orientation is chosen.
    pub trunk: TrunkRule,
    /// The limits kept by [`Projection::Constrained`].
    pub constraints: ConstraintConfig,
    /// How commanded task parameters reach the steps (the paper: [`TaskChange::Immediate`]).
    pub task_change: TaskChange,
    /// Shrink the footprint of the ZMP check further by the ZMP's drift over the last tick
    /// (the ZMP the last tick's ω̇* has at the present state, less the one it had then), so
    /// that the drift while this tick's torque is held stays inside (off: the fixed margin
    /// only, the paper's check).
    pub drift_guard: bool,
    /// The capture rule ([`CaptureStep`], applied by [`Controller::replan_capture`]): step
    /// instead of stopping when the centre of mass cannot come to rest over the stance foot,
    /// and move a walking step's foot when the capture point has left the gait's (`None`: the
    /// paper's rules).
    pub capture: Option<CaptureStep>,
    /// The time to go of eq. (5) while the biped stands, s (the paper: 0, the time to the
    /// planned end of the last step, floored at `dt_min`, so that the targets are held with
    /// eq. (5)'s stiffest law, 6/dt_min² = 60 000 /s²; such gains turn a floor's compliance into
    /// chatter).
    pub standing_horizon: f64,
    /// End each walking step with the pelvis at least as fast as puts the capture point at
    /// touch-down on the new footprint's heel edge ([`exchange_speed`]; off: the paper's
    /// 1.5 × speed whatever the step size).
    pub exchange_speed: bool,
    /// End each walking step with the pelvis no higher than leaves both legs spanning this
    /// fraction of their length at the leg exchange ([`leg_reach_height`]; 0: the paper's
    /// commanded pelvis height whatever the step size).
    pub leg_reach: f64,
    /// Walk a step whose pelvis cubic of eq. (5) would reverse by stop-and-go: the pelvis to
    /// rest at the dwell point, held, and gone in time ([`dwell_point`], [`dwell_go`],
    /// [`dwell_horizon`]; off: the step's time left, which on such a step drives the pelvis
    /// backwards).
    pub dwell: bool,
    /// The longest time to go of eq. (5) for the posture — pelvis height, trunk and swing-foot
    /// angles — in a step the reach rule did not lengthen, s (standing has
    /// `standing_horizon`); 0: the step's time left, the paper's, with which a trunk disturbed
    /// early in a 4 s step comes back by a PD of 6/16 /s² and 4/4 /s.
    pub posture_horizon: f64,
    /// The model-error observer's time constant τ, s ([`ModelObserver`]: the generalised
    /// force and the vertical ground reaction the model misses, estimated from the measured
    /// rates and the feet's measured normal forces, [`Controller::set_foot_loads`], and
    /// added to the model's terms in [`Controller::tick`] and [`Controller::track`]); 0: off,
    /// the paper's inverse dynamics on the model alone. Without foot loads only the
    /// generalised force is estimated.
    pub model_observer: f64,
    /// The mass estimate's time constant τ, s ([`MassEstimate`]: the robot's total mass over the
    /// model's, π̂, read from the feet's measured vertical force,
    /// [`Controller::set_foot_loads`], against the model's weight and centre-of-mass motion;
    /// M, f and the ground reaction's coefficients corrected by it, less a dead band
    /// ([`MassEstimate::correction`]), in [`Controller::tick`] and [`Controller::track`], before
    /// the model-error observer); 0: off, the model's masses. Without foot loads π̂ stays 1.
    pub mass_estimate: f64,
    /// Where the mass estimate puts the mass it finds beyond the model's.
    pub mass_distribution: MassDistribution,
    /// The swing ankle's downward speed at the planned end of a walking step that lifts its
    /// foot (step size > 0, swing height > 0), m/s: eq. (5)'s end velocity of the swing
    /// ankle's height (task coordinate 4) is −`landing_speed`, so that the foot meets the floor
    /// at a defined time and speed; 0: the paper's end at rest, with which the foot approaches
    /// the floor ever slower (a floor 1 mm lower or higher than the model's moves the first
    /// touch by tens of ms, the foot still moving forward).
    pub landing_speed: f64,
    /// Keep the trailing foot's push-off while it still carries load after a leg exchange
    /// ([`push_off_torque`]: the swing ankle's torque blended with −T₁ of the step's last
    /// tick by the trailing foot's share of the measured normal forces,
    /// [`Controller::set_foot_loads`]); off, or without foot loads: the model's torque, the
    /// paper's instantaneous exchange.
    pub push_off_handover: bool,
    /// The late landing's speed, m/s: past the planned end of a step that has not landed (the
    /// legs not yet exchanged, [`Controller::begin_step`]), the swing ankle's height target
    /// keeps going down at this speed below the model's floor level (the stance sole's), to at
    /// most [`Self::reach_depth`], and the floor-clearance rows keep the swing sole above that
    /// lowered floor, so that a floor lower than the model's is reached; 0: off, the paper's
    /// end state held (on a floor lower than the stance foot's the swing foot then hovers
    /// above it until the robot falls).
    pub reach_speed: f64,
    /// The deepest the late landing reaches below the stance sole's level, m.
    pub reach_depth: f64,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            projection: Projection::Perpendicular,
            dt_min: DT_MIN,
            ik_epsilon: EPSILON,
            zmp_margin: 0.004,
            trunk: TrunkRule::Equilibrium,
            constraints: ConstraintConfig::default(),
            task_change: TaskChange::Immediate,
            drift_guard: false,
            capture: None,
            standing_horizon: 0.0,
            exchange_speed: false,
            leg_reach: 0.0,
            dwell: false,
            posture_horizon: 0.0,
            model_observer: 0.0,
            mass_estimate: 0.0,
            mass_distribution: MassDistribution::Uniform,
            landing_speed: 0.0,
            reach_speed: 0.0,
            reach_depth: 0.05,
            push_off_handover: false,
        }
    }
}

/// The plan of the current step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPlan {
    /// Number of the step, from 0.
    pub index: usize,
    /// Start time, s.
    pub start: f64,
    /// Planned end (touch-down) time, s.
    pub end: f64,
    /// The task parameters of this step.
    pub task: TaskParameters,
    /// The end-of-step targets (sec. 5).
    pub targets: GaitTargets,
    /// Whether the biped stands: the step size was 0 twice in a row; the targets are held and
    /// no more steps begin.
    pub standing: bool,
    /// Whether this is a capture step ([`CaptureStep`]), its swing-foot target following the
    /// measured capture point, and of which kind.
    pub capture: Option<CaptureKind>,
    /// Whether the step begins from rest: the first step, or the first after a stop.
    pub from_rest: bool,
    /// Whether the reach rule ([`CaptureStep::reachable`]) has checked this step.
    pub reach_checked: bool,
    /// Whether the reach rule lengthened this step: its time is what the pendulum needs, and
    /// neither the dwell ([`ControllerConfig::dwell`]) nor the posture horizon
    /// ([`ControllerConfig::posture_horizon`]) shortens eq. (5)'s time to go in it.
    pub lengthened: bool,
    /// The dwell point when the pelvis x dwells in this step ([`ControllerConfig::dwell`],
    /// [`dwells`], [`dwell_point`]), m relative to the stance ankle; an early landing
    /// ([`CaptureStep::early_landing`]) ends the dwell.
    pub dwell: Option<f64>,
    /// Whether the step before was a capture step.
    pub after_capture: bool,
    /// The pelvis x (m, relative to the stance ankle) at which a stop after a capture step
    /// brings the biped to rest ([`CaptureStep::rest_pelvis`]; carried into standing).
    pub rest: Option<f64>,
}

/// What a capture step replaced ([`StepPlan::capture`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaptureKind {
    /// A stop, or standing: the step begun at the capture.
    Stop,
    /// A walking step: its foot moved.
    Walking,
}

/// What one tick computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// Joint torques T, N m, q1..q6 (with [`ControllerConfig::push_off_handover`] the swing
    /// ankle's T₆ blended with the push-off after an exchange; `constraints.loads` keeps the
    /// constraint block's).
    pub torques: [f64; DOF],
    /// Actual task coordinates and rates (block *forward kinematics*).
    pub task: TaskState,
    /// Task accelerations commanded by eq. (5), m/s² and rad/s².
    pub task_acceleration: [f64; DOF],
    /// ω̇ requested by the acceleration inverse kinematics (before the ZMP block), rad/s².
    pub requested: [f64; DOF],
    /// Result of the ZMP block (ω̇* in `zmp.dw`).
    pub zmp: ZmpControl,
    /// What the constraint block did ([`Projection::Constrained`]; all zero otherwise).
    pub constraints: ConstrainedControl,
    /// F_x of ω̇*, N: the horizontal ground reaction on the stance foot.
    pub horizontal: f64,
    /// Whether the acceleration solve was damped (a knee nearly straight).
    pub ik_damped: bool,
    /// Determinant and squared Frobenius norm of the stance and swing leg Jacobian blocks
    /// (see [`crate::JointAccelerations::sigma_min`]).
    pub leg_blocks: [(f64, f64); 2],
}

/// The walking controller of Fig. 2 on model `M`.
#[derive(Debug, Clone)]
pub struct Controller<'m, M: BipedModel + ?Sized> {
    model: &'m M,
    config: ControllerConfig,
    plan: StepPlan,
    next_task: TaskParameters,
    /// The constraint block's rows, prepared from the settings and the model's limits.
    constraints: ConstraintSet,
    /// The constraint block's active rows at the last tick (its warm start).
    last_active: core::cell::Cell<u32>,
    /// The last tick's ω̇* and its ZMP x (m), for the drift guard; none after a leg exchange.
    last_zmp: core::cell::Cell<Option<([f64; DOF], f64)>>,
    /// The capture point over the last step and this one ([`CaptureStep`] while walking).
    gait: GaitMemory,
    /// The feet's measured normal forces, stance and other, N ([`Self::set_foot_loads`]).
    foot_loads: Option<[f64; 2]>,
    /// The model-error observer ([`ControllerConfig::model_observer`]).
    observer: core::cell::RefCell<ModelObserver>,
    /// The mass estimate ([`ControllerConfig::mass_estimate`]).
    mass: core::cell::Cell<MassEstimate>,
    /// Whether the tick corrects the model's terms: the mass estimate or the observer on.
    corrects: bool,
    /// The stance ankle's torque T₁ of the last tick, N m ([`ControllerConfig::push_off_handover`]).
    last_ankle: core::cell::Cell<f64>,
    /// The push-off −T₁ the swing ankle keeps while the trailing foot is loaded (N m) and the
    /// ticks the hand-over may still last; `None`: no hand-over under way.
    push_off: core::cell::Cell<Option<(f64, u32)>>,
}

impl<'m, M: BipedModel + ?Sized> Controller<'m, M> {
    /// A controller whose first step, with `task`, starts at time `t`.
    pub fn new(model: &'m M, config: ControllerConfig, task: TaskParameters, t: f64) -> Self {
        let mut c = Controller {
            model,
            config,
            plan: StepPlan {
                index: 0,
                start: t,
                end: t,
                // the biped stands before its first step
                task: TaskParameters {
                    step_size: 0.0,
                    speed: 0.0,
                    ..task
                },
                targets: geometric_parameters(&task, 0.0, 1.0),
                standing: false,
                capture: None,
                from_rest: true,
                reach_checked: false,
                lengthened: false,
                dwell: None,
                after_capture: false,
                rest: None,
            },
            next_task: task,
            constraints: ConstraintSet::new(&config.constraints, model.parameters()),
            last_active: core::cell::Cell::new(0),
            last_zmp: core::cell::Cell::new(None),
            gait: GaitMemory::default(),
            foot_loads: None,
            observer: core::cell::RefCell::new(ModelObserver::default()),
            mass: core::cell::Cell::new(MassEstimate::default()),
            corrects: config.mass_estimate > 0.0 || config.model_observer > 0.0,
            last_ankle: core::cell::Cell::new(0.0),
            push_off: core::cell::Cell::new(None),
        };
        c.plan_step(t, 0, false);
        c
    }

    /// The controller's settings.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The plan of the current step.
    pub fn plan(&self) -> &StepPlan {
        &self.plan
    }

    /// The nominal model.
    pub fn model(&self) -> &'m M {
        self.model
    }

    /// Sets the task parameters of the next step (they take effect at [`Self::begin_step`]).
    pub fn set_task(&mut self, task: TaskParameters) {
        self.next_task = task;
    }

    /// The feet's measured normal forces [stance, other] (N) for the ticks from now on, as
    /// force sensors in the soles give them: the constraint block ([`Projection::Constrained`])
    /// then keeps the stance ankle's torque within what the stance foot's own load F_n can
    /// carry, x_lo F_n ≤ T_1 ≤ x_hi F_n ([`ConstraintInputs::stance_load`]). While the other foot
    /// also carries load (double support: a foot has just landed, or both stand) the model's
    /// vertical reaction is not the stance foot's, and [x_lo, x_hi] is the ZMP check's
    /// footprint, margins and all; in single support it is the foot's own footprint, the
    /// physical limit (the ZMP rows keep the model's reaction inside the margins already).
    /// `None` (the default): the paper's controller, which measures joint angles and rates
    /// only. Held until set again — a caller with the sensors sets them before every tick.
    pub fn set_foot_loads(&mut self, loads: Option<[f64; 2]>) {
        self.foot_loads = loads;
    }

    /// The robot's total mass over the model's, π̂, as the mass estimate reads it
    /// ([`ControllerConfig::mass_estimate`]; 1 when it is off, and until its samples carry
    /// [`crate::MASS_ESTIMATE_SHARE`] of its filter's weight).
    pub fn mass_scale(&self) -> f64 {
        self.mass.get().scale()
    }

    /// What the model misses, as the model-error observer estimates it (0 when it is off).
    pub fn model_error(&self) -> ModelError {
        self.observer
            .try_borrow()
            .map_or(ModelError::default(), |o| o.error())
    }

    /// The trunk end angle for pelvis height `h`: the equilibrium angle or the fixed one.
    pub fn trunk_angle(&self, pelvis_height: f64) -> f64 {
        self.config.trunk.angle(self.model, pelvis_height)
    }

    /// Whether the current step has reached its end at time `t` (the legs should swap now).
    pub fn step_due(&self, t: f64) -> bool {
        !self.plan.standing && t >= self.plan.end - 1e-9
    }

    /// Begins the next step at time `t`, after the legs have been swapped.
    pub fn begin_step(&mut self, t: f64) {
        // the legs were relabelled: the last tick's accelerations mean other joints now
        self.last_zmp.set(None);
        self.observer.get_mut().relabel();
        self.mass.get_mut().relabel();
        let stopped = self.plan.task.step_size == 0.0;
        let whole = self.plan.capture.is_none();
        self.plan_step(t, self.plan.index + 1, stopped);
        let p = &self.plan;
        self.gait.begin(p.task.step_size, p.end - p.start, whole);
        // the chain reversed: the old stance ankle's T₁ acts as −T₆ on the new swing ankle
        self.push_off.set(
            (self.config.push_off_handover && self.foot_loads.is_some())
                .then(|| (-self.last_ankle.get(), HANDOVER_TICKS)),
        );
    }

    /// The capture rule of [`ControllerConfig::capture`] ([`CaptureStep`]), applied to the
    /// measured joint angles `q` (rad) and rates `w` (rad/s) at `t` (s): a step of size 0 (a
    /// stop, or standing) whose centre of mass cannot come to rest over the stance foot (its
    /// capture point outside the footprint's safe interval) becomes a capture step from `t`;
    /// a walking step whose capture point has left the last like step's by more than the ZMP
    /// can take back has its foot moved. Not in a step's first [`CAPTURE_SETTLE`] s (a
    /// landing foot's impact makes the measured rates of the new stance frame meaningless for
    /// a few ms; a step from rest, which follows no landing, has its reach checked at once),
    /// nor in its last (the foot lands where it is aimed); during a capture step its aim
    /// follows the state. Call it every tick before [`Self::tick`]; it evaluates the
    /// centre of mass when the rule is on. Allocation-free.
    pub fn replan_capture(&mut self, t: f64, q: &[f64; DOF], w: &[f64; DOF]) {
        let model = self.model;
        self.replan(t, || {
            let trig = Trig::new(q);
            capture_state(model, &trig, w, model.body_points(&trig)[1][0])
        });
    }

    /// [`Self::replan_capture`] with the model terms at (q, ω) already evaluated, as
    /// [`Self::tick_with_terms`]: `trig = Trig::new(q)`, `terms = model.tick_terms(&trig, w)`.
    pub fn replan_capture_with_terms(
        &mut self,
        t: f64,
        trig: &Trig,
        terms: &TickTerms,
        w: &[f64; DOF],
    ) {
        let model = self.model;
        self.replan(t, || capture_state(model, trig, w, terms.task[0]));
    }

    /// The capture rule at `t`, `state` evaluated only when the rule needs it.
    fn replan(&mut self, t: f64, state: impl FnOnce() -> CaptureState) {
        let Some(rule) = self.config.capture else {
            return;
        };
        let plan = &self.plan;
        let left = plan.end - t;
        let engaged = plan.capture.is_some();
        let stop = plan.task.step_size == 0.0 || plan.capture == Some(CaptureKind::Stop);
        let (p, margin) = (self.model.parameters(), self.config.zmp_margin);
        let safe = [p.footprint_min + margin, p.footprint_max - margin];
        // a step from rest follows no landing: its reach is checked at once (eq. (5) of a
        // 0.2 s step has thrown the state about within the settling time)
        let reach_now = plan.from_rest && !stop && rule.while_walking && rule.reach;
        if reach_now && !plan.reach_checked {
            self.plan.reach_checked = true;
            self.lengthen(&rule, t, &state(), safe);
            return;
        }
        let plan = &self.plan;
        if t < plan.start + CAPTURE_SETTLE && !engaged
            || !plan.standing && left < CAPTURE_SETTLE
            || !stop && !rule.while_walking
        {
            return; // just landed, about to land (where it is aimed), or the paper's walk
        }
        let state = state();
        if stop {
            self.replan_stop(&rule, t, left, &state, safe);
        } else {
            self.replan_walking(&rule, t, &state, safe);
        }
    }

    /// The walking rules at `t` (s): a step out of the pendulum's reach lengthened once
    /// ([`CaptureStep::reachable`]), its touch-down brought forward when the capture point
    /// runs ahead ([`CaptureStep::early_landing`]), the swing foot moved by the capture point's
    /// deviation from the last like step's ([`CaptureStep::walking`]).
    fn replan_walking(&mut self, rule: &CaptureStep, t: f64, state: &CaptureState, safe: [f64; 2]) {
        if rule.reach && !self.plan.reach_checked {
            self.plan.reach_checked = true;
            self.lengthen(rule, t, state, safe);
        }
        let left = self.plan.end - t;
        let plan = &mut self.plan;
        let early = rule.while_walking && rule.early_landing;
        let landing =
            early.then(|| rule.early_landing(&plan.targets, state, safe, left, CAPTURE_SETTLE));
        if let Some(Some(landing)) = landing {
            plan.end = t + landing.left;
            plan.targets.duration = plan.end - plan.start;
            [plan.targets.position[0], plan.targets.velocity[0]] = landing.pelvis;
            plan.capture.get_or_insert(CaptureKind::Walking);
            // the pelvis now aims at the pendulum's CM at the new touch-down: no dwell
            plan.dwell = None;
        }
        let left = plan.end - t;
        let xi = state.capture_point().unwrap_or(f64::NAN);
        let fraction = (t - plan.start) / (plan.end - plan.start);
        let (planned, engaged) = (plan.task.step_size, plan.capture.is_some());
        let moved = match self.gait.deviation(fraction, xi) {
            Some(deviation) => rule.walking(planned, deviation, state, safe, left, engaged),
            // a step from rest has no like step before it: its plan is the reference
            None if plan.from_rest => {
                rule.toward_plan(&plan.targets, planned, state, safe, left, engaged)
            }
            None => None,
        };
        if let Some(step) = moved {
            plan.capture = Some(CaptureKind::Walking);
            plan.targets.position[3] = step;
            plan.targets.swing_height = rule.swing_height.max(plan.targets.swing_height);
        }
    }

    /// The stopping rule: a stop or standing whose capture point left the safe interval
    /// becomes a capture step ([`CaptureStep::targets`]), whose aim then follows the state.
    fn replan_stop(
        &mut self,
        rule: &CaptureStep,
        t: f64,
        left: f64,
        state: &CaptureState,
        safe: [f64; 2],
    ) {
        let plan = &mut self.plan;
        let outside = !state
            .capture_point()
            .is_some_and(|xi| safe[0] <= xi && xi <= safe[1]);
        let engaged = plan.capture.is_some();
        let aim = rule.rest_aim && plan.after_capture && plan.rest.is_none() && !engaged;
        if let Some(x) = aim.then(|| CaptureStep::rest_pelvis(state, safe)).flatten() {
            plan.targets.position[0] = x;
            plan.targets.velocity[0] = 0.0;
            plan.rest = Some(x);
            // the time to come to rest: at least `rest_time` of the pendulum's time constants
            let end = state.omega().map_or(plan.end, |w0| t + rule.rest_time / w0);
            if end > plan.end {
                plan.end = end;
                plan.targets.duration = plan.end - plan.start;
            }
        }
        if !(engaged || outside) {
            return;
        }
        let duration = if engaged {
            left
        } else if plan.standing {
            rule.duration
        } else {
            left.clamp(0.5 * rule.duration, rule.duration)
        };
        let Some(mut targets) = rule.targets(&plan.targets, state, safe, duration) else {
            return;
        };
        if !engaged {
            plan.start = t;
            plan.end = t + duration;
            plan.capture = Some(CaptureKind::Stop);
            plan.standing = false;
        }
        // the step's whole duration (the next step's, if it stops, too)
        targets.duration = plan.end - plan.start;
        plan.targets = targets;
        // a step of size ≠ 0: the next step is the stop again, not standing
        plan.task.step_size = targets.position[3];
    }

    /// Sec. 5's targets of a step of `task` (the last step's duration `last` s), the pelvis
    /// end height held to the legs' reach when that rule is on ([`leg_reach_height`]), no lower
    /// than leaves the stance ankle inside its range ([`ankle_reach_height`]) and never above
    /// the commanded height.
    fn reachable_targets(&self, task: &TaskParameters, last: f64) -> GaitTargets {
        let trunk = self.trunk_angle(task.pelvis_height);
        let mut targets = geometric_parameters(task, trunk, last);
        if self.config.leg_reach > 0.0 {
            let p = self.model.parameters();
            let commanded = targets.position[1];
            let s = task.step_size;
            let reach = leg_reach_height(commanded, s, p.leg_length(), self.config.leg_reach);
            let dorsiflexion = p.limits.ankle.angle[1];
            let ankle = ankle_reach_height(s, p.shank.length, p.thigh.length, dorsiflexion);
            targets.position[1] = reach.max(ankle.unwrap_or(reach)).min(commanded);
        }
        if task.step_size > 0.0 && task.swing_height > 0.0 {
            targets.velocity[4] = -self.config.landing_speed;
        }
        targets
    }

    /// [`Self::reachable_targets`], the pelvis end speed raised by [`exchange_speed`] when that
    /// rule is on.
    fn step_targets(&self, task: &TaskParameters, last: f64) -> GaitTargets {
        let mut targets = self.reachable_targets(task, last);
        let raised = self.config.exchange_speed && task.step_size > 0.0;
        if let Some(v) = raised
            .then(|| exchange_speed(self.model, &targets, self.heel()))
            .flatten()
        {
            targets.velocity[0] = v;
        }
        targets
    }

    /// The new footprint's heel edge of the ZMP check, m from its ankle (margin taken off).
    fn heel(&self) -> f64 {
        self.model.parameters().footprint_min + self.config.zmp_margin
    }

    /// The reach rule ([`CaptureStep::reachable`]), once per walking step: a step whose end
    /// speed the pendulum cannot reach from `state` at `t` (s) is lengthened, its size kept.
    fn lengthen(&mut self, rule: &CaptureStep, t: f64, state: &CaptureState, safe: [f64; 2]) {
        let plan = &self.plan;
        let exchange = if self.config.exchange_speed {
            // the exchange speed alone: the rule's speed for a pelvis asked to stop
            let mut still = plan.targets;
            still.velocity[0] = 0.0;
            exchange_speed(self.model, &still, self.heel()).unwrap_or(0.0)
        } else {
            0.0
        };
        let (left, elapsed, step) = (plan.end - t, t - plan.start, plan.task.step_size);
        let Some(tau) = rule.reachable(state, safe, left, elapsed, step, exchange) else {
            return;
        };
        let task = TaskParameters {
            speed: step / (elapsed + tau),
            ..plan.task
        };
        // the same end pose: the exchange speed found above, not evaluated again
        let mut targets = self.reachable_targets(&task, plan.targets.duration);
        targets.velocity[0] = targets.velocity[0].max(exchange);
        targets.swing_height = plan.targets.swing_height;
        let plan = &mut self.plan;
        plan.task = task;
        plan.targets = targets;
        plan.end = t + tau;
        plan.lengthened = true;
    }

    fn plan_step(&mut self, t: f64, index: usize, previous_was_stop: bool) {
        let last = self.plan.targets.duration;
        let task = self
            .config
            .task_change
            .next(&self.plan.task, last, &self.next_task);
        let mut targets = self.step_targets(&task, last);
        let standing = previous_was_stop && task.step_size == 0.0;
        if standing {
            targets.swing_height = 0.0; // a standing biped lifts no foot
        }
        let after_capture = self.plan.capture.is_some();
        let carried = if standing { self.plan.rest } else { None };
        let from_rest = index == 0 || previous_was_stop;
        if let Some(x) = carried {
            targets.position[0] = x;
        }
        self.plan = StepPlan {
            index,
            start: t,
            end: t + targets.duration,
            task,
            targets,
            standing,
            capture: None,
            from_rest,
            reach_checked: false,
            lengthened: false,
            dwell: self.plan_dwell(&targets, task.step_size, from_rest),
            after_capture,
            rest: carried,
        };
    }

    /// The dwell point of a step with `targets` of size `step` (m), from rest or not, when the
    /// dwell is on and the step's cubic reverses; the safe footprint's middle is its aim.
    fn plan_dwell(&self, targets: &GaitTargets, step: f64, from_rest: bool) -> Option<f64> {
        let on = self.config.dwell && dwells(targets, step, from_rest);
        let p = self.model.parameters();
        let middle = 0.5 * (p.footprint_min + p.footprint_max);
        on.then(|| dwell_point(self.model, targets, middle))
            .flatten()
            .filter(|&x| x < targets.position[0])
    }

    /// The pelvis x's target (m, m/s) and time to go (s) at `t` (s) from the state `task` when
    /// the step dwells ([`StepPlan::dwell`]), unless the reach rule lengthened it: before the
    /// go ([`dwell_go`]) rest at the dwell point — or where the pelvis is, if past it — over the
    /// time to the go, at most as long as a cubic to rest takes without overshooting (3 D/v)
    /// and at most the posture horizon; from the go the step's target over the dwell horizon
    /// while shorter than the time left.
    #[inline]
    fn dwell(&self, t: f64, task: &TaskState) -> Option<(f64, f64, f64)> {
        let p = &self.plan;
        let at = p.dwell.filter(|_| !p.lengthened)?;
        let (x, v) = (task.position[0], task.velocity[0]);
        let go = dwell_go(&p.targets, p.end, at);
        if t < go {
            let rest = at.max(x);
            let mut h = go - t;
            if v > 0.0 && rest > x {
                h = h.min(3.0 * (rest - x) / v);
            }
            if self.config.posture_horizon > 0.0 {
                h = h.min(self.config.posture_horizon);
            }
            return Some((rest, 0.0, h));
        }
        let (x1, v1, dt) = p.targets.target(0, t, p.start, p.end);
        dwell_horizon(x, v, x1, v1)
            .filter(|&h| h < dt)
            .map(|h| (x1, v1, h))
    }

    /// Eq. (5) at `t` (s) for the state `task` again where an addition shortens its time to go:
    /// the pelvis x as it dwells, the posture over at most the posture horizon;
    /// `task_acceleration` and `rhs` (its less the task bias of `terms`) rewritten there. Out of
    /// line: a tick with both off pays one branch.
    #[inline(never)]
    fn retime(
        &self,
        t: f64,
        task: &TaskState,
        terms: &TickTerms,
        task_acceleration: &mut [f64; DOF],
        rhs: &mut [f64; DOF],
    ) {
        let (p, dt_min) = (&self.plan, self.config.dt_min);
        let mut law = |i: usize, (x1, v1): (f64, f64), dt: f64| {
            let horizon = Horizon::new(dt, dt_min);
            task_acceleration[i] = horizon.law(task.position[i], task.velocity[i], x1, v1);
            rhs[i] = task_acceleration[i] - terms.task_bias[i];
        };
        if let Some((x1, v1, h)) = self.dwell(t, task) {
            law(0, (x1, v1), h);
        }
        let posture = self.config.posture_horizon;
        if posture > 0.0 && !p.standing && !p.lengthened {
            for i in POSTURE {
                let (x1, v1, dt) = p.targets.target(i, t, p.start, p.end);
                if dt > posture {
                    law(i, (x1, v1), posture);
                }
            }
        }
    }

    /// One control tick at time `t` (s) for joint angles `q` (rad) and rates `w` (rad/s).
    ///
    /// Allocation-free, and it never panics on finite input. On physically meaningful input
    /// (tested: |q_i| ≤ 3.2 rad, |ω_i| ≤ 30 rad/s, every projection) the torques are finite:
    /// the acceleration solve is damped near singular legs and the projection never divides by
    /// zero. Far beyond they may not be (angles of 10³¹ rad with rates of 10³⁵ rad/s gave NaN).
    pub fn tick(&self, t: f64, q: &[f64; DOF], w: &[f64; DOF]) -> Tick {
        let trig = Trig::new(q);
        self.tick_with_terms_mut(t, q, &trig, &mut self.model.tick_terms(&trig, w), w)
    }

    /// [`Self::tick`] with the model terms at (q, ω) already evaluated: `trig = Trig::new(q)`,
    /// `terms = model.tick_terms(&trig, w)` for the controller's model (or for a model
    /// generated from the same file). The simulation uses it to evaluate the terms once when the
    /// simulated robot is the controller's nominal model.
    pub fn tick_with_terms(
        &self,
        t: f64,
        q: &[f64; DOF],
        trig: &Trig,
        terms: &TickTerms,
        w: &[f64; DOF],
    ) -> Tick {
        if self.corrects {
            // the mass estimate and the observer correct the terms: a copy, left to the caller
            // as given
            return self.tick_with_terms_mut(t, q, trig, &mut terms.clone(), w);
        }
        self.plan_tick(t, q, trig, terms, w)
    }

    /// [`Self::tick_with_terms`] without a copy of the terms: with the mass estimate or the
    /// model-error observer on ([`ControllerConfig::mass_estimate`],
    /// [`ControllerConfig::model_observer`]) they are corrected in place for the tick and
    /// restored, bit for bit, before it returns.
    pub fn tick_with_terms_mut(
        &self,
        t: f64,
        q: &[f64; DOF],
        trig: &Trig,
        terms: &mut TickTerms,
        w: &[f64; DOF],
    ) -> Tick {
        if self.corrects {
            return self.corrected(t, terms, w, |c| self.plan_tick(t, q, trig, c, w));
        }
        self.plan_tick(t, q, trig, terms, w)
    }

    /// `tick` on the model's terms corrected in place, and restored after it, by the mass
    /// estimate and then the model-error observer, each where it is on, at `t` (s) and the
    /// measured rates `w`.
    #[inline(always)]
    fn corrected(
        &self,
        t: f64,
        terms: &mut TickTerms,
        w: &[f64; DOF],
        tick: impl FnOnce(&TickTerms) -> Tick,
    ) -> Tick {
        let observed = |terms: &mut TickTerms| {
            if self.config.model_observer > 0.0 {
                self.observed(t, terms, w, tick)
            } else {
                tick(terms)
            }
        };
        if self.config.mass_estimate > 0.0 {
            return self.mass_scaled(t, terms, w, observed);
        }
        observed(terms)
    }

    /// `tick` on the model's terms scaled by the mass estimate: its estimate updated at `t`
    /// (s) from the foot loads and the centre of mass's vertical velocity at the measured rates
    /// `w` (ẏ_cm = ∂F_y/∂ω̇ · ω / m: the vertical reaction's coefficients are m times the centre
    /// of mass's Jacobian row), M, f and the ground reaction's coefficients corrected by
    /// [`MassEstimate::correction`] for `tick` (the model's own within the dead band) and
    /// restored (the numbers saved, not divided back) after it.
    #[inline(never)]
    fn mass_scaled(
        &self,
        t: f64,
        terms: &mut TickTerms,
        w: &[f64; DOF],
        tick: impl FnOnce(&mut TickTerms) -> Tick,
    ) -> Tick {
        let p = self.model.parameters();
        let mut estimate = self.mass.get();
        estimate.observe(
            t,
            self.foot_loads.map(|[stance, other]| stance + other),
            dot(&terms.zmp.vertical, w) / p.total_mass,
            (p.total_mass, p.gravity),
            self.config.mass_estimate,
        );
        self.mass.set(estimate);
        let scale = estimate.correction();
        if scale == 1.0 {
            return tick(terms);
        }
        let saved = (terms.mass, terms.forces, terms.zmp);
        self.config.mass_distribution.apply(terms, w, scale, p);
        let out = tick(terms);
        (terms.mass, terms.forces, terms.zmp) = saved;
        out
    }

    /// `tick` on the model's terms corrected by the model-error observer: its estimate updated
    /// at `t` (s) from the measured rates `w` and the foot loads, the command remembered.
    /// `terms` are corrected in place for `tick` and restored (the corrected numbers saved,
    /// not the correction subtracted) before the command is remembered.
    #[inline(never)]
    fn observed(
        &self,
        t: f64,
        terms: &mut TickTerms,
        w: &[f64; DOF],
        tick: impl FnOnce(&TickTerms) -> Tick,
    ) -> Tick {
        let saved = (terms.forces, terms.zmp.moment0, terms.zmp.vertical0);
        // the observer updated in place, borrowed only here (nothing else borrows it: a
        // failed borrow cannot happen, and would only skip the update)
        if let Ok(mut observer) = self.observer.try_borrow_mut() {
            let measured = self.foot_loads.map(|[stance, other]| stance + other);
            observer.observe(t, w, terms, measured, self.config.model_observer);
            observer.correct(terms);
        }
        let tick = tick(terms);
        (terms.forces, terms.zmp.moment0, terms.zmp.vertical0) = saved;
        if let Ok(mut observer) = self.observer.try_borrow_mut() {
            observer.commanded(t, w, &tick.zmp.dw, terms.zmp.vertical_at(&tick.zmp.dw));
        }
        tick
    }

    /// Eq. (5) to the step plan's targets and the blocks after it, on `terms`.
    #[inline(always)]
    fn plan_tick(
        &self,
        t: f64,
        q: &[f64; DOF],
        trig: &Trig,
        terms: &TickTerms,
        w: &[f64; DOF],
    ) -> Tick {
        let task = forward_kinematics(terms, w);
        let mut task_acceleration = [0.0; DOF];
        let mut rhs = [0.0; DOF];
        let left = if self.plan.standing && self.config.standing_horizon > 0.0 {
            self.config.standing_horizon
        } else {
            self.plan.end - t
        };
        let end = Horizon::new(left, self.config.dt_min);
        for i in 0..DOF {
            let (x1, v1, dt) = self
                .plan
                .targets
                .target(i, t, self.plan.start, self.plan.end);
            let horizon = if dt == self.plan.end - t || self.plan.standing {
                end
            } else {
                Horizon::new(dt, self.config.dt_min)
            };
            task_acceleration[i] = horizon.law(task.position[i], task.velocity[i], x1, v1);
            rhs[i] = task_acceleration[i] - terms.task_bias[i];
        }
        if self.plan.dwell.is_some() || self.config.posture_horizon > 0.0 && !self.plan.standing {
            self.retime(t, &task, terms, &mut task_acceleration, &mut rhs);
        }
        if t > self.plan.end && self.config.reach_speed > 0.0 && !self.plan.standing {
            return self.reach_down(t, (q, w, trig), terms, &task, &task_acceleration);
        }
        self.command_tick((q, w, trig), terms, &task, task_acceleration, &rhs)
    }

    /// One tick along an existing trajectory (block [`crate::tracking_law`] in place of the
    /// geometric parameters and eq. (5) to the step's end) at time `t` (s, for the model-error
    /// observer): joint angles `q` (rad), rates `w` (rad/s), the reference's state now
    /// `reference`, eq. (5) aimed over `horizon` s. The step plan is not used. Allocation-free,
    /// finite on finite input like [`Self::tick`].
    pub fn track(
        &self,
        t: f64,
        q: &[f64; DOF],
        w: &[f64; DOF],
        reference: &TaskSample,
        horizon: f64,
    ) -> Tick {
        let trig = Trig::new(q);
        let terms = self.model.tick_terms(&trig, w);
        self.track_with_terms(t, q, &trig, &terms, w, reference, horizon)
    }

    /// [`Self::track`] with the model terms at (q, ω) already evaluated (as
    /// [`Self::tick_with_terms`]).
    #[allow(clippy::too_many_arguments)]
    pub fn track_with_terms(
        &self,
        t: f64,
        q: &[f64; DOF],
        trig: &Trig,
        terms: &TickTerms,
        w: &[f64; DOF],
        reference: &TaskSample,
        horizon: f64,
    ) -> Tick {
        let along = |terms: &TickTerms| {
            let task = forward_kinematics(terms, w);
            let horizon = Horizon::new(horizon, self.config.dt_min);
            let task_acceleration = tracking_law(&task, reference, &horizon);
            let rhs: [f64; DOF] =
                core::array::from_fn(|i| task_acceleration[i] - terms.task_bias[i]);
            self.command_tick((q, w, trig), terms, &task, task_acceleration, &rhs)
        };
        if self.corrects {
            return self.corrected(t, &mut terms.clone(), w, along);
        }
        along(terms)
    }

    /// The blocks after eq. (5): the task accelerations `task_acceleration` at the actual
    /// `task` state (`rhs`: less the task bias J̇ω) through the acceleration inverse
    /// kinematics, the ZMP (or constraint) block and the inverse dynamics. Not inlined: one
    /// copy for both callers measured 17 instructions a tick fewer than two inlined ones.
    #[inline(never)]
    fn command(
        &self,
        (q, w, trig): (&[f64; DOF], &[f64; DOF], &Trig),
        terms: &TickTerms,
        task: &TaskState,
        task_acceleration: [f64; DOF],
        rhs: &[f64; DOF],
    ) -> Tick {
        let ik = joint_accelerations(&terms.jacobian, rhs, self.config.ik_epsilon);
        let p = self.model.parameters();
        let drift = self.drift(terms);
        let footprint = [
            p.footprint_min + self.config.zmp_margin + (-drift).max(0.0),
            p.footprint_max - self.config.zmp_margin - drift.max(0.0),
        ];
        // each branch builds its tick whole, in place: the constraint block computed
        // T = M ω̇* − f and F_x already, the paper's operators leave them to the inverse dynamics
        let tick = if self.config.projection == Projection::Constrained {
            let foot = [trig.sin[5], trig.cos[5]];
            // the swing foot's accelerations of ω̇ are eq. (5)'s where the solve was exact
            let swing = (!ik.damped).then_some([task_acceleration[4], task_acceleration[5]]);
            let c = self.constrained((q, w, foot), swing, terms, task, footprint, &ik.dw);
            Tick {
                torques: c.loads.torques,
                task: *task,
                task_acceleration,
                horizontal: c.loads.horizontal,
                requested: ik.dw,
                zmp: constrained_zmp(&c, footprint),
                constraints: c,
                ik_damped: ik.damped,
                leg_blocks: ik.blocks,
            }
        } else {
            let zmp = nonlinear_ctrl(
                &terms.zmp,
                &ik.dw,
                footprint[0],
                footprint[1],
                self.config.projection,
                &terms.jacobian,
            );
            Tick {
                torques: inverse_dynamics(&terms.mass, &terms.forces, &zmp.dw),
                task: *task,
                task_acceleration,
                horizontal: terms.zmp.horizontal_at(&zmp.dw),
                requested: ik.dw,
                zmp,
                constraints: ConstrainedControl::default(),
                ik_damped: ik.damped,
                leg_blocks: ik.blocks,
            }
        };
        if self.config.drift_guard {
            let zmp = &tick.zmp;
            self.last_zmp
                .set(zmp.zmp.is_finite().then_some((zmp.dw, zmp.zmp)));
        }
        tick
    }

    /// [`Self::command`], through the push-off hand-over when it is on
    /// ([`Self::handed_over`]: out of line, so that the paper's tick stays built in place, one
    /// branch dearer).
    #[inline(always)]
    fn command_tick(
        &self,
        state: (&[f64; DOF], &[f64; DOF], &Trig),
        terms: &TickTerms,
        task: &TaskState,
        task_acceleration: [f64; DOF],
        rhs: &[f64; DOF],
    ) -> Tick {
        if self.config.push_off_handover {
            return self.handed_over(self.command(state, terms, task, task_acceleration, rhs));
        }
        self.command(state, terms, task, task_acceleration, rhs)
    }

    /// The late landing ([`ControllerConfig::reach_speed`]) at `t` (s), past the planned end
    /// of a step that has not landed: the floor lowered to f = −min(v (t − t_end), depth),
    /// going down at ḟ = −v (0 at the depth); eq. (5) at its floor Δt_min after (f, ḟ) for the
    /// swing ankle's height in `task_acceleration` (the right-hand side of the acceleration
    /// solve, less the task bias of `terms`, made from it); the blocks after it with the
    /// floor-clearance rows keeping the swing sole above f: they see the swing ankle's height
    /// and rate y − f, ẏ − ḟ (f̈ = 0). The tick returns the actual `task`. Out of line: a tick
    /// with the rule off pays one branch.
    #[inline(never)]
    fn reach_down(
        &self,
        t: f64,
        state: (&[f64; DOF], &[f64; DOF], &Trig),
        terms: &TickTerms,
        task: &TaskState,
        task_acceleration: &[f64; DOF],
    ) -> Tick {
        let (speed, deepest) = (self.config.reach_speed, self.config.reach_depth);
        let depth = speed * (t - self.plan.end);
        let (floor, rate) = if depth < deepest {
            (-depth, -speed)
        } else {
            (-deepest, 0.0)
        };
        let law = Horizon::new(0.0, self.config.dt_min);
        let mut task_acceleration = *task_acceleration;
        task_acceleration[4] = law.law(task.position[4], task.velocity[4], floor, rate);
        let rhs: [f64; DOF] = core::array::from_fn(|i| task_acceleration[i] - terms.task_bias[i]);
        let mut lowered = *task;
        lowered.position[4] -= floor;
        lowered.velocity[4] -= rate;
        let mut tick = self.command_tick(state, terms, &lowered, task_acceleration, &rhs);
        tick.task = *task;
        tick
    }

    /// `tick` with its torques through [`Self::hand_over`].
    #[inline(never)]
    fn handed_over(&self, mut tick: Tick) -> Tick {
        tick.torques = self.hand_over(tick.torques);
        tick
    }

    /// The push-off hand-over ([`ControllerConfig::push_off_handover`]) on a tick's
    /// `torques`: the stance ankle's T₁ remembered for the next exchange, the swing ankle's T₆
    /// blended while a hand-over is under way ([`push_off_torque`]; ended when the trailing
    /// foot has lifted, after [`HANDOVER_TICKS`] ticks, or without foot loads).
    fn hand_over(&self, mut torques: [f64; DOF]) -> [f64; DOF] {
        self.last_ankle.set(torques[0]);
        let Some((push, left)) = self.push_off.get() else {
            return torques;
        };
        let swing = &mut torques[DOF - 1];
        match self
            .foot_loads
            .filter(|_| left > 0)
            .and_then(|loads| push_off_torque(push, *swing, loads))
        {
            Some(torque) => {
                *swing = torque;
                self.push_off.set(Some((push, left - 1)));
            }
            None => self.push_off.set(None),
        }
        torques
    }

    /// The drift guard's ZMP drift over the last tick, m (0 when off or unknown), at most 2 cm
    /// either way: the ZMP the last ω̇* has under `terms`, less the one it had.
    #[inline]
    fn drift(&self, terms: &TickTerms) -> f64 {
        if !self.config.drift_guard {
            return 0.0;
        }
        let Some((dw, then)) = self.last_zmp.get() else {
            return 0.0;
        };
        zmp(terms.zmp.moment_at(&dw), terms.zmp.vertical_at(&dw))
            .map_or(0.0, |now| (now - then).clamp(-0.02, 0.02))
    }

    /// The constraint block on the requested ω̇ `dw` (the swing foot's ÿ_a, θ̈6 of it
    /// `swing_acceleration`, if known); its active set kept for the next tick.
    fn constrained(
        &self,
        (q, w, foot): (&[f64; DOF], &[f64; DOF], [f64; 2]),
        swing_acceleration: Option<[f64; 2]>,
        terms: &TickTerms,
        task: &TaskState,
        footprint: [f64; 2],
        dw: &[f64; DOF],
    ) -> ConstrainedControl {
        let inputs = ConstraintInputs {
            q,
            w,
            terms,
            task,
            foot,
            footprint,
            stance_load: self.foot_loads.map(|[stance, other]| {
                let p = self.model.parameters();
                StanceLoad {
                    force: stance,
                    footprint: if other > 0.0 {
                        footprint
                    } else {
                        [p.footprint_min, p.footprint_max]
                    },
                }
            }),
            swing_acceleration,
        };
        let c = constrained_ctrl(&inputs, &self.constraints, dw, self.last_active.get());
        self.last_active.set(c.active);
        c
    }
}

/// The constraint block's result `c` as the ZMP block's, for the footprint `footprint` (m)
/// it kept.
#[inline(always)]
fn constrained_zmp(c: &ConstrainedControl, footprint: [f64; 2]) -> ZmpControl {
    // with no row violated ω̇* is the request and so is its ZMP (NaN: none)
    let out = if c.violated == 0 {
        c.requested_zmp
    } else {
        zmp(c.loads.moment, c.loads.vertical).unwrap_or(f64::NAN)
    };
    ZmpControl {
        dw: c.dw,
        zmp_requested: c.requested_zmp,
        zmp: out,
        vertical: c.loads.vertical,
        active: (c.violated != 0).then_some(Projection::Constrained),
        infeasible: c.infeasible || !(out >= footprint[0] - 1e-9 && out <= footprint[1] + 1e-9),
    }
}

/// The capture rule's state: the centre of mass of `model` at (`trig`, `w`) and the pelvis x
/// `pelvis` (m), relative to the stance ankle.
fn capture_state<M: BipedModel + ?Sized>(
    model: &M,
    trig: &Trig,
    w: &[f64; DOF],
    pelvis: f64,
) -> CaptureState {
    let cm = model.centre_of_mass(trig, w);
    CaptureState {
        cm: cm.position,
        cm_velocity: cm.velocity,
        pelvis,
        gravity: model.parameters().gravity,
    }
}
