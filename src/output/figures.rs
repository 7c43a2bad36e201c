//! The four figures of the paper's sec. 6 from one run, as SVG and PNG: fig4_walk (stick
//! diagram), fig5_zmp_cm, fig6_velocities, fig7_torques; fig8_limits, how much of each limit
//! of the robot the run used; fig9_contact, the floor's forces at the heels and toes; and on a
//! run along a reference (`biped track`) fig10_tracking, each task coordinate beside the
//! reference. Text is drawn with the bundled DejaVu Sans (assets/fonts), so PNGs render on a
//! machine without system fonts.

use std::path::{Path, PathBuf};

use controller::Trig;
use simulation::{Record, Scenario};

use crate::error::CliError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font as "sans-serif" (once per process).
pub(crate) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// A time series of a figure.
struct Series {
    name: String,
    color: RGBColor,
    points: Vec<(f64, f64)>,
    dashed: bool,
    /// Indices of `points` where the line breaks (a jump such as a stance change).
    breaks: Vec<usize>,
}

/// A line chart over time.
struct Chart {
    title: String,
    y_label: String,
    series: Vec<Series>,
    /// Horizontal reference lines: (y, label).
    levels: Vec<(f64, String)>,
    /// Phase changes: vertical lines at these times.
    phase_changes: Vec<f64>,
}

/// Writes `stem.svg` and `stem.png` into `dir`, running the drawing expression on both backends.
macro_rules! both {
    ($dir:expr, $stem:expr, $size:expr, |$root:ident| $draw:expr) => {{
        let svg = $dir.join(format!("{}.svg", $stem));
        let png = $dir.join(format!("{}.png", $stem));
        let failed = |path: &PathBuf| {
            let path = path.clone();
            move |message: String| CliError::Write { path, message }
        };
        {
            let $root = SVGBackend::new(&svg, $size).into_drawing_area();
            $draw.map_err(failed(&svg))?;
            $root.present().map_err(|e| failed(&svg)(e.to_string()))?;
        }
        {
            let $root = BitMapBackend::new(&png, $size).into_drawing_area();
            $draw.map_err(failed(&png))?;
            $root.present().map_err(|e| failed(&png)(e.to_string()))?;
        }
        vec![svg, png]
    }};
}

pub(crate) use both;

pub(crate) fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

