//! The stability map of `biped sweep`: step size × speed, one cell per run coloured by its
//! outcome (the kind of fall told apart), the paper's two operating points (0.4 m at 0.4 m/s,
//! 0.8 m at 0.8 m/s) marked, the legend beside the map.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::figures::{both, err, register_font};
use crate::error::CliError;
use crate::sweep::{Axis, AxisValues, SweepRun};

/// The categories of [`SweepRun::category`] in the legend's order, with their colours.
/// The contact plant's physical falls (foot tipped or slipped, toppled, a body on the floor,
/// airborne) have their own.
const CATEGORIES: [(&str, RGBColor); 14] = [
    ("walks", RGBColor(60, 170, 80)),
    ("walks, off speed", RGBColor(160, 215, 120)),
    ("walks, not at rest", RGBColor(140, 150, 50)),
    ("walks, knee past straight", RGBColor(230, 190, 40)),
    ("falls: tipping", RGBColor(215, 70, 55)),
    ("falls: collapse", RGBColor(140, 30, 30)),
    ("falls: lift-off", RGBColor(130, 70, 170)),
    ("falls: foot-tipped", RGBColor(240, 140, 60)),
    ("falls: foot-slipped", RGBColor(60, 130, 210)),
    ("falls: toppled", RGBColor(200, 90, 160)),
    ("falls: body-on-floor", RGBColor(110, 60, 30)),
    ("falls: airborne", RGBColor(120, 200, 220)),
    ("refused", RGBColor(170, 170, 170)),
    ("other failure", RGBColor(60, 60, 60)),
];

/// The legend entry of a run's category.
fn entry(category: &str) -> usize {
    CATEGORIES
        .iter()
        .position(|(c, _)| *c == category)
        .unwrap_or(CATEGORIES.len() - 1)
}

/// Writes stability_map.svg and stability_map.png into `dir`.
pub fn write(
    runs: &[SweepRun],
    x: &AxisValues,
    y: &AxisValues,
    dir: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    register_font();
    Ok(both!(dir, "stability_map", (1300, 800), |root| draw(
        &root, runs, x, y
    )))
}

/// Half the spacing of an axis' values (0.05 for a single value).
fn half(values: &[f64]) -> f64 {
    if values.len() > 1 {
        0.5 * (values[1] - values[0])
    } else {
        0.05
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: &[SweepRun],
    xs: &AxisValues,
    ys: &AxisValues,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let (area, legend) = root.split_horizontally(1000);
    let (steps, speeds) = (&ys.values, &xs.values);
    let (hs, hv) = (half(steps), half(speeds));
    let x = (speeds[0] - hv)..(speeds[speeds.len() - 1] + hv);
    let y = (steps[0] - hs)..(steps[steps.len() - 1] + hs);
    let caption = if xs.axis.is_gait() || ys.axis.is_gait() {
        "Stability map: one walking phase from standing, then a stop".to_string()
    } else {
        "Stability map: the base scenario's experiment".to_string()
    };
    let paper = xs.axis == Axis::Speed && ys.axis == Axis::Step;
    let mut chart = ChartBuilder::on(&area)
        .caption(caption, ("sans-serif", 26))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(xs.axis.label())
        .y_desc(ys.axis.label())
        .label_style(("sans-serif", 18))
        .draw()
        .map_err(err)?;
    let mut counts = [0usize; CATEGORIES.len()];
    let cells: Vec<_> = runs
        .iter()
        .map(|r| {
            let k = entry(&r.category());
            counts[k] += 1;
            Rectangle::new(
                [
                    (r.x - 0.96 * hv, r.y - 0.96 * hs),
                    (r.x + 0.96 * hv, r.y + 0.96 * hs),
                ],
                CATEGORIES[k].1.filled(),
            )
        })
        .collect();
    chart.draw_series(cells).map_err(err)?;
    // the paper's operating points, on the step × speed map
    if paper {
        chart
            .draw_series(
                [(0.4, 0.4), (0.8, 0.8)]
                    .into_iter()
                    .map(|(v, s)| Circle::new((v, s), 9, BLACK.stroke_width(3))),
            )
            .map_err(err)?;
    }
    draw_legend(&legend, &counts, paper)
}

/// The legend of `counts` (per [`CATEGORIES`]) in `legend`, and the paper's points if `paper`.
fn draw_legend<DB: DrawingBackend>(
    legend: &DrawingArea<DB, Shift>,
    counts: &[usize; CATEGORIES.len()],
    paper: bool,
) -> Result<(), String> {
    let font = ("sans-serif", 18).into_font();
    let mut y = 90;
    for (k, (name, colour)) in CATEGORIES.iter().enumerate() {
        legend
            .draw(&Rectangle::new([(10, y - 9), (28, y + 9)], colour.filled()))
            .map_err(err)?;
        legend
            .draw(&Text::new(
                format!("{name} ({})", counts[k]),
                (38, y - 9),
                font.clone(),
            ))
            .map_err(err)?;
        y += 32;
    }
    if paper {
        legend
            .draw(&Circle::new((19, y), 8, BLACK.stroke_width(3)))
            .map_err(err)?;
        legend
            .draw(&Text::new(
                "the paper's operating points",
                (38, y - 9),
                font,
            ))
            .map_err(err)?;
    }
    Ok(())
}

/// Writes stability_map.svg and stability_map.png of runs placed at their own (x, y) — the
/// random standing starts of `biped sweep --starts`, swing ankle x × pelvis x — titled `title`.
pub fn write_scatter(runs: &[SweepRun], title: &str, dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    register_font();
    Ok(both!(dir, "stability_map", (1300, 800), |root| {
        draw_scatter(&root, runs, title)
    }))
}

fn draw_scatter<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    runs: &[SweepRun],
    title: &str,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let (area, legend) = root.split_horizontally(1000);
    let range = |f: fn(&SweepRun) -> f64| {
        let (lo, hi) = runs
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if lo.is_finite() {
            let pad = 0.05 * (hi - lo) + 0.01;
            (lo - pad)..(hi + pad)
        } else {
            -1.0..1.0
        }
    };
    let mut chart = ChartBuilder::on(&area)
        .caption(title, ("sans-serif", 24))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(range(|r| r.x), range(|r| r.y))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("swing ankle x at the start (m, relative to the stance ankle)")
        .y_desc("pelvis x at the start (m)")
        .label_style(("sans-serif", 18))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()
        .map_err(err)?;
    let mut counts = [0usize; CATEGORIES.len()];
    let dots: Vec<_> = runs
        .iter()
        .map(|r| {
            let k = entry(&r.category());
            counts[k] += 1;
            Circle::new((r.x, r.y), 7, CATEGORIES[k].1.filled())
        })
        .collect();
    chart.draw_series(dots).map_err(err)?;
    draw_legend(&legend, &counts, false)
}
