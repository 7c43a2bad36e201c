//! The closed loop of Fig. 2 on the contact plant: the free biped ([`FloatingPlant`]) whose
//! heels and toes touch a compliant floor. The controller sees what a robot measures — joint
//! angles and rates, and the stance foot's angle to the floor (an IMU and leg kinematics), so
//! its q1 is the shank's angle to the floor whatever the foot does (with the scenario's sensor
//! noise and delay) — and its torques, clipped to the actuators' limits (the model's T_max,
//! `saturate_torques`), are held over the tick while the plant takes semi-implicit steps. Nothing is put anywhere: the legs
//! are exchanged when the swing foot's floor force exceeds the scenario's threshold (the
//! touch-down's impact is the contact's own), by re-rooting the coordinates at the landing
//! foot; the ground reaction is the contact forces' centre of pressure at every integrator
//! step; falls are the physical events of [`Fall`]: the stance foot tipped or slipped, no foot
//! on the floor, a body point on the floor.

use controller::{BipedModel, Controller, DOF, Tick, TickTerms, Trig, sigma_min};

use super::{
    BodyPoint, Edge, Fall, FeetRecord, Observer, Outcome, Record, Run, TouchDownEvent, knee_offsets,
};
use crate::robot::floating::{CONTACT_POINTS, Contact, FloatingPlant, FloatingState};
use crate::robot::plant::JointState;
use crate::robot::touch_down::TouchDown;
use crate::scenario::{ContactPlant, Scenario};

/// How long after a touch-down the landing foot's force counts as the impact's, s.
const IMPACT_WINDOW: f64 = 0.1;

/// Simulates `scenario` on the contact plant `settings`, streaming one [`Record`] per tick.
pub(super) fn simulate_contact<'s>(
    scenario: &'s Scenario,
    settings: &'s ContactPlant,
    observer: &mut impl Observer,
) -> Run {
    super::drive(
        scenario,
        ContactSimulation::new(scenario, settings),
        observer,
    )
}

impl super::ClosedLoop for ContactSimulation<'_> {
    fn tick(&mut self, t: f64, last: bool, observer: &mut impl Observer) -> Result<(), Fall> {
        ContactSimulation::tick(self, t, last, observer)
    }
    fn joint_state(&self) -> JointState {
        let (q, w) = measured(&self.state);
        JointState { q, w }
    }
    fn into_run(self, outcome: Outcome) -> Run {
        Run {
            outcome,
            ..self.run
        }
    }
}

/// The joint angles and rates the controller measures: q1 the shank's angle to the floor
/// (θ1), q_k = θ_k − θ_(k−1) for the others (encoders).
pub fn measured(s: &FloatingState) -> ([f64; DOF], [f64; DOF]) {
    let (mut q, mut w) = s.joints();
    q[0] += s.x[2];
    w[0] += s.u[2];
    (q, w)
}

/// The start state of a scenario on the contact plant: its standing pose with the feet level,
/// each of the four points sunk to the depth that carries a quarter of the weight at rest.
pub fn initial_state(scenario: &Scenario, settings: &ContactPlant) -> FloatingState {
    let p = scenario.plant.parameters();
    let depth = settings.law.static_depth(0.25 * p.total_mass * p.gravity);
    let floor = settings.floor.height(0.0);
    FloatingState::from_joints(
        &scenario.initial,
        &scenario.initial_rates,
        [0.0, floor - depth],
    )
}

/// The contact from one tick to the next, every integrator step: what the fall checks and
/// the record need.
struct Window {
    /// Smallest and largest centre of pressure, m relative to the stance ankle.
    cop: [f64; 2],
    /// Smallest total vertical force, N.
    fy_min: f64,
    /// Largest vertical force on the stance foot, N.
    stance_max: f64,
    /// Whether some step had no point on the floor.
    airborne: bool,
}

impl Window {
    fn new() -> Window {
        Window {
            cop: [f64::INFINITY, f64::NEG_INFINITY],
            fy_min: f64::INFINITY,
            stance_max: 0.0,
            airborne: false,
        }
    }

