//! `trajectory.csv`: one row per controller tick (or per N ticks), with a header, written as
//! the run goes.

use std::io::Write;

use simulation::Record;

/// An upper estimate of one row's length, bytes (the default walk's rows average 809 bytes,
/// the longest 835; along a reference, with its 12 columns, 956 and 984), for refusing outputs
/// that would be too large before the run.
pub const BYTES_PER_ROW: u64 = 1200;

/// The column names, in order (`tracking`: a run along a reference, with its columns).
pub fn header(tracking: bool) -> String {
    let mut h = vec!["t", "step", "stance", "stance_x", "stance_since"]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
    for prefix in ["q", "w", "T"] {
        h.extend((1..=6).map(|i| format!("{prefix}{i}")));
    }
    h.extend(
        [
            "zmp_x",
            "zmp_lo",
            "zmp_hi",
            "cm_x",
            "cm_y",
            "cm_vx",
            "pelvis_x",
            "pelvis_y",
            "pelvis_vx",
            "trunk_angle",
            "foot_x",
            "foot_y",
            "foot_vx",
            "foot_vy",
            "swing_sole",
            "projection",
            "fy",
            "fy_min",
            "ik_damped",
            "sigma_stance",
            "sigma_swing",
            "energy",
            "fx",
            "active_rows",
            "relaxed",
            "knee_stance",
            "knee_swing",
        ]
        .into_iter()
        .map(String::from),
    );
    for point in ["stance_heel", "stance_toe", "swing_heel", "swing_toe"] {
        for what in ["fx", "fy", "height"] {
            h.push(format!("{point}_{what}"));
        }
    }
    h.extend(
        ["foot_angle", "slip", "stance_lowest", "swing_lowest"]
            .into_iter()
            .map(String::from),
    );
    // the task state the reference format reads (simulation::POSITION_COLUMNS etc.): the
    // columns above give pelvis x, y, vx, the trunk angle and the swing ankle's x, y, vx, vy
    h.extend(
        ["pelvis_vy", "trunk_rate", "swing_angle", "swing_rate"]
            .into_iter()
            .map(String::from),
    );
    h.extend(
        simulation::ACCELERATION_COLUMNS
            .iter()
            .map(|c| c.to_string()),
    );
    h.extend(
        ["zmp_requested", "deviation", "capture_step", "mass_scale"]
            .into_iter()
            .map(String::from),
    );
    if tracking {
        for c in simulation::POSITION_COLUMNS
            .iter()
            .chain(&simulation::VELOCITY_COLUMNS)
        {
            h.push(format!("ref_{c}"));
        }
    }
    h.join(",")
}

/// Writes one row of `r`.
fn row(out: &mut impl Write, r: &Record) -> std::io::Result<()> {
    write!(
        out,
        "{:.9},{},{},{:.9},{:.9}",
        r.t, r.step, r.stance, r.stance_x, r.stance_since
    )?;
    for v in r.q.iter().chain(&r.w) {
        write!(out, ",{v:.9}")?;
    }
    for v in &r.torques {
        write!(out, ",{v:.6}")?;
    }
    let rest = [
        r.zmp_x,
        r.zmp_range[0],
        r.zmp_range[1],
        r.cm[0],
        r.cm[1],
        r.cm[2],
        r.pelvis[0],
        r.pelvis[1],
        r.pelvis[2],
        r.trunk_angle,
        r.foot[0],
        r.foot[1],
        r.foot_velocity[0],
        r.foot_velocity[1],
        r.swing_sole,
    ];
    for v in rest {
        write!(out, ",{v:.9}")?;
    }
    write!(
        out,
        ",{},{:.6},{:.6},{},{:.6},{:.6},{:.6},{:.6},{},{},{:.6},{:.6}",
        r.projection,
        r.fy,
        r.fy_min,
        r.ik_damped as u8,
        r.sigma_min[0],
        r.sigma_min[1],
        r.energy,
        r.fx,
        r.active_rows,
        r.relaxed,
        r.knee_offset[0],
        r.knee_offset[1]
    )?;
    let f = &r.feet;
    for p in 0..4 {
        write!(
            out,
            ",{:.3},{:.3},{:.9}",
            f.force[p][0],
            f.force[p][1],
            f.height(p)
        )?;
    }
    let lowest = f.lowest();
    write!(
        out,
        ",{:.9},{:.9},{:.9},{:.9}",
        f.foot_angle, f.slip, lowest[0], lowest[1]
    )?;
    let task = &r.task;
    for v in [
        task.velocity[1],
        task.velocity[2],
        task.position[5],
        task.velocity[5],
    ]
    .iter()
    .chain(&task.acceleration)
    .chain(&[r.requested_zmp.unwrap_or(f64::NAN), r.deviation])
    {
        write!(out, ",{v:.9}")?;
    }
    write!(out, ",{},{:.9}", r.capture_step as u8, r.mass_scale)?;
    if let Some(reference) = &r.reference {
        for v in reference.position.iter().chain(&reference.velocity) {
            write!(out, ",{v:.9}")?;
        }
    }
    writeln!(out)
}

/// Streams rows to `out`, one in `every` records; the first write error is kept and
/// returned by [`Writer::finish`] (later records are then dropped). A run along a reference
/// has the reference's columns too (its records carry it).
pub struct Writer<W: Write> {
    out: W,
    every: u64,
    seen: u64,
    error: Option<std::io::Error>,
}

impl<W: Write> Writer<W> {
    /// A writer that has written the header (`tracking`: with the reference's columns).
    pub fn new(mut out: W, every: u64, tracking: bool) -> Writer<W> {
        let error = writeln!(out, "{}", header(tracking)).err();
        Writer {
            out,
            every: every.max(1),
            seen: 0,
            error,
        }
    }

    /// Writes `r` if it is one of every `every`.
    pub fn record(&mut self, r: &Record) {
        if self.error.is_none() && self.seen.is_multiple_of(self.every) {
            self.error = row(&mut self.out, r).err();
        }
        self.seen += 1;
    }

    /// Flushes; the first error, if any.
    pub fn finish(mut self) -> std::io::Result<()> {
        match self.error.take() {
            Some(e) => Err(e),
            None => self.out.flush(),
        }
    }
}
