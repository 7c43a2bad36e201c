//! The closed loop of Fig. 2 in simulation: the controller at its rate, the torques held over
//! the tick, the plant integrated by the Runge–Kutta–Nyström method in `substeps` steps per
//! tick, the legs exchanged at the end of every step, and the run ended as a [`Fall`] when the
//! robot would tip, lift off, collapse or the numbers stop being finite.
//!
//! The run streams its records to an [`Observer`] and keeps only bounded state (the
//! touch-downs), so memory does not grow with the duration; the summary's statistics are an
//! observer too ([`crate::Statistics`]), paid for by the callers that want them.

mod contact;
mod fall;
mod push;
mod record;
mod sensor;

pub use contact::{initial_state, measured};
pub use fall::{BodyPoint, Edge, Fall, Outcome};
pub use push::{Push, PushPoint};
pub use record::{FeetRecord, Observer, Record, Recorded};
pub use sensor::{ANGLE_FILTER, MAX_DELAY, RATE_FILTER, Sensor, SensorSettings};

use controller::{BipedModel, Controller, DOF, TaskSample, Tick, TickTerms, Trig, dot, sigma_min};

use crate::robot::ldlt::Ldlt;
use crate::robot::plant::{JointState, StanceReaction, rkn_step, rkn_step_from, stance_moment};
use crate::robot::touch_down::{TouchDown, touch_down};
use crate::scenario::{AIRBORNE_WAIT, PlantType, Scenario, TouchDownRule};

/// A touch-down, with its time and step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchDownEvent {
    /// Time, s.
    pub t: f64,
    /// The step that ended.
    pub step: usize,
    /// Height of the landing foot's lowest sole point just before impact, m.
    pub sole_height: f64,
    /// What happened.
    pub touch_down: TouchDown,
    /// The largest floor force on the landing foot in the 0.1 s after it landed, N (the
    /// contact plant; `None` on the rigid-foot plant, whose impact is an impulse).
    pub peak_force: Option<f64>,
}

/// A simulated run: how it ended and what the summary needs (bounded: one entry per step, not
/// per tick).
#[derive(Debug, Clone)]
pub struct Run {
    /// Every touch-down.
    pub touch_downs: Vec<TouchDownEvent>,
    /// How it ended.
    pub outcome: Outcome,
    /// Absolute floor x of the stance ankle for every step.
    pub stance_positions: Vec<f64>,
    /// Ticks simulated (records made).
    pub ticks: usize,
}

impl Run {
    /// A run begun with the stance ankle at floor x positions `stance` (the first step's).
    fn new(stance: Vec<f64>) -> Run {
        Run {
            touch_downs: Vec::new(),
            outcome: Outcome::Completed,
            stance_positions: stance,
            ticks: 0,
        }
    }
}

/// The plant's model terms at a tick's state: sin/cos of q, the terms and the factor of M
/// (`None`: not positive definite).
#[derive(Clone, Copy)]
struct PlantTerms<'a> {
    trig: &'a Trig,
    terms: &'a TickTerms,
    mass: Option<&'a Ldlt>,
}

/// The plant's ground reaction from one tick to the next: what the fall checks judge.
struct Ground {
    /// Smallest and largest ZMP x, m.
    zmp_range: [f64; 2],
    /// Smallest F_y, N.
    fy_min: f64,
}

impl Ground {
    /// From the stages' range and the tick's ZMP `zmp` (m): the tick's from the generated
    /// coefficients, the stages' from the foot balance (equal at the tick to rounding), so the
    /// range holds both.
    fn new(between: &StanceReaction, zmp: f64) -> Ground {
        Ground {
            zmp_range: between
                .zmp_range()
                .map_or([f64::NAN; 2], |[lo, hi]| [lo.min(zmp), hi.max(zmp)]),
            fy_min: between.vertical_min,
        }
    }
}

/// The plant's response to one tick's torques: its accelerations and ground reaction.
struct PlantTick {
    dw: [f64; DOF],
    zmp: f64,
    fy: f64,
    /// The pushes' total force [F_x, F_y] on the body, N: the stance foot carries the rest.
    external: [f64; 2],
}

/// Simulates `scenario` from its initial state on its plant type, streaming one [`Record`]
/// per tick to `observer`.
pub fn simulate(scenario: &Scenario, observer: &mut impl Observer) -> Run {
    match &scenario.plant_type {
        PlantType::RigidFoot => simulate_rigid(scenario, observer),
        PlantType::Contact(settings) => contact::simulate_contact(scenario, settings, observer),
    }
}

