//! `walk.html`: one self-contained page (no network) that animates the stick figure over time,
//! with play/pause and a time slider, the footprint, the ZMP under the stance foot and the
//! floor's normal force at every heel and toe in contact (an arrow 0.1 m per 500 N).
//!
//! Opened with `#selftest` appended to its URL, the page checks itself — it draws frames while
//! playing, and moving the slider moves the figure — and writes the result into
//! `<pre id="selftest">`, which the browser test reads.

use std::path::{Path, PathBuf};

use simulation::{Record, Scenario};

use super::figures::stick;
use crate::error::CliError;

const TEMPLATE: &str = include_str!("walk.html");

/// Writes `walk.html` into `dir`, with one frame every `frame_dt` s of the run.
pub fn write(
    scenario: &Scenario,
    recs: &[Record],
    dir: &Path,
    frame_dt: f64,
) -> Result<PathBuf, CliError> {
    let dt = recs.get(1).map_or(1e-3, |r| r.t - recs[0].t).max(1e-6);
    let every = ((frame_dt / dt).round() as usize).max(1);
    let p = scenario.plant.parameters();
    let floor = scenario.floor();
    let mut frames = String::from("[");
    for (i, r) in recs.iter().step_by(every).enumerate() {
        if i > 0 {
            frames.push(',');
        }
        let lines: Vec<String> = stick(scenario, r)
            .iter()
            .map(|line| {
                let pts: Vec<String> = line
                    .iter()
                    .map(|(x, y)| format!("[{:.4},{:.4}]", x, y))
                    .collect();
                format!("[{}]", pts.join(","))
            })
            .collect();
        let zmp = if r.zmp_x.is_finite() {
            format!("{:.4}", r.stance_x + r.zmp_x)
        } else {
            "null".into()
        };
        let loads: Vec<String> = (0..4)
            .filter(|&p| r.feet.force[p][1] > 0.0)
            .map(|p| {
                let [x, y] = r.feet.position[p];
                format!("[{x:.4},{y:.4},{:.1}]", r.feet.force[p][1])
            })
            .collect();
        frames.push_str(&format!(
            "{{\"t\":{:.3},\"s\":{:.4},\"g\":{:.4},\"z\":{},\"c\":{:.4},\"p\":{},\"l\":[{}],\"k\":[{}]}}",
            r.t,
            r.stance_x,
            floor.height(r.stance_x),
            zmp,
            r.stance_x + r.cm[0],
            r.projection,
            lines.join(","),
            loads.join(",")
        ));
    }
    frames.push(']');
    // the floor under the whole run, 3 m either side of its footholds
    let (lo, hi) = recs.iter().fold((0.0f64, 0.0f64), |(lo, hi), r| {
        (lo.min(r.stance_x), hi.max(r.stance_x))
    });
    let outline: Vec<String> = floor
        .outline(lo - 3.0, hi + 3.0)
        .iter()
        .map(|[x, h]| format!("[{x:.4},{h:.4}]"))
        .collect();
    let meta = format!(
        "{{\"footprint\":[{},{}],\"floor\":[{}],\"scenario\":{:?},\"model\":{:?}}}",
        p.footprint_min,
        p.footprint_max,
        outline.join(","),
        scenario.source.display().to_string(),
        p.name
    );
    let html = TEMPLATE
        .replace("/*FRAMES*/[]", &frames)
        .replace("/*META*/{}", &meta);
    let path = dir.join("walk.html");
    std::fs::write(&path, html).map_err(|e| CliError::Write {
        path: path.clone(),
        message: e.to_string(),
    })?;
    Ok(path)
}
