//! Running statistics of a run's records: what the summary needs, in bounded memory (per
//! phase, per step), whatever the run's duration. An [`Observer`] of the run.

use controller::DOF;

use super::feet::FeetSummary;
use super::limits::LimitSummary;
use super::tracking::{TrackingStatistics, TrackingSummary};
use crate::run::{Observer, Record};
use crate::scenario::Scenario;

/// Per-phase running sums and extremes.
#[derive(Debug, Clone, Default)]
pub struct PhaseStatistics {
    /// Steps that began in this phase.
    pub steps: usize,
    /// Σ pelvis vx over the records of whole steps after the phase's first, m/s.
    settled_pelvis_vx: f64,
    /// Σ CM vx over the same records, m/s.
    settled_cm_vx: f64,
    /// Number of those records.
    settled: usize,
    /// ZMP range at the ticks, m.
    pub zmp: [f64; 2],
    /// ZMP range between ticks (every integrator stage), m.
    pub zmp_between: [f64; 2],
    /// Smallest vertical ground reaction, N.
    pub fy_min: f64,
    /// Records in this phase.
    pub records: usize,
    /// Records in which the projection acted.
    pub projected: usize,
    /// Steps that became capture steps ([`controller::CaptureStep`]).
    pub capture_steps: usize,
    /// Largest |T| per joint, N m.
    pub max_abs_torque: [f64; DOF],
}

impl PhaseStatistics {
    fn new() -> PhaseStatistics {
        PhaseStatistics {
            zmp: [f64::INFINITY, f64::NEG_INFINITY],
            zmp_between: [f64::INFINITY, f64::NEG_INFINITY],
            fy_min: f64::INFINITY,
            ..PhaseStatistics::default()
        }
    }

    /// Mean pelvis vx over the whole steps after the first (settling) step planned for the
    /// phase's speed, m/s.
    pub fn mean_pelvis_vx(&self) -> Option<f64> {
        (self.settled > 0).then(|| self.settled_pelvis_vx / self.settled as f64)
    }

    /// Mean CM vx over the same steps, m/s.
    pub fn mean_cm_vx(&self) -> Option<f64> {
        (self.settled > 0).then(|| self.settled_cm_vx / self.settled as f64)
    }
}

/// The step being walked: its sums until it ends (a step ends in a touch-down when the next
/// begins; the run's last step is incomplete and not counted).
#[derive(Debug, Clone, Default)]
struct OpenStep {
    step: usize,
    phase: usize,
    first_of_phase: bool,
    /// Whether the step was planned for its phase's speed (not one on a task ramp).
    at_speed: bool,
    /// Whether the step became a capture step.
    capture: bool,
    pelvis_vx: f64,
    cm_vx: f64,
    records: usize,
}

/// What the summary needs of the last record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Last {
    /// Time, s.
    pub t: f64,
    /// ZMP x at the tick, m.
    pub zmp_x: f64,
    /// CM x, m.
    pub cm_x: f64,
    /// Joint rates, rad/s.
    pub w: [f64; DOF],
}

/// Running statistics of a run.
#[derive(Debug, Clone)]
pub struct Statistics {
    phases: Vec<PhaseStatistics>,
    open: Option<OpenStep>,
    ik_damped: usize,
    last: Option<Last>,
    /// Largest max_i |ω_i(k) − ω_i(k−1)| / Δt over the ticks of the scheduled run's last 0.1 s,
    /// rad/s² (`None` before that window).
    final_dw: Option<f64>,
    /// Time from which `final_dw` is taken, s.
    window_start: f64,
    /// ω of the previous tick, rad/s.
    previous_w: Option<[f64; DOF]>,
    dt: f64,
    limits: LimitSummary,
    feet: FeetSummary,
    tracking: Option<TrackingStatistics>,
    plant: &'static controller::ModelParameters,
    /// The phases' commanded speeds, m/s.
    speeds: Vec<f64>,
}

impl Statistics {
    /// Empty statistics for a run of `scenario`.
    pub fn new(scenario: &Scenario) -> Statistics {
        let dt = 1.0 / scenario.rate;
        Statistics {
            phases: vec![PhaseStatistics::new(); scenario.phases.len()],
            open: None,
            ik_damped: 0,
            last: None,
            final_dw: None,
            window_start: scenario.duration - 0.1 - 0.5 * dt,
            previous_w: None,
            dt,
            limits: LimitSummary::new(scenario.plant.parameters()),
            feet: FeetSummary::default(),
            tracking: scenario.tracking.as_ref().map(|t| {
                let p = scenario.plant.parameters();
                TrackingStatistics::new(t, [p.footprint_min, p.footprint_max])
            }),
            plant: scenario.plant.parameters(),
            speeds: scenario.phases.iter().map(|p| p.task.speed).collect(),
        }
    }

