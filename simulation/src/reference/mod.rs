//! A reference trajectory to follow (`biped track`): the six task coordinates over time with
//! their rates (and accelerations), and the stance changes, read from a CSV file
//! (columns: [`POSITION_COLUMNS`], [`VELOCITY_COLUMNS`], optional [`ACCELERATION_COLUMNS`], `t`,
//! and for stance changes `step` and `stance_x`; README's *Tracking* section has the table).
//!
//! Between samples the reference is the quintic through both samples' positions, rates and
//! accelerations (exact on polynomials of degree ≤ 5; at a sample it is the sample). Without
//! acceleration columns, the accelerations are the central differences of the rates (one-sided
//! at the ends of a stance). Each stance is a segment of its own: the task coordinates jump at a
//! stance change (they are relative to the new stance ankle), so no interpolation crosses one.
//! Outside its segment (a foot that lands early or late on the contact plant, or the gap
//! between two samples across a stance change) a segment is carried on along its end sample's
//! Taylor polynomial for [`EXTRAPOLATION_REACH`] s, then at the rate reached.

mod file;
mod hermite;

pub use file::{
    ACCELERATION_COLUMNS, MAX_REFERENCE_BYTES, MAX_REFERENCE_ROWS, POSITION_COLUMNS,
    VELOCITY_COLUMNS,
};

use std::path::{Path, PathBuf};
use std::sync::Arc;

use controller::{DOF, TaskSample, task_pose};

use crate::error::ReferenceError;
use crate::scenario::{MAX_INTEGRATOR_STEPS, PlantType, Scenario};

/// How long a stance's reference is extrapolated along its end sample's Taylor polynomial
/// before only its rate is held, s.
pub const EXTRAPOLATION_REACH: f64 = 0.05;

/// A stance change of the reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StanceChange {
    /// When the new stance begins, s from the reference's start (the file's `stance_since`,
    /// else the time of its first sample).
    pub t: f64,
    /// The new stance ankle's floor x, m, relative to the first stance ankle's.
    pub stance_x: f64,
    /// Line of the file.
    pub line: usize,
    /// Index of the first sample of the new stance.
    row: usize,
}

/// A validated reference trajectory.
#[derive(Debug, Clone)]
pub struct Reference {
    file: PathBuf,
    /// Sample times, s from the first sample.
    t: Vec<f64>,
    samples: Vec<TaskSample>,
    changes: Vec<StanceChange>,
    accelerations: bool,
}

impl Reference {
    /// Reads and checks a reference file.
    pub fn from_path(path: &Path) -> Result<Reference, ReferenceError> {
        Ok(Reference::new(file::read(path)?, path))
    }

    /// A reference from CSV text; `file` names it in messages.
    pub fn from_csv(text: &str, file: &Path) -> Result<Reference, ReferenceError> {
        Ok(Reference::new(file::parse(text.as_bytes(), file)?, file))
    }

    fn new(rows: file::Rows, file: &Path) -> Reference {
        let t0 = rows.t[0];
        let mut r = Reference {
            file: file.to_path_buf(),
            t: rows.t.iter().map(|t| t - t0).collect(),
            samples: rows.samples,
            changes: rows
                .changes
                .iter()
                .map(|&(row, line, x, since)| StanceChange {
                    t: since - t0,
                    stance_x: x - rows.stance_x,
                    line,
                    row,
                })
                .collect(),
            accelerations: rows.accelerations,
        };
        if !r.accelerations {
            r.differentiate_rates();
        }
        r
    }

    /// The accelerations as central differences of the rates within each stance.
    fn differentiate_rates(&mut self) {
        for s in 0..=self.changes.len() {
            let (begin, end) = self.rows(s);
            for k in begin..end {
                let (a, b) = (k.saturating_sub(1).max(begin), (k + 1).min(end - 1));
                if a == b {
                    continue;
                }
                let dt = self.t[b] - self.t[a];
                for i in 0..DOF {
                    self.samples[k].acceleration[i] =
                        (self.samples[b].velocity[i] - self.samples[a].velocity[i]) / dt;
                }
            }
        }
    }

    /// The reference played `scale` times slower (t × scale, rates / scale, accelerations /
    /// scale²; 0.8: faster). `None` unless 0.25 ≤ scale ≤ 4.
    pub fn time_scaled(mut self, scale: f64) -> Option<Reference> {
        if !(0.25..=4.0).contains(&scale) {
            return None;
        }
        for t in &mut self.t {
            *t *= scale;
        }
        for change in &mut self.changes {
            change.t *= scale;
        }
        for s in &mut self.samples {
            for i in 0..DOF {
                s.velocity[i] /= scale;
                s.acceleration[i] /= scale * scale;
            }
        }
        Some(self)
    }