    /// Adds the contact `c` of a state whose stance ankle is at `ankle_x` (m, floor frame).
    fn include(&mut self, c: &Contact, ankle_x: f64) {
        let fy: f64 = c.force.iter().map(|f| f[1]).sum();
        self.fy_min = self.fy_min.min(fy);
        self.stance_max = self.stance_max.max(c.force[0][1] + c.force[1][1]);
        match c.centre_of_pressure() {
            Some(x) => {
                self.cop = [self.cop[0].min(x - ankle_x), self.cop[1].max(x - ankle_x)];
            }
            None => self.airborne = true,
        }
    }
}

/// The state of a contact run between ticks.
struct ContactSimulation<'s> {
    scenario: &'s Scenario,
    settings: ContactPlant,
    plant: FloatingPlant<'s>,
    controller: Controller<'static, dyn BipedModel>,
    state: FloatingState,
    stance: u8,
    phase: usize,
    substeps: u32,
    /// The stance foot's heel and toe x when it landed, m.
    landed_at: [f64; 2],
    /// Whether the swing foot has been off the floor since its step began.
    swing_lifted: bool,
    /// Time without any point on the floor, s.
    flight: f64,
    /// Until when the landing foot's force counts as the last touch-down's, s.
    impact_until: f64,
    /// What the run gives back, filled as it goes (its outcome set at the end).
    run: Run,
    same_model: bool,
    /// The sensors, unless the controller sees the state as it is.
    sensor: Option<super::Sensor>,
}