    /// Adds one record (what [`Observer::record`] does).
    pub fn observe(&mut self, r: &Record) {
        self.ik_damped += usize::from(r.ik_damped);
        self.limits.observe(r, self.plant);
        self.feet.observe(r);
        if let Some(t) = &mut self.tracking {
            t.observe(r);
        }
        self.track_step(r);
        let p = self.phase_mut(r.phase);
        p.records += 1;
        p.projected += usize::from(r.projection != 0);
        if r.zmp_x.is_finite() {
            p.zmp = [p.zmp[0].min(r.zmp_x), p.zmp[1].max(r.zmp_x)];
        }
        p.zmp_between = [
            p.zmp_between[0].min(r.zmp_range[0]),
            p.zmp_between[1].max(r.zmp_range[1]),
        ];
        p.fy_min = p.fy_min.min(r.fy_min);
        for j in 0..DOF {
            p.max_abs_torque[j] = p.max_abs_torque[j].max(r.torques[j].abs());
        }
        if let Some(prev) = &self.previous_w
            && r.t >= self.window_start
        {
            let dw = (0..DOF).fold(0.0f64, |m, j| m.max(((r.w[j] - prev[j]) / self.dt).abs()));
            self.final_dw = Some(self.final_dw.map_or(dw, |m| m.max(dw)));
        }
        self.previous_w = Some(r.w);
        self.last = Some(Last {
            t: r.t,
            zmp_x: r.zmp_x,
            cm_x: r.cm[0],
            w: r.w,
        });
    }

    fn track_step(&mut self, r: &Record) {
        let starts = self.open.as_ref().is_none_or(|o| o.step != r.step);
        if starts {
            if let Some(done) = self.open.take() {
                self.close(done);
            }
            let commanded = self.speeds[r.phase.min(self.speeds.len() - 1)];
            let p = self.phase_mut(r.phase);
            p.steps += 1;
            self.open = Some(OpenStep {
                step: r.step,
                phase: r.phase,
                first_of_phase: p.steps == 1,
                at_speed: (r.planned_speed - commanded).abs() <= 1e-9,
                ..OpenStep::default()
            });
        }
        let newly_captured = self
            .open
            .as_mut()
            .is_some_and(|o| r.capture_step && !std::mem::replace(&mut o.capture, true));
        if newly_captured {
            self.phase_mut(r.phase).capture_steps += 1;
        }
        if let Some(o) = &mut self.open {
            o.pelvis_vx += r.pelvis[2];
            o.cm_vx += r.cm[2];
            o.records += 1;
        }
    }

    /// A step that ended in a touch-down: its records count toward the phase's means unless it
    /// was the phase's first (settling) step, planned for another speed (on a task ramp) or a
    /// capture step (a recovery, not the commanded gait).
    fn close(&mut self, done: OpenStep) {
        if done.first_of_phase || !done.at_speed || done.capture {
            return;
        }
        let p = self.phase_mut(done.phase);
        p.settled_pelvis_vx += done.pelvis_vx;
        p.settled_cm_vx += done.cm_vx;
        p.settled += done.records;
    }

    /// The statistics of phase `i` (a scenario has at least one phase).
    fn phase_mut(&mut self, i: usize) -> &mut PhaseStatistics {
        let last = self.phases.len() - 1;
        &mut self.phases[i.min(last)]
    }

    /// Per phase.
    pub fn phases(&self) -> &[PhaseStatistics] {
        &self.phases
    }

    /// Ticks in which the acceleration solve was damped.
    pub fn ik_damped(&self) -> usize {
        self.ik_damped
    }

    /// The limit extremes.
    pub fn limits(&self) -> &LimitSummary {
        &self.limits
    }

    /// The feet's extremes.
    pub fn feet(&self) -> &FeetSummary {
        &self.feet
    }

    /// The tracking errors, on a run along a reference.
    pub fn tracking(&self) -> Option<TrackingSummary> {
        self.tracking.as_ref().map(TrackingStatistics::summary)
    }

    /// The last record's time, ZMP, CM and rates.
    pub fn last(&self) -> Option<&Last> {
        self.last.as_ref()
    }

    /// Largest |ω̇_i| over the last 0.1 s of the scheduled run (by differences of ω), rad/s²;
    /// `None` when the run ended (fell) before that window.
    pub fn final_max_abs_dw(&self) -> Option<f64> {
        self.final_dw
    }
}

impl Observer for Statistics {
    fn record(&mut self, record: &Record) {
        self.observe(record);
    }
}