/// A plant's closed loop, tick by tick: what [`drive`] runs.
trait ClosedLoop {
    /// One controller tick at `t` (`last`: the run's last, not integrated past).
    fn tick(&mut self, t: f64, last: bool, observer: &mut impl Observer) -> Result<(), Fall>;
    /// The joint state the controller measures now.
    fn joint_state(&self) -> JointState;
    /// The run, ended with `outcome`.
    fn into_run(self, outcome: Outcome) -> Run;
}

/// Runs `sim` over `scenario`'s ticks until its duration or a fall, reporting progress.
fn drive(scenario: &Scenario, mut sim: impl ClosedLoop, observer: &mut impl Observer) -> Run {
    let ticks = scenario.ticks();
    let mut outcome = Outcome::Completed;
    for k in 0..=ticks {
        let t = k as f64 / scenario.rate;
        if k % 500 == 0 {
            observer.progress(k as f64 / ticks.max(1) as f64);
        }
        if let Err(fall) = sim.tick(t, k == ticks, observer) {
            outcome = Outcome::Fell {
                t,
                fall,
                state: sim.joint_state(),
            };
            break;
        }
    }
    observer.progress(1.0);
    sim.into_run(outcome)
}

/// The run on the rigid-foot plant.
fn simulate_rigid(scenario: &Scenario, observer: &mut impl Observer) -> Run {
    drive(scenario, Simulation::new(scenario), observer)
}

impl ClosedLoop for Simulation<'_> {
    fn tick(&mut self, t: f64, last: bool, observer: &mut impl Observer) -> Result<(), Fall> {
        Simulation::tick(self, t, last, observer)
    }
    fn joint_state(&self) -> JointState {
        self.state
    }
    fn into_run(self, outcome: Outcome) -> Run {
        Run {
            outcome,
            ..self.run
        }
    }
}

/// The state of a run between ticks.
struct Simulation<'s> {
    scenario: &'s Scenario,
    controller: Controller<'static, dyn BipedModel>,
    state: JointState,
    stance: u8,
    stance_x: f64,
    phase: usize,
    /// What the run gives back, filled as it goes (its outcome set at the end).
    run: Run,
    /// Models generated from the same file have the same functions: one evaluation serves both.
    same_model: bool,
    /// The sensors, unless the controller sees the state as it is.
    sensor: Option<Sensor>,
    /// The stance foot's vertical reaction over the last tick, N (its force sensor, with
    /// `sensor.foot_force`); none before the first tick and after a leg exchange.
    foot_load: Option<f64>,
}

