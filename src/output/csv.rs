//! `trajectory.csv`: one row per controller tick, with a header.

use std::io::Write;

use controller::simulation::run::Run;

/// The column names, in order.
pub fn header() -> String {
    let mut h = vec!["t", "step", "stance", "stance_x"]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
    for prefix in ["q", "w", "T"] {
        h.extend((1..=6).map(|i| format!("{prefix}{i}")));
    }
    h.extend(
        [
            "zmp_x",
            "cm_x",
            "cm_y",
            "cm_vx",
            "pelvis_x",
            "pelvis_y",
            "pelvis_vx",
            "trunk_angle",
            "foot_x",
            "foot_y",
            "projection",
            "fy",
            "ik_damped",
            "sigma_stance",
            "sigma_swing",
            "energy",
        ]
        .into_iter()
        .map(String::from),
    );
    h.join(",")
}

/// Writes the trajectory of `run` as CSV to `out`.
pub fn write(run: &Run, out: &mut impl Write) -> std::io::Result<()> {
    writeln!(out, "{}", header())?;
    for r in &run.records {
        write!(out, "{:.4},{},{},{:.6}", r.t, r.step, r.stance, r.stance_x)?;
        for v in r.q.iter().chain(&r.w) {
            write!(out, ",{v:.9}")?;
        }
        for v in &r.torques {
            write!(out, ",{v:.6}")?;
        }
        let rest = [
            r.zmp_x,
            r.cm[0],
            r.cm[1],
            r.cm[2],
            r.pelvis[0],
            r.pelvis[1],
            r.pelvis[2],
            r.trunk_angle,
            r.foot[0],
            r.foot[1],
        ];
        for v in rest {
            write!(out, ",{v:.9}")?;
        }
        writeln!(
            out,
            ",{},{:.6},{},{:.6},{:.6},{:.6}",
            r.projection, r.fy, r.ik_damped as u8, r.sigma_min[0], r.sigma_min[1], r.energy
        )?;
    }
    Ok(())
}
