//! One row of a run's trajectory, and the observers that receive the rows as they are made.

use controller::{DOF, TaskSample, TickTerms, dot};

/// One row of the trajectory: the state at a controller tick and what the controller did.
/// Positions are relative to the current stance ankle unless named absolute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    /// Time, s.
    pub t: f64,
    /// Step number, from 0.
    pub step: usize,
    /// Index of the phase whose task parameters this step uses.
    pub phase: usize,
    /// The walking speed this step was planned for, m/s: its phase's, or one on the way there
    /// under a task ramp ([`controller::TaskChange::Ramp`]); 0 for a stop.
    pub planned_speed: f64,
    /// Whether this step is a capture step ([`controller::CaptureStep`]): its foot aimed at
    /// the measured capture point, not the paper's rule.
    pub capture_step: bool,
    /// The robot's masses over the model's as the controller's mass estimate reads them
    /// ([`controller::Controller::mass_scale`]; 1 when it is off).
    pub mass_scale: f64,
    /// Which foot stands: 0 the foot that stood first, 1 the other.
    pub stance: u8,
    /// Absolute floor x of the stance ankle, m.
    pub stance_x: f64,
    /// When this stance began (the last touch-down; 0 for the first), s.
    pub stance_since: f64,
    /// Joint angles, rad.
    pub q: [f64; DOF],
    /// Joint rates, rad/s.
    pub w: [f64; DOF],
    /// Applied joint torques, N m.
    pub torques: [f64; DOF],
    /// x of the ZMP of the robot (plant) under these torques at the tick, m.
    pub zmp_x: f64,
    /// Smallest and largest ZMP x of the plant from this tick to the next (every integrator
    /// stage, torques held), m.
    pub zmp_range: [f64; 2],
    /// Vertical ground reaction of the plant at the tick, N.
    pub fy: f64,
    /// Smallest vertical ground reaction from this tick to the next, N.
    pub fy_min: f64,
    /// Centre of mass (x, y), m, and its horizontal velocity, m/s.
    pub cm: [f64; 3],
    /// Pelvis (hip) x, y (m) and vx (m/s).
    pub pelvis: [f64; 3],
    /// Trunk absolute angle θ3, rad.
    pub trunk_angle: f64,
    /// Swing ankle x, y, m.
    pub foot: [f64; 2],
    /// Swing ankle velocity (vx, vy), m/s.
    pub foot_velocity: [f64; 2],
    /// Height of the swing foot's lowest sole point (heel or toe) above the floor, m.
    pub swing_sole: f64,
    /// 0 when the ZMP check passed, else the code of the operator that acted
    /// ([`controller::Projection::code`]).
    pub projection: u8,
    /// Whether the acceleration inverse kinematics was damped.
    pub ik_damped: bool,
    /// Smallest singular values of the stance-leg and swing-leg Jacobian blocks, m.
    pub sigma_min: [f64; 2],
    /// Total energy of the plant, J.
    pub energy: f64,
    /// The plant's horizontal ground reaction F_x at the tick, N.
    pub fx: f64,
    /// The constraint block's active rows (bit i: row i of [`controller::ConstraintConfig`]'s
    /// block; 0 for the other operators).
    pub active_rows: u32,
    /// Row classes the constraint block gave up at this tick (0: none).
    pub relaxed: u8,
    /// ω̇ the controller's inverse kinematics requested before its ZMP block, rad/s² (ω̇*, what
    /// it commanded, is the plant's acceleration under the controller's model).
    pub requested: [f64; DOF],
    /// Knee flexion measured on the bodies, stance and swing leg: the knee's distance in front
    /// of the ankle–hip line (m; negative: bent backwards, past straight).
    pub knee_offset: [f64; 2],
    /// The feet on the floor.
    pub feet: FeetRecord,
    /// The task coordinates and rates (the plant's kinematics at the measured state) and the
    /// task accelerations the controller commanded at this tick (its eq. (5), before the ZMP
    /// block; a reference with these accelerations makes the tracker command what this run's
    /// controller did, so it takes the same ZMP and constraint decisions).
    pub task: TaskSample,
    /// What the controller followed at this tick, on a run along a reference (`biped track`).
    pub reference: Option<TaskSample>,
    /// The ZMP x the controller's request would have had before its ZMP block, m (`None` when
    /// the request would lift the foot): outside the footprint where the block had to act.
    pub requested_zmp: Option<f64>,
    /// How much the ZMP (or constraint) block changed the commanded motion: the largest
    /// |J (ω̇* − ω̇_requested)| over the task coordinates, m/s² or rad/s² (0: unchanged).
    pub deviation: f64,
}

/// The largest |J (ω̇* − ω̇_requested)| of `tick` with the task Jacobian of `terms`.
pub(crate) fn deviation(terms: &TickTerms, tick: &controller::Tick) -> f64 {
    let change: [f64; DOF] = core::array::from_fn(|j| tick.zmp.dw[j] - tick.requested[j]);
    terms
        .jacobian
        .iter()
        .map(|row| dot(row, &change).abs())
        .fold(0.0, f64::max)
}