impl<'s> Simulation<'s> {
    fn new(scenario: &'s Scenario) -> Simulation<'s> {
        Simulation {
            scenario,
            controller: Controller::new(
                scenario.model,
                scenario.controller,
                scenario.task_at(0.0),
                0.0,
            ),
            state: JointState {
                q: scenario.initial,
                w: scenario.initial_rates,
            },
            stance: 0,
            stance_x: 0.0,
            phase: 0,
            run: Run::new(vec![0.0]),
            // one generated model (a perturbed plant's masses differ from its file's)
            same_model: scenario.model.parameters() == scenario.plant.parameters(),
            sensor: (!scenario.sensor.is_perfect())
                .then(|| Sensor::new(scenario.sensor, 1.0 / scenario.rate)),
            foot_load: None,
        }
    }

    /// One controller tick at `t`: leg exchange if due, controller, plant reaction, record,
    /// fall checks, and (unless `last`) the plant integrated to the next tick.
    fn tick(&mut self, t: f64, last: bool, observer: &mut impl Observer) -> Result<(), Fall> {
        self.controller.set_task(self.scenario.task_at(t));
        let due = match &self.scenario.tracking {
            // along a reference the stance changes when the reference's does
            Some(tracking) => tracking.reference.change_due(
                self.controller.plan().index,
                t,
                0.5 / self.scenario.rate,
            ),
            None => {
                self.controller.step_due(t)
                    && landing(
                        self.scenario.plant,
                        &self.state,
                        (t, self.controller.plan().end, 1.0 / self.scenario.rate),
                        &self.scenario.touch_down,
                    )
            }
        };
        if due {
            self.exchange_legs(t)?;
            self.foot_load = None;
        }
        if self.scenario.sensor.foot_force {
            // the welded foot's load cell: single support, the other foot carries nothing
            self.controller
                .set_foot_loads(self.foot_load.map(|f| [f, 0.0]));
        }
        // built in place (a returned struct of the terms and the factor was a 1 kB copy)
        let trig = Trig::new(&self.state.q);
        let mut terms = self.scenario.plant.tick_terms(&trig, &self.state.w);
        // factorised before the controller runs: independent of the torques, so the processor
        // overlaps the two
        let mass = Ldlt::new(&terms.mass);
        let sensed = self.sensor.as_mut().map(|sensor| {
            let (angle, rate) = (with_foot(&self.state.q), with_foot(&self.state.w));
            sensor.measure(self.stance, &angle, &rate)
        });
        let mut reference = None;
        let mut tick = control_measured(
            self.scenario,
            &mut self.controller,
            t,
            sensed.as_ref().map(|(q, w)| (q, w)),
            (&self.state.q, &self.state.w, &trig),
            self.same_model.then_some(&mut terms),
            &mut reference,
        );
        let plant = PlantTerms {
            trig: &trig,
            terms: &terms,
            mass: mass.as_ref(),
        };
        if !controller::all_finite(&tick.torques) {
            return Err(Fall::NonFiniteTorques);
        }
        let asked = tick.torques;
        if self.scenario.saturate_torques {
            saturate(&mut tick.torques, self.scenario.plant);
        }
        if let (Some(sensor), Some((q, _))) = (self.sensor.as_mut(), sensed.as_ref()) {
            report_applied(self.scenario, sensor, q, &tick, &asked);
        }
        // a push adds its generalized force to the torques' (held over the tick like them)
        let push = push::pushes_on_joints(
            &self.scenario.pushes,
            t,
            self.scenario.plant.parameters(),
            &self.state.q,
        );
        let applied = push.map_or(tick.torques, |(q, _)| {
            core::array::from_fn(|k| tick.torques[k] + q[k])
        });
        let response = self.plant_reaction(&plant, &applied, &tick.torques, push)?;
        self.foot_load = Some(response.fy);
        // the ground reaction from this tick to the next, the tick's own included
        let mut between = StanceReaction::new(stance_moment(self.scenario.plant, tick.torques[0]));
        between.include(response.fy);
        let next = if last {
            self.state
        } else {
            self.integrate(&plant, &response, &applied, &mut between)?
        };
        let ground = Ground::new(&between, response.zmp);
        self.run.ticks += 1;
        if observer.wants_records() {
            let mut record = self.record(t, &plant, &response, &tick, &ground);
            record.reference = reference;
            observer.record(&record);
        }
        self.check_fall(&ground, terms.task[1])?;
        self.state = next;
        Ok(())
    }

    /// The plant's accelerations and ground reaction under the generalized forces `applied`
    /// (the joint torques `torques` and the pushes `push`: their generalized force and total
    /// force): the robot's own ZMP (the plant may differ from the controller's model). A push
    /// takes its share of the vertical load off the stance foot; the foot's moment about O is
    /// its own balance (ankle torque and weight), so the ZMP is M_O over the foot's F_y.
    /// Always inlined into the tick (benches/README.md).
    #[inline(always)]
    fn plant_reaction(
        &self,
        plant: &PlantTerms,
        applied: &[f64; DOF],
        torques: &[f64; DOF],
        push: Option<([f64; DOF], [f64; 2])>,
    ) -> Result<PlantTick, Fall> {
        let terms = plant.terms;
        let force: [f64; DOF] = core::array::from_fn(|i| terms.forces[i] + applied[i]);
        let dw = plant
            .mass
            .and_then(|m| m.solve(&force))
            .ok_or(Fall::Diverged)?;
        Ok(match push {
            None => PlantTick {
                fy: terms.zmp.vertical_at(&dw),
                zmp: terms.zmp.zmp_at(&dw).unwrap_or(f64::NAN),
                dw,
                external: [0.0; 2],
            },
            Some((_, external)) => {
                let fy = terms.zmp.vertical_at(&dw) - external[1];
                let moment = stance_moment(self.scenario.plant, torques[0]);
                PlantTick {
                    fy,
                    zmp: controller::zmp(moment, fy).unwrap_or(f64::NAN),
                    dw,
                    external,
                }
            }
        })
    }

    /// The plant integrated over one tick with the torques held; the ground reaction of its
    /// integrator stages added to `reaction`.
    fn integrate(
        &self,
        plant: &PlantTerms,
        response: &PlantTick,
        torques: &[f64; DOF],
        reaction: &mut StanceReaction,
    ) -> Result<JointState, Fall> {
        let s = self.scenario;
        let h = 1.0 / (s.rate * s.substeps as f64);
        // the first substep starts from this tick's state, whose accelerations are known
        let (mut next, first) =
            rkn_step_from(s.plant, &self.state, plant.trig, torques, h, &response.dw)
                .ok_or(Fall::Diverged)?;
        // the stages' F_y is the whole body's; a push carries its share
        let pushed = |mut r: StanceReaction| {
            r.vertical_min -= response.external[1];
            r.vertical_max -= response.external[1];
            r
        };
        *reaction = reaction.merge(pushed(first));
        for _ in 1..s.substeps {
            let (state, stages) = rkn_step(s.plant, &next, torques, h).ok_or(Fall::Diverged)?;
            next = state;
            *reaction = reaction.merge(pushed(stages));
        }
        Ok(next)
    }

    /// The touch-down: impact map, legs relabelled, the next step begun.
    fn exchange_legs(&mut self, t: f64) -> Result<(), Fall> {
        let plant = self.scenario.plant;
        let sole_height = swing_sole(plant, &Trig::new(&self.state.q));
        let td = touch_down(plant, &self.state).ok_or(Fall::SingularContact)?;
        self.run.touch_downs.push(TouchDownEvent {
            t,
            step: self.controller.plan().index,
            sole_height,
            touch_down: td,
            peak_force: None,
        });
        self.state = td.state;
        self.stance ^= 1;
        self.stance_x += td.ankle[0];
        self.run.stance_positions.push(self.stance_x);
        self.phase = self.scenario.phase_at(t);
        self.controller.begin_step(t);
        Ok(())
    }

    fn record(
        &self,
        t: f64,
        plant: &PlantTerms,
        response: &PlantTick,
        tick: &Tick,
        ground: &Ground,
    ) -> Record {
        let p = self.scenario.plant;
        let fp = p.parameters();
        let w = &self.state.w;
        let com = p.centre_of_mass(plant.trig, w);
        // the plant's geometry, not the controller's (they differ under model error)
        let task = record::task_sample(plant.terms, w, &tick.task_acceleration);
        // ½ ωᵀ M ω + g m y_cm: the generated `energy`, from terms already at hand (the identity
        // is tested in tests/walk.rs)
        let energy = 0.5 * quadratic_form(&plant.terms.mass, w)
            + fp.gravity * fp.total_mass * com.position[1];
        Record {
            t,
            step: self.controller.plan().index,
            phase: self.phase,
            planned_speed: self.controller.plan().task.speed,
            capture_step: self.controller.plan().capture.is_some(),
            mass_scale: self.controller.mass_scale(),
            stance: self.stance,
            stance_x: self.stance_x,
            stance_since: self.run.touch_downs.last().map_or(0.0, |d| d.t),
            q: self.state.q,
            w: *w,
            torques: tick.torques,
            zmp_x: response.zmp,
            zmp_range: ground.zmp_range,
            fy: response.fy,
            fy_min: ground.fy_min,
            cm: [com.position[0], com.position[1], com.velocity[0]],
            pelvis: [task.position[0], task.position[1], task.velocity[0]],
            trunk_angle: task.position[2],
            foot: [task.position[3], task.position[4]],
            foot_velocity: [task.velocity[3], task.velocity[4]],
            swing_sole: swing_sole(p, plant.trig),
            fx: plant.terms.zmp.horizontal_at(&response.dw) - response.external[0],
            active_rows: tick.constraints.active,
            requested: tick.requested,
            relaxed: tick.constraints.relaxed,
            knee_offset: knee_offsets(p, plant.trig),
            projection: tick.zmp.active.map_or(0, controller::Projection::code),
            ik_damped: tick.ik_damped,
            sigma_min: sigma_min(&tick.leg_blocks),
            energy,
            feet: rigid_feet(
                [fp.footprint_min, fp.footprint_max],
                [
                    plant.terms.zmp.horizontal_at(&response.dw) - response.external[0],
                    response.fy,
                ],
                response.zmp,
                &p.body_points(plant.trig),
                self.stance_x,
            ),
            task,
            reference: None,
            requested_zmp: Some(tick.zmp.zmp_requested).filter(|x| x.is_finite()),
            deviation: record::deviation(plant.terms, tick),
        }
    }

    /// The physical ends of a run: lift-off, tipping (the ZMP between ticks included) and
    /// collapse (the pelvis at height `pelvis_y`, m).
    fn check_fall(&self, r: &Ground, pelvis_y: f64) -> Result<(), Fall> {
        let fp = self.scenario.plant.parameters();
        if !(r.fy_min > 0.0) {
            return Err(Fall::LiftOff { vertical: r.fy_min });
        }
        if !self.scenario.assume_no_tipping {
            let tol = 1e-6;
            let footprint = [fp.footprint_min, fp.footprint_max];
            let over = if r.zmp_range[0] < footprint[0] - tol {
                Some((Edge::Heel, r.zmp_range[0]))
            } else if r.zmp_range[1] > footprint[1] + tol {
                Some((Edge::Toe, r.zmp_range[1]))
            } else {
                None
            };
            if let Some((edge, zmp)) = over {
                return Err(Fall::Tipping {
                    edge,
                    zmp,
                    footprint,
                });
            }
        }
        if pelvis_y < 0.4 * fp.leg_length() {
            return Err(Fall::Collapse {
                pelvis_height: pelvis_y,
            });
        }
        Ok(())
    }
}

/// [`control`] on what the controller sees: the sensor's measurement `sensed` (q, ω) if there
/// is a sensor, else the plant's state `(q, ω, trig)`; the controller's model terms at it — the
/// plant's own `plant_terms` when the plant is the controller's model and nothing is sensed.
fn control_measured(
    scenario: &Scenario,
    controller: &mut Controller<'static, dyn BipedModel>,
    t: f64,
    sensed: Option<(&[f64; DOF], &[f64; DOF])>,
    (q, w, trig): (&[f64; DOF], &[f64; DOF], &Trig),
    plant_terms: Option<&mut TickTerms>,
    reference: &mut Option<TaskSample>,
) -> Tick {
    match (sensed, plant_terms) {
        (None, Some(terms)) => control(scenario, controller, t, (q, w), (trig, terms), reference),
        (sensed, _) => {
            // the controller's model at the measured state, or at the plant's
            let trig = sensed.map_or(*trig, |(q, _)| Trig::new(q));
            let (q, w) = sensed.unwrap_or((q, w));
            let mut model = scenario.model.tick_terms(&trig, w);
            let terms = (&trig, &mut model);
            control(scenario, controller, t, (q, w), terms, reference)
        }
    }
}

/// The controller's tick at `t` on the measured state (q, ω) with the controller's model
/// terms there: the walk's, or along the scenario's reference (then the reference followed is
/// written to `reference`: the tick is returned alone, see benches/README.md).
fn control(
    scenario: &Scenario,
    controller: &mut Controller<'static, dyn BipedModel>,
    t: f64,
    (q, w): (&[f64; DOF], &[f64; DOF]),
    (trig, terms): (&Trig, &mut TickTerms),
    reference: &mut Option<TaskSample>,
) -> Tick {
    match &scenario.tracking {
        None => {
            controller.replan_capture_with_terms(t, trig, terms, w);
            controller.tick_with_terms_mut(t, q, trig, terms, w)
        }
        Some(tracking) => {
            let r = tracking.reference.sample(controller.plan().index, t);
            *reference = Some(r);
            controller.track_with_terms(t, q, trig, terms, w, &r, tracking.horizon)
        }
    }
}

/// The bodies' absolute angles (or rates) θ0..θ6 of fixed-stance joint angles (rates) `q`:
/// the welded stance foot's 0 first.
fn with_foot(q: &[f64; DOF]) -> [f64; DOF + 1] {
    let a = controller::absolute(q);
    core::array::from_fn(|k| if k == 0 { 0.0 } else { a[k - 1] })
}

/// The controller's delay predictor and rate filter (in `sensor`) told what the tick asked for,
/// `asked` (N m), and what the robot applies, `tick.torques` (saturated): their difference is
/// answered by the controller's model at the measured angles `q`. The push-off hand-over's
/// change of T₆ is not a difference here: it acts while the trailing foot is on the floor,
/// where the floor, not the single-support model, takes it up (with it counted,
/// contact_landing.toml's delayed runs fell more often: README, "Robustness").
fn report_applied(
    scenario: &Scenario,
    sensor: &mut Sensor,
    q: &[f64; DOF],
    tick: &Tick,
    asked: &[f64; DOF],
) {
    let change: [f64; DOF] = core::array::from_fn(|k| tick.torques[k] - asked[k]);
    sensor.applied(&tick.zmp.dw, &change, || {
        scenario.model.mass_matrix(&Trig::new(q))
    });
}

/// The robot's actuators: each torque clipped to the plant model's T_max,i (what the
/// constraint block keeps unless it has to give the torque rows up, `Record::relaxed`).
fn saturate(torques: &mut [f64; DOF], plant: &dyn BipedModel) {
    let limits = &plant.parameters().limits;
    for (k, t) in torques.iter_mut().enumerate() {
        let max = limits.joint(k).torque;
        if max > 0.0 {
            *t = t.clamp(-max, max);
        }
    }
}

/// The rigid-foot plant's feet: the stance foot's ground reaction `force` [F_x, F_y] (N) at
/// the ZMP `zmp` (m) as the two forces at its heel and toe (`footprint`, m) with the same
/// resultant and moment; the swing foot's heel and toe where `points` put them, all relative
/// to the stance ankle at floor x `ankle`.
fn rigid_feet(
    footprint: [f64; 2],
    force: [f64; 2],
    zmp: f64,
    points: &[[f64; 2]; 8],
    ankle: f64,
) -> FeetRecord {
    let [heel, toe] = footprint;
    let share = ((toe - zmp) / (toe - heel)).clamp(0.0, 1.0);
    let share = if share.is_finite() { share } else { 0.5 };
    FeetRecord {
        force: [
            [share * force[0], share * force[1]],
            [(1.0 - share) * force[0], (1.0 - share) * force[1]],
            [0.0; 2],
            [0.0; 2],
        ],
        position: [
            [ankle + heel, 0.0],
            [ankle + toe, 0.0],
            [ankle + points[5][0], points[5][1]],
            [ankle + points[6][0], points[6][1]],
        ],
        floor: [0.0; 4],
        ankle_height: 0.0,
        foot_angle: 0.0,
        slip: 0.0,
    }
}

/// The knees' distances in front of their ankle–hip lines, m (stance, swing), from the plant's
/// body points: positive for a knee bent forward, negative past straight.
fn knee_offsets(model: &(impl BipedModel + ?Sized), trig: &Trig) -> [f64; 2] {
    let points = model.body_points(trig);
    let (stance_knee, hip, swing_knee, swing_ankle) = (points[0], points[1], points[3], points[4]);
    let offset = |ankle: [f64; 2], knee: [f64; 2]| {
        let (ax, ay) = (hip[0] - ankle[0], hip[1] - ankle[1]);
        let (kx, ky) = (knee[0] - ankle[0], knee[1] - ankle[1]);
        // −(a × k)/|a|: + when the knee lies on the forward side of the ankle→hip line
        -(ax * ky - ay * kx) / (ax * ax + ay * ay).sqrt()
    };
    [
        offset([0.0, 0.0], stance_knee),
        offset(swing_ankle, swing_knee),
    ]
}

/// Height of the swing foot's lowest sole point (heel or toe), m above the floor.
fn swing_sole(model: &(impl BipedModel + ?Sized), trig: &Trig) -> f64 {
    let points = model.body_points(trig);
    points[5][1].min(points[6][1])
}

/// Whether the due swing foot lands now, at the tick `t` of a step planned to end at `end`, the
/// next tick `period` s away (see [`TouchDownRule`]): on the floor, if slow or if the next tick
/// would be later than the rule allows.
fn landing(
    model: &(impl BipedModel + ?Sized),
    state: &JointState,
    (t, end, period): (f64, f64, f64),
    rule: &TouchDownRule,
) -> bool {
    let trig = Trig::new(&state.q);
    if swing_sole(model, &trig) > rule.height {
        return t - end + period > rule.max_delay + AIRBORNE_WAIT;
    }
    if t - end + period > rule.max_delay {
        return true;
    }
    let j = model.task_jacobian(&trig);
    let vx = dot(&j[3], &state.w);
    let vy = dot(&j[4], &state.w);
    vx.hypot(vy) < rule.speed
}

/// ωᵀ M ω for the symmetric M.
#[inline]
fn quadratic_form(m: &[[f64; DOF]; DOF], w: &[f64; DOF]) -> f64 {
    let mut s = 0.0;
    for i in 0..DOF {
        let mut row = 0.5 * m[i][i] * w[i];
        for j in i + 1..DOF {
            row += m[i][j] * w[j];
        }
        s += 2.0 * row * w[i];
    }
    s
}