fn draw_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let t_max = chart
        .series
        .iter()
        .flat_map(|s| s.points.last().map(|p| p.0))
        .fold(0.0f64, f64::max);
    let values = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .chain(chart.levels.iter().map(|l| l.0))
        .filter(|v| v.is_finite());
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let pad = ((hi - lo) * 0.08).max(1e-3);
    let mut c = ChartBuilder::on(root)
        .caption(&chart.title, ("sans-serif", 26))
        .margin(16)
        .x_label_area_size(46)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_max.max(1e-3), (lo - pad)..(hi + pad))
        .map_err(err)?;
    c.configure_mesh()
        .x_desc("time t (s)")
        .y_desc(chart.y_label.as_str())
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    for &t in &chart.phase_changes {
        c.draw_series(std::iter::once(PathElement::new(
            vec![(t, lo - pad), (t, hi + pad)],
            RGBColor(150, 150, 150).stroke_width(1),
        )))
        .map_err(err)?;
    }
    for (y, label) in &chart.levels {
        c.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, *y), (t_max, *y)],
            RGBColor(200, 60, 60).stroke_width(1),
        )))
        .map_err(err)?
        .label(label.as_str())
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(200, 60, 60)));
    }
    for s in &chart.series {
        let style = s.color.stroke_width(if s.dashed { 1 } else { 2 });
        let ends = s.breaks.iter().copied().chain([s.points.len()]);
        let mut start = 0;
        for (k, end) in ends.enumerate() {
            // segment by segment: a thick polyline's mitred joins draw spikes far beyond the
            // data at its sharp peaks (a normal force drawn below zero)
            let segments = s.points[start..end]
                .windows(2)
                .map(|w| PathElement::new(vec![w[0], w[1]], style));
            let pieces = c.draw_series(segments).map_err(err)?;
            if k == 0 {
                pieces
                    .label(s.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
            start = end;
        }
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    Ok(())
}

fn series(records: &[Record], name: &str, color: RGBColor, f: impl Fn(&Record) -> f64) -> Series {
    let every = (records.len() / 4000).max(1);
    Series {
        name: name.into(),
        color,
        points: records
            .iter()
            .step_by(every)
            .map(|r| (r.t, f(r)))
            .filter(|p| p.1.is_finite())
            .collect(),
        dashed: false,
        breaks: vec![],
    }
}

/// [`series`] broken at every stance change (for coordinates relative to the stance ankle,
/// which jump there).
fn stepwise(records: &[Record], name: &str, color: RGBColor, f: impl Fn(&Record) -> f64) -> Series {
    let every = (records.len() / 4000).max(1);
    let mut out = series(records, name, color, |_| 0.0);
    out.points.clear();
    let mut step = records.first().map_or(0, |r| r.step);
    for (k, r) in records.iter().enumerate() {
        if r.step != step {
            step = r.step;
            out.breaks.push(out.points.len());
        } else if k % every != 0 {
            continue;
        }
        let y = f(r);
        if y.is_finite() {
            out.points.push((r.t, y));
        }
    }
    out.breaks.dedup();
    out
}

/// The times at which a new phase's parameters took effect (at a step start).
fn phase_changes(records: &[Record]) -> Vec<f64> {
    records
        .windows(2)
        .filter(|w| w[0].phase != w[1].phase)
        .map(|w| w[1].t)
        .collect()
}

/// The joints of the stick figure in the absolute floor frame, as polylines: the stance foot
/// from its heel and toe as recorded (turned, on the contact plant, when it turns), the legs
/// and trunk from the plant's body points.
pub fn stick(scenario: &Scenario, r: &Record) -> Vec<Vec<(f64, f64)>> {
    let pts = scenario.plant.body_points(&Trig::new(&r.q));
    let (x0, y0) = (r.stance_x, r.feet.ankle_height);
    let a = |v: [f64; 2]| (v[0] + x0, v[1] + y0);
    let point = |p: usize| (r.feet.position[p][0], r.feet.position[p][1]);
    vec![
        vec![point(0), point(1)],
        vec![(x0, y0), a(pts[0]), a(pts[1]), a(pts[2])],
        vec![a(pts[1]), a(pts[3]), a(pts[4])],
        vec![a(pts[5]), a(pts[6])],
    ]
}

fn draw_walk<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scenario: &Scenario,
    recs: &[Record],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let x_min = recs
        .iter()
        .map(|r| r.stance_x)
        .fold(f64::INFINITY, f64::min)
        - 0.6;
    let x_max = recs
        .iter()
        .map(|r| r.stance_x)
        .fold(f64::NEG_INFINITY, f64::max)
        + 0.9;
    let mut c = ChartBuilder::on(root)
        .caption(
            "Fig. 4 — the walk: every 0.1 s; start, stance changes and end in bold",
            ("sans-serif", 26),
        )
        .margin(16)
        .x_label_area_size(46)
        .y_label_area_size(60)
        .build_cartesian_2d(x_min..x_max, -0.05..2.05)
        .map_err(err)?;
    c.configure_mesh()
        .x_desc("floor position x (m)")
        .y_desc("height y (m)")
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(err)?;
    let floor = scenario.floor().outline(x_min, x_max);
    c.draw_series(std::iter::once(PathElement::new(
        floor.into_iter().map(|[x, h]| (x, h)).collect::<Vec<_>>(),
        RGBColor(120, 90, 60).stroke_width(2),
    )))
    .map_err(err)?;
    let dt = recs.get(1).map_or(1e-3, |r| r.t - recs[0].t).max(1e-6);
    let every = ((0.1 / dt).round() as usize).max(1);
    let thin = RGBColor(170, 170, 200).stroke_width(1);
    for r in recs.iter().step_by(every) {
        for line in stick(scenario, r) {
            c.draw_series(std::iter::once(PathElement::new(line, thin)))
                .map_err(err)?;
        }
    }
    let mut bold: Vec<&Record> = vec![&recs[0]];
    for w in recs.windows(2) {
        if w[0].step != w[1].step {
            bold.push(&w[1]);
        }
    }
    bold.extend(recs.last());
    for r in bold {
        for line in stick(scenario, r) {
            c.draw_series(std::iter::once(PathElement::new(
                line,
                BLACK.stroke_width(3),
            )))
            .map_err(err)?;
        }
    }
    Ok(())
}

/// Draws the four figures into `dir`; returns the files written.
pub fn write(scenario: &Scenario, run: &[Record], dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    register_font();
    if run.is_empty() {
        return Ok(vec![]);
    }
    let mut files = Vec::new();
    files.extend(both!(dir, "fig4_walk", (2400, 620), |root| draw_walk(
        &root, scenario, run
    )));
    let p = scenario.plant.parameters();
    let changes = phase_changes(run);
    let fig5 = Chart {
        title: "Fig. 5 — x of ZMP and centre of mass, relative to the stance ankle".into(),
        y_label: "x (m)".into(),
        series: vec![
            series(run, "ZMP", RGBColor(30, 90, 200), |r| r.zmp_x),
            series(run, "CM", RGBColor(20, 150, 60), |r| r.cm[0]),
        ],
        levels: vec![
            (p.footprint_min, format!("footprint {} m", p.footprint_min)),
            (p.footprint_max, format!("footprint {} m", p.footprint_max)),
        ],
        phase_changes: changes.clone(),
    };
    files.extend(both!(dir, "fig5_zmp_cm", (1400, 600), |root| draw_chart(
        &root, &fig5
    )));
    let mut fig6_series = vec![
        series(run, "pelvis", RGBColor(30, 90, 200), |r| r.pelvis[2]),
        series(run, "CM", RGBColor(20, 150, 60), |r| r.cm[2]),
    ];
    if scenario.tracking.is_none() {
        let mut commanded = series(run, "commanded speed", RGBColor(200, 60, 60), |r| {
            scenario.phases[r.phase].task.speed
        });
        commanded.dashed = true;
        fig6_series.push(commanded);
    }
    let fig6 = Chart {
        title: "Fig. 6 — horizontal velocities of pelvis and centre of mass".into(),
        y_label: "vx (m/s)".into(),
        series: fig6_series,
        levels: vec![],
        phase_changes: changes.clone(),
    };
    files.extend(both!(dir, "fig6_velocities", (1400, 600), |root| {
        draw_chart(&root, &fig6)
    }));
    let fig7 = Chart {
        title: "Fig. 7 — torques in the stance-leg joints 1, 2, 3".into(),
        y_label: "torque (N m)".into(),
        series: vec![
            series(run, "T1 stance ankle", RGBColor(30, 90, 200), |r| {
                r.torques[0]
            }),
            series(run, "T2 stance knee", RGBColor(20, 150, 60), |r| {
                r.torques[1]
            }),
            series(run, "T3 stance hip", RGBColor(200, 120, 20), |r| {
                r.torques[2]
            }),
        ],
        levels: vec![],
        phase_changes: changes.clone(),
    };
    files.extend(both!(dir, "fig7_torques", (1400, 600), |root| draw_chart(
        &root, &fig7
    )));
    let fig8 = limits_chart(scenario, run, changes.clone());
    files.extend(both!(dir, "fig8_limits", (1400, 600), |root| draw_chart(
        &root, &fig8
    )));
    let fig9 = contact_chart(run, changes.clone());
    files.extend(both!(dir, "fig9_contact", (1400, 600), |root| draw_chart(
        &root, &fig9
    )));
    if scenario.tracking.is_some() {
        let panels = tracking_charts(run, &changes);
        files.extend(both!(dir, "fig10_tracking", (1800, 1500), |root| {
            draw_panels(&root, &panels)
        }));
    }
    Ok(files)
}

/// The charts in a grid of two columns.
fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    charts: &[Chart],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let rows = charts.len().div_ceil(2);
    for (area, chart) in root.split_evenly((rows, 2)).iter().zip(charts) {
        draw_chart(area, chart)?;
    }
    Ok(())
}