/// The task state of `terms` (kinematics at the state with rates `w`, rad/s) with the task
/// accelerations `acceleration` (m/s², rad/s²).
pub(crate) fn task_sample(
    terms: &TickTerms,
    w: &[f64; DOF],
    acceleration: &[f64; DOF],
) -> TaskSample {
    TaskSample {
        position: terms.task,
        velocity: core::array::from_fn(|i| dot(&terms.jacobian[i], w)),
        acceleration: *acceleration,
    }
}

/// The feet on the floor at a tick. Points in the order stance heel, stance toe, swing heel,
/// swing toe; floor frame (+x forward, +y up).
///
/// On the contact plant these are the contact forces of the plant. On the rigid-foot plant the
/// stance foot's ground reaction (F_x, F_y, ZMP) is the resultant of the forces at its heel and
/// toe, split between them so that their moments balance (the equivalent two-point load); the
/// swing foot carries none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FeetRecord {
    /// Per point: the floor's force [F_x (tangential), F_y (normal)] on the foot, N.
    pub force: [[f64; 2]; 4],
    /// Per point: position [x, y] in the floor frame, m (y below the floor's height: pressed
    /// into the compliant floor).
    pub position: [[f64; 2]; 4],
    /// Per point: the floor's height under it, m (floor frame; 0 on a level floor,
    /// [`crate::Floor`]).
    pub floor: [f64; 4],
    /// The stance ankle's y in the floor frame, m (0 on the rigid-foot plant; the
    /// fixed-stance positions of [`Record`] are relative to the stance ankle).
    pub ankle_height: f64,
    /// The stance foot's angle to the floor θ0, rad (counter-clockwise: toes up; 0 on the
    /// rigid-foot plant). The controller works with the measured pose: its q1 is the shank's
    /// angle to the floor (IMU and leg kinematics), whatever the foot's.
    pub foot_angle: f64,
    /// How far the stance foot slid along the floor since it landed, m (the smaller
    /// displacement of its heel and toe: a foot rolling over one of them does not slide).
    pub slip: f64,
}

impl FeetRecord {
    /// Point `p`'s height above the floor under it, m (negative: pressed into it).
    pub fn height(&self, p: usize) -> f64 {
        self.position[p][1] - self.floor[p]
    }

    /// The lowest point of the stance and of the swing foot above the floor, m.
    pub fn lowest(&self) -> [f64; 2] {
        [
            self.height(0).min(self.height(1)),
            self.height(2).min(self.height(3)),
        ]
    }
}

/// Receives a run's records as they are made (the run keeps none) and its progress.
pub trait Observer {
    /// One record per controller tick, in time order.
    fn record(&mut self, _record: &Record) {}
    /// The fraction of the run done, 0 to 1.
    fn progress(&mut self, _fraction: f64) {}
    /// Whether [`Observer::record`] wants the records; `false` spares the run building them
    /// (the plant's geometry, energy and centre of mass of every tick).
    fn wants_records(&self) -> bool {
        true
    }
}

/// Observes nothing: the run builds no records.
impl Observer for () {
    fn wants_records(&self) -> bool {
        false
    }
}

impl<T: Observer + ?Sized> Observer for &mut T {
    fn record(&mut self, record: &Record) {
        (**self).record(record);
    }
    fn wants_records(&self) -> bool {
        (**self).wants_records()
    }
    fn progress(&mut self, fraction: f64) {
        (**self).progress(fraction);
    }
}

/// Both observers, in order.
impl<A: Observer, B: Observer> Observer for (A, B) {
    fn record(&mut self, record: &Record) {
        self.0.record(record);
        self.1.record(record);
    }
    fn progress(&mut self, fraction: f64) {
        self.0.progress(fraction);
        self.1.progress(fraction);
    }
    fn wants_records(&self) -> bool {
        self.0.wants_records() || self.1.wants_records()
    }
}

/// Keeps every `every`-th record (the first included), for tests and figures: memory grows with
/// the run divided by `every`.
#[derive(Debug, Clone)]
pub struct Recorded {
    /// Keep one record in this many.
    pub every: usize,
    /// The records kept.
    pub records: Vec<Record>,
    seen: usize,
}

impl Recorded {
    /// Keeps every record.
    pub fn all() -> Recorded {
        Recorded::every(1)
    }

    /// Keeps one record in `every` (at least 1).
    pub fn every(every: usize) -> Recorded {
        Recorded {
            every: every.max(1),
            records: Vec::new(),
            seen: 0,
        }
    }
}

impl Observer for Recorded {
    fn record(&mut self, record: &Record) {
        if self.seen.is_multiple_of(self.every) {
            self.records.push(*record);
        }
        self.seen += 1;
    }
}
