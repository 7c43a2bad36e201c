//! The reference file: comma-separated values with a header line, one row per sample.
//!
//! Columns (any order, others ignored — a walk's `trajectory.csv` is a reference as it is):
//! - `t` (s): strictly increasing; the run starts at the first row's time;
//! - the task coordinates relative to the stance ankle: `pelvis_x`, `pelvis_y` (m),
//!   `trunk_angle` (rad), `foot_x`, `foot_y` (m, the swing ankle), `swing_angle` (rad, the
//!   swing foot's absolute angle);
//! - their rates: `pelvis_vx`, `pelvis_vy`, `trunk_rate`, `foot_vx`, `foot_vy`, `swing_rate`;
//! - optional, all six or none, their accelerations: `pelvis_ax`, `pelvis_ay`, `trunk_acc`,
//!   `foot_ax`, `foot_ay`, `swing_acc` (without them: central differences of the rates);
//! - optional stance changes: `step` (an integer that grows by one at the first row of each new
//!   stance) and `stance_x` (m, the new stance ankle's floor x, needed on those rows), and
//!   `stance_since` (s, when that stance began: after the row before, at most the row's `t`;
//!   without it, the row's `t`) for references sampled slower than the stance changes.

use std::io::BufRead;
use std::path::{Path, PathBuf};

use controller::{DOF, TaskSample};

use crate::error::ReferenceError;

/// The position columns, in task order.
pub const POSITION_COLUMNS: [&str; DOF] = [
    "pelvis_x",
    "pelvis_y",
    "trunk_angle",
    "foot_x",
    "foot_y",
    "swing_angle",
];

/// The rate columns, in task order.
pub const VELOCITY_COLUMNS: [&str; DOF] = [
    "pelvis_vx",
    "pelvis_vy",
    "trunk_rate",
    "foot_vx",
    "foot_vy",
    "swing_rate",
];

/// The acceleration columns, in task order.
pub const ACCELERATION_COLUMNS: [&str; DOF] = [
    "pelvis_ax",
    "pelvis_ay",
    "trunk_acc",
    "foot_ax",
    "foot_ay",
    "swing_acc",
];

/// The largest reference file read, bytes.
pub const MAX_REFERENCE_BYTES: u64 = 1 << 30;

/// The most rows a reference may have (about 33 minutes at 1 kHz; 300 MB in memory).
pub const MAX_REFERENCE_ROWS: usize = 2_000_000;

/// The largest magnitude of any value, in its column's unit: beyond it a value is a unit or
/// format error, not a motion.
const MAX_MAGNITUDE: f64 = 1e6;

/// What a reference file holds, as read (times as given).
#[derive(Debug, Clone)]
pub struct Rows {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// The samples (accelerations zero when the file has none).
    pub samples: Vec<TaskSample>,
    /// Whether the file gave the accelerations.
    pub accelerations: bool,
    /// Stance changes: (row index of the first row of the new stance, its line, stance_x,
    /// the time it began, s).
    pub changes: Vec<(usize, usize, f64, f64)>,
    /// The first row's stance_x (0 without the column), m.
    pub stance_x: f64,
}

/// The header's column indices.
struct Columns {
    count: usize,
    t: usize,
    position: [usize; DOF],
    velocity: [usize; DOF],
    acceleration: Option<[usize; DOF]>,
    step: Option<usize>,
    stance_x: Option<usize>,
    stance_since: Option<usize>,
}

/// Reads and checks the reference file `path`.
pub fn read(path: &Path) -> Result<Rows, ReferenceError> {
    let file = path.to_path_buf();
    let read_error = |e: std::io::Error| ReferenceError::Read {
        file: file.clone(),
        message: e.to_string(),
    };
    let handle = std::fs::File::open(path).map_err(read_error)?;
    let bytes = handle.metadata().map_err(read_error)?.len();
    if bytes > MAX_REFERENCE_BYTES {
        return Err(ReferenceError::TooLarge {
            file,
            what: format!("{bytes} bytes, at most {MAX_REFERENCE_BYTES}"),
        });
    }
    parse(std::io::BufReader::new(handle), path)
}

