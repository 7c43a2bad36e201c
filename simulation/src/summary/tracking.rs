//! How closely a run followed its reference (the `tracking` of `summary.json`, `biped track`):
//! per task coordinate the RMS and largest error of position and rate, where the ZMP (or
//! constraint) block made the robot deviate, and where the feet landed against the reference's
//! stance positions. Running sums over every record, bounded memory.

use controller::DOF;
use serde::Serialize;

use crate::reference::Tracking;
use crate::run::Record;

/// The task coordinates' names, in order (as the reference's columns).
pub const TASK_NAMES: [&str; DOF] = crate::reference::POSITION_COLUMNS;

/// Tracking errors of a run, actual − reference, per task coordinate (pelvis x, y m, trunk
/// rad, swing ankle x, y m, swing foot rad; rates in m/s, rad/s).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackingSummary {
    /// The reference file.
    pub reference: String,
    /// The tracking law's horizon H, s.
    pub horizon: f64,
    /// Samples in the reference.
    pub samples: usize,
    /// Whether the reference gave its accelerations (else: differences of its rates).
    pub accelerations_given: bool,
    /// The task coordinates' names, the order of the arrays below.
    pub coordinates: [&'static str; DOF],
    /// RMS position error over the ticks.
    pub rms: [f64; DOF],
    /// Largest |position error|.
    pub max: [f64; DOF],
    /// When each largest error occurred, s.
    pub max_t: [f64; DOF],
    /// RMS rate error.
    pub rms_rate: [f64; DOF],
    /// Largest |rate error|.
    pub max_rate: [f64; DOF],
    /// Share of the ticks in which the ZMP or constraint block changed the commanded task
    /// accelerations by more than [`DEVIATION`] (the reference asked for more than the robot
    /// may do).
    pub deviated: f64,
    /// Share of the ticks in which the reference's motion would have put the ZMP outside the
    /// footprint (the controller's request before its ZMP block).
    pub zmp_outside: f64,
    /// The largest change the block made, m/s² or rad/s², and when, s.
    pub max_deviation: [f64; 2],
    /// The first tick of each stretch of deviation, s (at most [`MAX_DEVIATIONS`]).
    pub deviations: Vec<f64>,
    /// Stance changes of the reference, and of the run.
    pub stance_changes: [usize; 2],
    /// Largest |landing position − the reference's stance_x| over the stance changes, m.
    pub max_placement_error: f64,
}

/// The most deviation stretches listed.
pub const MAX_DEVIATIONS: usize = 100;

/// A change of the commanded task accelerations that counts as a deviation, m/s² or rad/s²
/// (rows held at their bound to rounding change it by far less).
pub const DEVIATION: f64 = 1e-3;

/// Running tracking statistics.
#[derive(Debug, Clone)]
pub struct TrackingStatistics {
    summary: TrackingSummary,
    squares: [f64; DOF],
    rate_squares: [f64; DOF],
    ticks: usize,
    deviated_ticks: usize,
    outside_ticks: usize,
    footprint: [f64; 2],
    deviating: bool,
    step: usize,
    placements: Vec<f64>,
}

impl TrackingStatistics {
    /// Empty statistics for a run along `tracking`.
    pub fn new(tracking: &Tracking, footprint: [f64; 2]) -> TrackingStatistics {
        let r = &tracking.reference;
        TrackingStatistics {
            summary: TrackingSummary {
                reference: r.file().display().to_string(),
                horizon: tracking.horizon,
                samples: r.len(),
                accelerations_given: r.has_accelerations(),
                coordinates: TASK_NAMES,
                rms: [0.0; DOF],
                max: [0.0; DOF],
                max_t: [0.0; DOF],
                rms_rate: [0.0; DOF],
                max_rate: [0.0; DOF],
                deviated: 0.0,
                zmp_outside: 0.0,
                max_deviation: [0.0; 2],
                deviations: Vec::new(),
                stance_changes: [r.changes().len(), 0],
                max_placement_error: 0.0,
            },
            squares: [0.0; DOF],
            rate_squares: [0.0; DOF],
            ticks: 0,
            deviated_ticks: 0,
            outside_ticks: 0,
            footprint,
            deviating: false,
            step: 0,
            placements: r.changes().iter().map(|c| c.stance_x).collect(),
        }
    }

    /// Adds one record.
    pub fn observe(&mut self, r: &Record) {
        let Some(reference) = &r.reference else {
            return;
        };
        let s = &mut self.summary;
        for i in 0..DOF {
            let e = r.task.position[i] - reference.position[i];
            let v = r.task.velocity[i] - reference.velocity[i];
            self.squares[i] += e * e;
            self.rate_squares[i] += v * v;
            if e.abs() > s.max[i] {
                s.max[i] = e.abs();
                s.max_t[i] = r.t;
            }
            s.max_rate[i] = s.max_rate[i].max(v.abs());
        }
        self.ticks += 1;
        let deviates = r.deviation > DEVIATION;
        if r.deviation > s.max_deviation[0] {
            s.max_deviation = [r.deviation, r.t];
        }
        let [lo, hi] = self.footprint;
        self.outside_ticks += usize::from(!r.requested_zmp.is_some_and(|x| x >= lo && x <= hi));
        self.deviated_ticks += usize::from(deviates);
        if deviates && !self.deviating && s.deviations.len() < MAX_DEVIATIONS {
            s.deviations.push(r.t);
        }
        self.deviating = deviates;
        if r.step != self.step {
            self.step = r.step;
            s.stance_changes[1] += 1;
            if let Some(&x) = r.step.checked_sub(1).and_then(|k| self.placements.get(k)) {
                s.max_placement_error = s.max_placement_error.max((r.stance_x - x).abs());
            }
        }
    }

    /// The summary so far.
    pub fn summary(&self) -> TrackingSummary {
        let mut s = self.summary.clone();
        let n = self.ticks.max(1) as f64;
        for i in 0..DOF {
            s.rms[i] = (self.squares[i] / n).sqrt();
            s.rms_rate[i] = (self.rate_squares[i] / n).sqrt();
        }
        s.deviated = self.deviated_ticks as f64 / n;
        s.zmp_outside = self.outside_ticks as f64 / n;
        s
    }
}

impl TrackingSummary {
    /// The error table as text, one line per coordinate.
    pub fn text(&self) -> String {
        let mut s = format!(
            "tracking {} (H = {} s): error RMS / max (at t) per coordinate; the reference's \
             ZMP was outside the footprint in {:.1} % of the ticks, the ZMP block changed the \
             motion in {:.1} % (at most {:.2e}, t = {:.3} s); landings ≤ {:.2e} m from the \
             reference's ({} of {} stance changes)\n",
            self.reference,
            self.horizon,
            100.0 * self.zmp_outside,
            100.0 * self.deviated,
            self.max_deviation[0],
            self.max_deviation[1],
            self.max_placement_error,
            self.stance_changes[1],
            self.stance_changes[0]
        );
        for i in 0..DOF {
            let unit = if i == 2 || i == 5 { "rad" } else { "m" };
            s += &format!(
                "  {:<12} {:.2e} / {:.2e} {unit} (t = {:.3} s); rate {:.2e} / {:.2e} {unit}/s\n",
                self.coordinates[i],
                self.rms[i],
                self.max[i],
                self.max_t[i],
                self.rms_rate[i],
                self.max_rate[i]
            );
        }
        s
    }
}