impl<'s> ContactSimulation<'s> {
    fn new(scenario: &'s Scenario, settings: &'s ContactPlant) -> ContactSimulation<'s> {
        let plant = FloatingPlant::new(scenario.plant, settings.law).on_floor(&settings.floor);
        let state = initial_state(scenario, settings);
        let c = plant.contact(&state);
        ContactSimulation {
            scenario,
            settings: *settings,
            plant,
            controller: Controller::new(
                scenario.model,
                scenario.controller,
                scenario.task_at(0.0),
                0.0,
            ),
            state,
            stance: 0,
            phase: 0,
            substeps: settings.substeps(scenario.rate),
            landed_at: [c.position[0][0], c.position[1][0]],
            swing_lifted: false,
            flight: 0.0,
            impact_until: f64::NEG_INFINITY,
            run: Run::new(vec![state.x[0]]),
            // one generated model (a perturbed plant's masses differ from its file's)
            same_model: scenario.model.parameters() == scenario.plant.parameters(),
            sensor: (!scenario.sensor.is_perfect())
                .then(|| super::Sensor::new(scenario.sensor, 1.0 / scenario.rate)),
        }
    }

    /// One controller tick at `t`: touch-down if the swing foot landed, controller on the
    /// measured state, the plant integrated to the next tick (unless `last`), record, falls.
    fn tick(&mut self, t: f64, last: bool, observer: &mut impl Observer) -> Result<(), Fall> {
        self.controller.set_task(self.scenario.task_at(t));
        let mut contact = self.plant.contact(&self.state);
        if self.landing(t, &contact) {
            self.exchange_legs(t, &contact);
            contact = self.plant.contact(&self.state);
        }
        if self.scenario.sensor.foot_force {
            let [stance, other] = contact.foot_forces();
            self.controller.set_foot_loads(Some([stance[1], other[1]]));
        }
        let (q, w) = measured(&self.state);
        let trig = Trig::new(&q);
        let mut terms = self.scenario.plant.tick_terms(&trig, &w);
        let sensed = self.sensor.as_mut().map(|sensor| {
            let angle: [f64; DOF + 1] = core::array::from_fn(|k| self.state.x[2 + k]);
            let rate: [f64; DOF + 1] = core::array::from_fn(|k| self.state.u[2 + k]);
            sensor.measure(self.stance, &angle, &rate)
        });
        let mut reference = None;
        let mut tick = super::control_measured(
            self.scenario,
            &mut self.controller,
            t,
            sensed.as_ref().map(|(q, w)| (q, w)),
            (&q, &w, &trig),
            self.same_model.then_some(&mut terms),
            &mut reference,
        );
        if !controller::all_finite(&tick.torques) {
            return Err(Fall::NonFiniteTorques);
        }
        let asked = tick.torques;
        if self.scenario.saturate_torques {
            super::saturate(&mut tick.torques, self.scenario.plant);
        }
        if let (Some(sensor), Some((q, _))) = (self.sensor.as_mut(), sensed.as_ref()) {
            super::report_applied(self.scenario, sensor, q, &tick, &asked);
        }
        let mut window = Window::new();
        window.include(&contact, self.state.x[0]);
        let next = if last {
            self.state
        } else {
            self.integrate(t, &tick.torques, &mut window)?
        };
        self.flight = if window.airborne {
            self.flight + 1.0 / self.scenario.rate
        } else {
            0.0
        };
        if t <= self.impact_until
            && let Some(td) = self.run.touch_downs.last_mut()
        {
            td.peak_force = td.peak_force.map(|f| f.max(window.stance_max));
        }
        let feet = self.feet(&contact);
        self.run.ticks += 1;
        if observer.wants_records() {
            let view = View {
                trig: &trig,
                terms: &terms,
                contact: &contact,
                feet,
                window: &window,
            };
            let mut record = self.record(t, &view, &w, &tick);
            record.reference = reference;
            observer.record(&record);
        }
        self.check_fall((&trig, &w), &terms, &contact, &feet)?;
        self.state = next;
        Ok(())
    }

    /// The plant over one tick with `torques` held; the contact of every step in `window`.
    fn integrate(
        &self,
        t: f64,
        torques: &[f64; DOF],
        window: &mut Window,
    ) -> Result<FloatingState, Fall> {
        let h = 1.0 / (self.scenario.rate * self.substeps as f64);
        let plant = self.plant.with_external(self.pushes_at(t));
        let mut s = self.state;
        for k in 0..self.substeps {
            let (next, c) = plant
                .step_semi_implicit(&s, torques, h)
                .ok_or(Fall::Diverged)?;
            if k > 0 {
                window.include(&c, s.x[0]);
            }
            s = next;
        }
        Ok(s)
    }

    /// The generalized force of the pushes acting at `t` on the floating coordinates, held
    /// over the tick: their force on x_O, y_O and their moments on the stance leg's and the
    /// trunk's angles.
    fn pushes_at(&self, t: f64) -> [f64; controller::FLOATING_DOF] {
        let mut q = [0.0; controller::FLOATING_DOF];
        let p = self.scenario.plant.parameters();
        for push in self.scenario.pushes.iter().filter(|x| x.acts(t)) {
            let on = push.on_angles(p, [self.state.x[3], self.state.x[4], self.state.x[5]]);
            q[0] += push.force[0];
            q[1] += push.force[1];
            for k in 0..3 {
                q[3 + k] += on[k];
            }
        }
        q
    }

    /// Whether the swing foot has landed: its floor force is above the threshold, and either
    /// it was lifted and half the step has passed (a scuff just after lift-off is no landing)
    /// or the step's planned end has come (a foot that slid along the floor lands there);
    /// along a reference, also any floor force once the reference's stance has changed.
    fn landing(&mut self, t: f64, c: &Contact) -> bool {
        let load = c.force[2][1] + c.force[3][1];
        if load == 0.0 {
            self.swing_lifted = true;
        }
        let (start, end, standing) = self.step_window();
        // along a reference, a foot that touches the floor once the reference's stance has
        // changed lands however lightly (it follows the reference onto the floor, it is not
        // driven into it as the gait's foot is)
        if self.scenario.tracking.is_some() && !standing && load > 0.0 && t >= end - 1e-9 {
            return true;
        }
        if standing || load <= self.settings.touch_down_force {
            return false;
        }
        let half = start + 0.5 * (end - start);
        (self.swing_lifted && t >= half) || t >= end - 1e-9
    }

    /// The current step's start and planned end (s) and whether the biped stands: the gait's
    /// plan, or along a reference its stance's window (to the next stance's first sample).
    fn step_window(&self) -> (f64, f64, bool) {
        let plan = self.controller.plan();
        match &self.scenario.tracking {
            None => (plan.start, plan.end, plan.standing),
            Some(tracking) => {
                let r = &tracking.reference;
                let (start, _) = r.window(plan.index);
                match r.changes().get(plan.index) {
                    Some(change) => (start, change.t, false),
                    None => (start, f64::INFINITY, true),
                }
            }
        }
    }

    /// The touch-down: the coordinates re-rooted at the landing foot, the next step begun.
    fn exchange_legs(&mut self, t: f64, c: &Contact) {
        let old = self.state;
        self.state = old.rerooted(self.scenario.plant);
        let s = &self.state;
        let (q, w) = measured(s);
        self.run.touch_downs.push(TouchDownEvent {
            t,
            step: self.controller.plan().index,
            sole_height: c.height(2).min(c.height(3)),
            touch_down: TouchDown {
                state: JointState { q, w },
                ankle: [s.x[0] - old.x[0], s.x[1] - old.x[1]],
                foot_angle: s.x[2],
                ankle_velocity: [s.u[0], s.u[1]],
                foot_rate: s.u[2],
                energy_loss: 0.0,
            },
            peak_force: Some(c.force[2][1] + c.force[3][1]),
        });
        self.impact_until = t + IMPACT_WINDOW;
        self.stance ^= 1;
        self.run.stance_positions.push(s.x[0]);
        let now = self.plant.contact(s);
        self.landed_at = [now.position[0][0], now.position[1][0]];
        self.swing_lifted = false;
        // the gait keeps its clock: a foot that lands early (on a compliant floor the landing
        // foot touches the surface before the stance ankle's level) begins the next step at
        // the planned end, a late one when it lands
        let start = match self.scenario.tracking {
            None => t.max(self.controller.plan().end),
            Some(_) => t,
        };
        // the step is planned with the task (and phase) of its start, not of the landing's
        // instant
        self.phase = self.scenario.phase_at(start);
        self.controller.set_task(self.scenario.task_at(start));
        self.controller.begin_step(start);
    }

    /// The feet's record of contact `c` at the current state.
    fn feet(&self, c: &Contact) -> FeetRecord {
        let slip = (c.position[0][0] - self.landed_at[0])
            .abs()
            .min((c.position[1][0] - self.landed_at[1]).abs());
        FeetRecord {
            force: c.force,
            position: c.position,
            floor: c.floor,
            ankle_height: self.state.x[1],
            foot_angle: self.state.x[2],
            slip,
        }
    }

    fn record(&self, t: f64, v: &View, w: &[f64; DOF], tick: &Tick) -> Record {
        let p = self.scenario.plant;
        let s = &self.state;
        let com = p.centre_of_mass(v.trig, w);
        let fy: f64 = v.contact.force.iter().map(|f| f[1]).sum();
        let fx: f64 = v.contact.force.iter().map(|f| f[0]).sum();
        let cop = v
            .contact
            .centre_of_pressure()
            .map_or(f64::NAN, |x| x - s.x[0]);
        let task = super::record::task_sample(v.terms, w, &tick.task_acceleration);
        Record {
            t,
            step: self.controller.plan().index,
            phase: self.phase,
            planned_speed: self.controller.plan().task.speed,
            capture_step: self.controller.plan().capture.is_some(),
            mass_scale: self.controller.mass_scale(),
            stance: self.stance,
            stance_x: s.x[0],
            stance_since: self.run.touch_downs.last().map_or(0.0, |d| d.t),
            q: measured(s).0,
            w: *w,
            torques: tick.torques,
            zmp_x: cop,
            zmp_range: v.window.cop,
            fy,
            fy_min: v.window.fy_min,
            cm: [com.position[0], com.position[1], com.velocity[0]],
            pelvis: [task.position[0], task.position[1], task.velocity[0]],
            trunk_angle: task.position[2],
            foot: [task.position[3], task.position[4]],
            foot_velocity: [task.velocity[3], task.velocity[4]],
            swing_sole: v.feet.lowest()[1],
            projection: tick.zmp.active.map_or(0, controller::Projection::code),
            ik_damped: tick.ik_damped,
            sigma_min: sigma_min(&tick.leg_blocks),
            energy: self.energy(com.position[1]),
            fx,
            active_rows: tick.constraints.active,
            relaxed: tick.constraints.relaxed,
            requested: tick.requested,
            knee_offset: knee_offsets(p, v.trig),
            feet: v.feet,
            task,
            reference: None,
            requested_zmp: Some(tick.zmp.zmp_requested).filter(|x| x.is_finite()),
            deviation: super::record::deviation(v.terms, tick),
        }
    }

    /// The plant's total energy, J: ½ uᵀ M u of the free biped, m g y_cm (the centre of mass
    /// at `cm_y` above the stance ankle) and the floor's elastic energy k δⁿ⁺¹/(n+1).
    fn energy(&self, cm_y: f64) -> f64 {
        let s = &self.state;
        let p = self.scenario.plant;
        let fp = p.parameters();
        let angle: [f64; DOF] = core::array::from_fn(|k| s.x[3 + k]);
        let (sin, cos) = controller::sin_cos_n(&angle);
        let trig = Trig { sin, cos, angle };
        let (s0, c0) = controller::sin_cos(s.x[2]);
        let m = p.floating_mass_matrix(&trig, &[s0, c0]);
        let mut kinetic = 0.0;
        for i in 0..m.len() {
            for j in 0..m.len() {
                kinetic += 0.5 * s.u[i] * m[i][j] * s.u[j];
            }
        }
        let law = self.plant.contact_model();
        let (contact, anchor) = self.plant.contact_and_anchors(s);
        let elastic: f64 = (0..CONTACT_POINTS)
            .map(|p| {
                let x = contact.position[p];
                law.stored_energy(-x[1], anchor[p].map_or(0.0, |a| x[0] - a))
            })
            .sum();
        kinetic + fp.gravity * fp.total_mass * (cm_y + s.x[1]) + elastic
    }

    /// The physical ends of a contact run.
    fn check_fall(
        &self,
        (trig, w): (&Trig, &[f64; DOF]),
        terms: &TickTerms,
        contact: &Contact,
        feet: &FeetRecord,
    ) -> Result<(), Fall> {
        let c = &self.settings;
        let angle = self.state.x[2];
        if !(angle.abs() <= c.tip_angle) {
            let edge = if angle > 0.0 { Edge::Heel } else { Edge::Toe };
            return Err(Fall::FootTipped { edge, angle });
        }
        if !(feet.slip <= c.slip) {
            return Err(Fall::FootSlipped { slip: feet.slip });
        }
        if self.flight > c.flight {
            return Err(Fall::Airborne {
                duration: self.flight,
            });
        }
        let points = self.scenario.plant.body_points(trig);
        for (body, point) in BodyPoint::ALL.into_iter().zip([0, 1, 2, 3]) {
            let [x, y] = points[point];
            let height = y + self.state.x[1] - self.plant.floor().height(x + self.state.x[0]);
            if !(height > 0.0) {
                return Err(Fall::BodyOnFloor { body, height });
            }
        }
        let fp = self.scenario.plant.parameters();
        let com = self.scenario.plant.centre_of_mass(trig, w);
        // the centre of mass and the pelvis above the floor under the stance ankle
        let under = self.plant.floor().height(self.state.x[0]);
        let height = com.position[1] + self.state.x[1] - under;
        let capture = self.state.x[0]
            + com.position[0]
            + (com.velocity[0] + self.state.u[0]) / (fp.gravity / height.max(1e-3)).sqrt();
        if let Some(overhang) = overhang(contact, capture, fp.leg_length()) {
            return Err(Fall::Toppled { overhang });
        }
        let pelvis_height = terms.task[1] + self.state.x[1] - under;
        if pelvis_height < 0.4 * fp.leg_length() {
            return Err(Fall::Collapse { pelvis_height });
        }
        Ok(())
    }
}

/// How far floor x `x` (m) lies beyond the loaded points of `c`, if by more than `reach` (m):
/// `None` while within, or while no point is loaded (flight is judged by its duration).
fn overhang(c: &Contact, x: f64, reach: f64) -> Option<f64> {
    let loaded = (0..CONTACT_POINTS).filter(|&p| c.force[p][1] > 0.0);
    let (lo, hi) = loaded.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(c.position[p][0]), hi.max(c.position[p][0]))
    });
    if lo > hi {
        return None;
    }
    let beyond = (lo - x).max(x - hi);
    (beyond > reach).then_some(beyond)
}

/// What a contact record is made of.
struct View<'a> {
    trig: &'a Trig,
    terms: &'a TickTerms,
    contact: &'a Contact,
    feet: FeetRecord,
    window: &'a Window,
}