/// Parses reference rows from `text`; `file` names it in messages.
pub fn parse(text: impl BufRead, file: &Path) -> Result<Rows, ReferenceError> {
    let mut lines = text.lines();
    let header = match lines.next() {
        Some(line) => line.map_err(|e| read_error(file, e))?,
        None => {
            return Err(ReferenceError::TooShort {
                file: file.to_path_buf(),
                rows: 0,
            });
        }
    };
    let columns = Columns::new(&header, file)?;
    let mut rows = Rows {
        t: Vec::new(),
        samples: Vec::new(),
        accelerations: columns.acceleration.is_some(),
        changes: Vec::new(),
        stance_x: 0.0,
    };
    let mut step: Option<i64> = None;
    for (k, line) in lines.enumerate() {
        let line_no = k + 2;
        let line = line.map_err(|e| read_error(file, e))?;
        if line.trim().is_empty() {
            continue;
        }
        if rows.t.len() == MAX_REFERENCE_ROWS {
            return Err(ReferenceError::TooLarge {
                file: file.to_path_buf(),
                what: format!("more than {MAX_REFERENCE_ROWS} rows"),
            });
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != columns.count {
            return Err(ReferenceError::FieldCount {
                file: file.to_path_buf(),
                line: line_no,
                found: fields.len(),
                expected: columns.count,
            });
        }
        let cell = Cell {
            file,
            line: line_no,
            fields: &fields,
            header: &header,
        };
        let t = cell.number(columns.t)?;
        if let Some(&previous) = rows.t.last()
            && !(t > previous)
        {
            return Err(cell.invalid(
                columns.t,
                format!("times must increase strictly (the row before has t = {previous})"),
            ));
        }
        let mut sample = TaskSample::default();
        for i in 0..DOF {
            sample.position[i] = cell.number(columns.position[i])?;
            sample.velocity[i] = cell.number(columns.velocity[i])?;
            if let Some(a) = &columns.acceleration {
                sample.acceleration[i] = cell.number(a[i])?;
            }
        }
        if let Some(c) = columns.step {
            let s = cell.integer(c)?;
            match step {
                None => {
                    if let Some(x) = columns.stance_x {
                        rows.stance_x = cell.number(x)?;
                    }
                }
                Some(previous) if s == previous => {}
                Some(previous) if s == previous + 1 => {
                    let x = columns
                        .stance_x
                        .ok_or_else(|| ReferenceError::MissingColumn {
                            file: file.to_path_buf(),
                            column: "stance_x".into(),
                            reason: format!(
                                "line {line_no} changes the stance (step {previous} → {s}) and the \
                             new stance foot's floor position is needed"
                            ),
                        })?;
                    let x = cell.number(x).map_err(|e| match e {
                        ReferenceError::Value {
                            file,
                            line,
                            column,
                            value,
                            reason,
                        } => ReferenceError::Value {
                            file,
                            line,
                            column,
                            value,
                            reason: format!(
                                "{reason}; this row changes the stance and needs the new stance \
                                 foot's floor x"
                            ),
                        },
                        other => other,
                    })?;
                    let since = match columns.stance_since {
                        None => t,
                        Some(c) => {
                            let since = cell.number(c)?;
                            let previous = rows.t.last().copied().unwrap_or(f64::NEG_INFINITY);
                            if !(since > previous && since <= t) {
                                return Err(cell.invalid(
                                    c,
                                    format!(
                                        "the new stance must begin after the row before (t = \
                                         {previous}) and at most at this row's t = {t}"
                                    ),
                                ));
                            }
                            since
                        }
                    };
                    rows.changes.push((rows.t.len(), line_no, x, since));
                }
                Some(previous) => {
                    return Err(cell.invalid(
                        c,
                        format!(
                            "the step may only stay or grow by one from row to row (the row \
                             before has step {previous})"
                        ),
                    ));
                }
            }
            step = Some(s);
        }
        rows.t.push(t);
        rows.samples.push(sample);
    }
    if rows.t.len() < 2 {
        return Err(ReferenceError::TooShort {
            file: file.to_path_buf(),
            rows: rows.t.len(),
        });
    }
    Ok(rows)
}

fn read_error(file: &Path, e: std::io::Error) -> ReferenceError {
    ReferenceError::Read {
        file: file.to_path_buf(),
        message: e.to_string(),
    }
}

impl Columns {
    fn new(header: &str, file: &Path) -> Result<Columns, ReferenceError> {
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        for (k, name) in names.iter().enumerate() {
            if names[..k].contains(name) && !name.is_empty() {
                return Err(ReferenceError::DuplicateColumn {
                    file: file.to_path_buf(),
                    column: name.to_string(),
                });
            }
        }
        let find = |name: &str| names.iter().position(|n| *n == name);
        let need = |name: &str, reason: &str| {
            find(name).ok_or_else(|| ReferenceError::MissingColumn {
                file: file.to_path_buf(),
                column: name.to_string(),
                reason: reason.to_string(),
            })
        };
        let task = |set: &[&str; DOF], what: &str| -> Result<[usize; DOF], ReferenceError> {
            let mut out = [0; DOF];
            for i in 0..DOF {
                out[i] = need(set[i], what)?;
            }
            Ok(out)
        };
        let acceleration = if ACCELERATION_COLUMNS.iter().any(|c| find(c).is_some()) {
            Some(task(
                &ACCELERATION_COLUMNS,
                "the accelerations are given all six or not at all",
            )?)
        } else {
            None
        };
        Ok(Columns {
            count: names.len(),
            t: need("t", "the sample times (s)")?,
            position: task(&POSITION_COLUMNS, "a task coordinate of the reference")?,
            velocity: task(&VELOCITY_COLUMNS, "a task rate of the reference")?,
            acceleration,
            step: find("step"),
            stance_x: find("stance_x"),
            stance_since: find("stance_since"),
        })
    }
}

/// One row's fields, for reading values with messages that name the place.
struct Cell<'a> {
    file: &'a Path,
    line: usize,
    fields: &'a [&'a str],
    header: &'a str,
}

impl Cell<'_> {
    fn column(&self, c: usize) -> String {
        self.header
            .split(',')
            .nth(c)
            .unwrap_or("?")
            .trim()
            .to_string()
    }

    fn invalid(&self, c: usize, reason: String) -> ReferenceError {
        ReferenceError::Value {
            file: PathBuf::from(self.file),
            line: self.line,
            column: self.column(c),
            value: self.fields[c].to_string(),
            reason,
        }
    }

    fn number(&self, c: usize) -> Result<f64, ReferenceError> {
        let text = self.fields[c];
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() && v.abs() <= MAX_MAGNITUDE => Ok(v),
            Ok(_) => Err(self.invalid(
                c,
                format!("must be a finite number of magnitude at most {MAX_MAGNITUDE:e}"),
            )),
            Err(_) if text.is_empty() => Err(self.invalid(c, "the field is empty".into())),
            Err(_) => Err(self.invalid(c, "not a number".into())),
        }
    }

    fn integer(&self, c: usize) -> Result<i64, ReferenceError> {
        self.fields[c]
            .parse::<i64>()
            .map_err(|_| self.invalid(c, "must be an integer (the step number)".into()))
    }
}