    /// The file it was read from.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// From the first sample to the last, s.
    pub fn duration(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples (never: a reference has at least two).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Whether the file gave the accelerations (else they are differences of the rates).
    pub fn has_accelerations(&self) -> bool {
        self.accelerations
    }

    /// The stance changes, in time order.
    pub fn changes(&self) -> &[StanceChange] {
        &self.changes
    }

    /// The first sample.
    pub fn first(&self) -> &TaskSample {
        &self.samples[0]
    }

    /// The sample rows [begin, end) of stance `segment` (0: the first stance; beyond the
    /// last, the last).
    fn rows(&self, segment: usize) -> (usize, usize) {
        let s = segment.min(self.changes.len());
        let begin = if s == 0 { 0 } else { self.changes[s - 1].row };
        let end = self
            .changes
            .get(s)
            .map_or(self.t.len(), |change| change.row);
        (begin, end)
    }

    /// The time window [first sample, last sample] of stance `segment`, s.
    pub fn window(&self, segment: usize) -> (f64, f64) {
        let (begin, end) = self.rows(segment);
        (self.t[begin], self.t[end - 1])
    }

    /// Whether the stance after `segment` begins by time `t` (to within `tolerance` s).
    pub fn change_due(&self, segment: usize, t: f64, tolerance: f64) -> bool {
        self.changes
            .get(segment)
            .is_some_and(|change| t >= change.t - tolerance)
    }

    /// The reference of stance `segment` at time `t` (s from the start). Allocation-free,
    /// O(log n).
    pub fn sample(&self, segment: usize, t: f64) -> TaskSample {
        let (begin, end) = self.rows(segment);
        let (first, last) = (self.t[begin], self.t[end - 1]);
        if !(t > first) {
            return hermite::extrapolate(&self.samples[begin], t - first, EXTRAPOLATION_REACH);
        }
        if t >= last {
            return hermite::extrapolate(&self.samples[end - 1], t - last, EXTRAPOLATION_REACH);
        }
        let k = begin + self.t[begin..end].partition_point(|&x| x <= t) - 1;
        hermite::quintic(
            &self.samples[k],
            &self.samples[k + 1],
            self.t[k + 1] - self.t[k],
            t - self.t[k],
        )
    }
}

/// A run along a reference: what [`Scenario::tracking`] adds to a scenario.
#[derive(Debug, Clone)]
pub struct Tracking {
    /// The reference.
    pub reference: Arc<Reference>,
    /// The horizon H of the tracking law ([`controller::tracking_law`]), s.
    pub horizon: f64,
}

impl Scenario {
    /// This scenario's robot, controller and plant following `reference` with horizon
    /// `horizon` (s): the run lasts the reference's duration and starts in its first state
    /// (the joint angles that put the task coordinates there, knees forward, and the rates
    /// J⁻¹ ṙ); the scenario's phases give way to one that spans the run (its task parameters,
    /// the first phase's, are not used: the reference replaces the gait rules).
    pub fn tracking(
        mut self,
        reference: Arc<Reference>,
        horizon: f64,
    ) -> Result<Scenario, ReferenceError> {
        let file = reference.file().to_path_buf();
        let setting = |setting, value: String, reason: String| ReferenceError::Setting {
            file: file.clone(),
            setting,
            value,
            reason,
        };
        let dt_min = self.controller.dt_min;
        if !(horizon.is_finite() && horizon >= dt_min && horizon <= 10.0) {
            return Err(setting(
                "horizon",
                format!("{horizon} s"),
                format!("must be from the controller's Δt_min = {dt_min} s to 10 s"),
            ));
        }
        let duration = reference.duration();
        let substeps = match &self.plant_type {
            PlantType::RigidFoot => self.substeps,
            PlantType::Contact(c) => c.substeps(self.rate),
        };
        let steps = duration * self.rate * substeps as f64;
        if steps > MAX_INTEGRATOR_STEPS {
            return Err(setting(
                "duration",
                format!("{duration} s"),
                format!(
                    "at {} Hz × {substeps} integrator steps this is {steps:.3e} steps, more \
                     than {MAX_INTEGRATOR_STEPS:.0e}; shorten the reference or lower the rate",
                    self.rate
                ),
            ));
        }
        let (q, w) = initial_state(self.model, reference.first()).map_err(|reason| {
            ReferenceError::Unreachable {
                file: file.clone(),
                line: 2,
                reason,
            }
        })?;
        self.phases.truncate(1);
        self.phases[0].start = 0.0;
        self.duration = duration;
        self.initial = q;
        self.initial_rates = w;
        self.tracking = Some(Tracking { reference, horizon });
        Ok(self)
    }
}

/// The joint state (q, ω) at the task state `sample`: q by [`task_pose`], ω = J⁻¹ ṙ.
fn initial_state(
    model: &dyn controller::BipedModel,
    sample: &TaskSample,
) -> Result<([f64; DOF], [f64; DOF]), String> {
    let q = task_pose(model, &sample.position).ok_or_else(|| {
        format!(
            "the legs ({} m) cannot reach pelvis ({}, {}) and swing ankle ({}, {}) with the hip \
             above both ankles",
            model.parameters().leg_length(),
            sample.position[0],
            sample.position[1],
            sample.position[3],
            sample.position[4]
        )
    })?;
    let j = model.task_jacobian(&controller::Trig::new(&q));
    let inverse = controller::TaskJacobianInverse::new(&j)
        .ok_or_else(|| "a leg is straight (its Jacobian is singular): no rates fit".to_string())?;
    Ok((q, inverse.solve(&sample.velocity)))
}