/// Along a reference (`biped track`): each task coordinate as the robot moved (solid) beside
/// the reference it followed (thin), with the run's RMS error in the title.
fn tracking_charts(run: &[Record], changes: &[f64]) -> Vec<Chart> {
    (0..controller::DOF)
        .map(|i| {
            let name = simulation::POSITION_COLUMNS[i];
            let unit = if i == 2 || i == 5 { "rad" } else { "m" };
            let errors: Vec<f64> = run
                .iter()
                .filter_map(|r| r.reference.map(|x| r.task.position[i] - x.position[i]))
                .collect();
            let rms =
                (errors.iter().map(|e| e * e).sum::<f64>() / errors.len().max(1) as f64).sqrt();
            let mut reference = stepwise(run, "reference", RGBColor(200, 60, 60), |r| {
                r.reference.map_or(f64::NAN, |x| x.position[i])
            });
            reference.dashed = true;
            Chart {
                title: format!(
                    "Fig. 10 — {name}: robot and reference (RMS error {rms:.2e} {unit})"
                ),
                y_label: format!("{name} ({unit})"),
                series: vec![
                    reference,
                    stepwise(run, "robot", RGBColor(30, 90, 200), |r| r.task.position[i]),
                ],
                levels: vec![],
                phase_changes: changes.to_vec(),
            }
        })
        .collect()
}

