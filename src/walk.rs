//! `biped walk`: one scenario simulated, its trajectory streamed to CSV as it runs, then the
//! summary, the figures and the animation from bounded state (a record of at most
//! [`FIGURE_RECORDS`] rows).

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use simulation::{Observer, Overrides, Record, Recorded, Scenario, Summary, simulate};

use crate::error::CliError;
use crate::output;

/// The largest trajectory.csv `walk` writes, bytes.
pub const MAX_CSV_BYTES: u64 = 1 << 30;

/// Records kept for the figures and the animation (decimated evenly beyond that).
pub const FIGURE_RECORDS: usize = 20_000;

/// Arguments of `biped walk`.
#[derive(Args, Debug)]
pub struct WalkArgs {
    /// The scenario file (TOML). Default: the bundled scenarios/paper.toml.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Output folder, created if missing.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Override the scenario's projection operator: constrained, perpendicular, scale, single,
    /// swing-protected or off.
    #[arg(long)]
    projection: Option<String>,
    /// Override the scenario's controller rate, Hz (validated as the file's).
    #[arg(long)]
    rate: Option<f64>,
    /// Override the scenario's plant integrator steps per controller tick (the rigid-foot
    /// plant; the contact plant's step is `contact.step`).
    #[arg(long)]
    substeps: Option<u32>,
    /// Override the scenario's plant type: rigid-foot (the stance foot welded to the floor,
    /// the paper's assumption) or contact (the free biped on a compliant floor).
    #[arg(long)]
    plant: Option<String>,
    /// Override the scenario's task ramp: the largest change of the walking speed from one
    /// step to the next, m/s (0: the paper's rule, a new speed whole at the next step).
    #[arg(long)]
    task_ramp: Option<f64>,
    /// Write one row of trajectory.csv every N ticks (the summary still sees every tick).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    record_every: u64,
    /// Do not draw the figures and walk.html.
    #[arg(long)]
    no_figures: bool,
}

/// Runs `biped walk`.
pub fn run(args: &WalkArgs) -> Result<(), CliError> {
    let overrides = Overrides {
        projection: args.projection.clone(),
        rate: args.rate,
        substeps: args.substeps,
        plant_type: args.plant.clone(),
        task_ramp: args.task_ramp,
    };
    let scenario = scenario_or_paper(args.scenario.as_deref(), &overrides)?;
    write_run(&scenario, &args.out, args.record_every, args.no_figures)
}

/// The scenario file `path` (default: the bundled scenarios/paper.toml) with `overrides`.
pub fn scenario_or_paper(path: Option<&Path>, overrides: &Overrides) -> Result<Scenario, CliError> {
    Ok(match path {
        Some(path) => Scenario::from_path_with(path, overrides)?,
        None => Scenario::from_toml_with(
            simulation::PAPER,
            Path::new("scenarios/paper.toml"),
            overrides,
        )?,
    })
}

/// Simulates `scenario` and writes a run's outputs into `out`: trajectory.csv (one row in
/// `record_every` ticks), summary.json and, unless `no_figures`, the figures and walk.html;
/// the summary to stdout. `biped walk` and `biped track` both.
pub fn write_run(
    scenario: &Scenario,
    out: &Path,
    record_every: u64,
    no_figures: bool,
) -> Result<(), CliError> {
    check_output_size(scenario, record_every)?;
    crate::create_folder(out)?;
    let csv_path = out.join("trajectory.csv");
    let file = std::fs::File::create(&csv_path).map_err(|e| CliError::Write {
        path: csv_path.clone(),
        message: e.to_string(),
    })?;
    let rows = scenario.ticks() + 1;
    let mut observer = WalkObserver {
        statistics: simulation::Statistics::new(scenario),
        csv: output::csv::Writer::new(
            std::io::BufWriter::new(file),
            record_every,
            scenario.tracking.is_some(),
        ),
        // with --no-figures nothing needs the rows: keep one in more than there are
        figures: Recorded::every(if no_figures {
            rows + 1
        } else {
            rows.div_ceil(FIGURE_RECORDS)
        }),
        bar: progress_bar(),
    };
    let run = simulate(scenario, &mut observer);
    if let Some(bar) = &observer.bar {
        bar.finish_and_clear();
    }
    observer.csv.finish().map_err(|e| CliError::Write {
        path: csv_path.clone(),
        message: e.to_string(),
    })?;
    let summary = Summary::new(scenario, &run, &observer.statistics);
    let json_path = out.join("summary.json");
    let json = serde_json::to_string_pretty(&summary).map_err(|e| CliError::Write {
        path: json_path.clone(),
        message: e.to_string(),
    })?;
    std::fs::write(&json_path, json + "\n").map_err(|e| CliError::Write {
        path: json_path.clone(),
        message: e.to_string(),
    })?;
    crate::say(&summary.text());
    crate::say(&format!(
        "wrote {} and {}\n",
        csv_path.display(),
        json_path.display()
    ));
    if !no_figures {
        let records = &observer.figures.records;
        let files = output::figures::write(scenario, records, out)?;
        let html = output::animation::write(scenario, records, out, 0.02)?;
        crate::say(&format!(
            "wrote {} figure files (fig4..fig{}, SVG and PNG) and {}\n",
            files.len(),
            if scenario.tracking.is_some() { 10 } else { 9 },
            html.display()
        ));
    }
    Ok(())
}

/// Refuses a trajectory larger than [`MAX_CSV_BYTES`] before the run.
fn check_output_size(scenario: &Scenario, every: u64) -> Result<(), CliError> {
    let rows = (scenario.ticks() as u64).div_ceil(every) + 1;
    let bytes = rows.saturating_mul(output::csv::BYTES_PER_ROW);
    if bytes <= MAX_CSV_BYTES {
        return Ok(());
    }
    let max_rows = MAX_CSV_BYTES / output::csv::BYTES_PER_ROW;
    Err(CliError::OutputTooLarge {
        bytes,
        rows,
        every,
        limit: MAX_CSV_BYTES,
        needed: (scenario.ticks() as u64).div_ceil(max_rows.saturating_sub(1).max(1)),
    })
}

/// A progress bar when a person watches (stdout is a terminal).
fn progress_bar() -> Option<indicatif::ProgressBar> {
    progress_bar_of(1000)
}

/// A progress bar of `total` units when stdout is a terminal.
pub(crate) fn progress_bar_of(total: u64) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    std::io::stdout().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(total);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("simulating {bar:40} {percent:>3}% ({elapsed})")
        {
            bar.set_style(style);
        }
        bar
    })
}

/// Where `walk` sends the records: the CSV as they come, a bounded record for the figures.
struct WalkObserver<W: Write> {
    statistics: simulation::Statistics,
    csv: output::csv::Writer<W>,
    figures: Recorded,
    bar: Option<indicatif::ProgressBar>,
}

impl<W: Write> Observer for WalkObserver<W> {
    fn record(&mut self, record: &Record) {
        self.statistics.observe(record);
        self.csv.record(record);
        self.figures.record(record);
    }

    fn progress(&mut self, fraction: f64) {
        if let Some(bar) = &self.bar {
            bar.set_position((fraction * 1000.0) as u64);
        }
    }
}