/// The floor's forces on the feet: the normal force at each heel and toe and the total
/// tangential force (on the rigid-foot plant, the stance foot's reaction split between its
/// heel and toe with the same resultant and moment).
fn contact_chart(run: &[Record], changes: Vec<f64>) -> Chart {
    // broken at the leg exchanges: the stance and swing labels change feet there
    let point = |name: &str, color: RGBColor, p: usize| {
        stepwise(run, name, color, move |r: &Record| r.feet.force[p][1])
    };
    let mut tangential = series(run, "total tangential F_x", RGBColor(120, 120, 120), |r| {
        r.feet.force.iter().map(|f| f[0]).sum()
    });
    tangential.dashed = true;
    Chart {
        title: "Fig. 9 — the floor's forces on the feet: normal force at heel and toe".into(),
        y_label: "force (N)".into(),
        series: vec![
            point("stance heel", RGBColor(30, 90, 200), 0),
            point("stance toe", RGBColor(20, 150, 60), 1),
            point("swing heel", RGBColor(200, 120, 20), 2),
            point("swing toe", RGBColor(150, 40, 150), 3),
            tangential,
        ],
        levels: vec![],
        phase_changes: changes,
    }
}

/// Each limit's use as a ratio, 1 at the limit: the largest |T_i| / T_max,i, |F_x| / (μ F_y),
/// F_min / F_y and the knee's flexion limit over the smaller knee flexion (clipped to [−2, 2]:
/// a knee straighter than its limit shows above 1, one bent backwards below 0).
fn limits_chart(scenario: &Scenario, run: &[Record], changes: Vec<f64>) -> Chart {
    let p = scenario.plant.parameters();
    let c = &scenario.controller.constraints;
    let f_min = c.min_vertical * p.total_mass * p.gravity;
    let knee = p.limits.knee.angle[0];
    let sign = controller::JointLimits::anatomical_sign;
    Chart {
        title: "Fig. 8 — limits used (1: at the limit)".into(),
        y_label: "fraction of the limit".into(),
        series: vec![
            series(run, "max |T_i| / T_max,i", RGBColor(200, 120, 20), |r| {
                (0..controller::DOF)
                    .map(|k| r.torques[k].abs() / p.limits.joint(k).torque)
                    .fold(0.0, f64::max)
            }),
            series(run, "|F_x| / (μ F_y)", RGBColor(30, 90, 200), |r| {
                r.fx.abs() / (c.friction * r.fy)
            }),
            series(run, "F_min / F_y", RGBColor(20, 150, 60), |r| f_min / r.fy),
            series(
                run,
                "knee limit / knee flexion",
                RGBColor(150, 40, 150),
                |r| {
                    let flexion = (sign(1) * r.q[1]).min(sign(4) * r.q[4]);
                    (knee / flexion).clamp(-2.0, 2.0)
                },
            ),
        ],
        levels: vec![(1.0, "limit".into())],
        phase_changes: changes,
    }
}
