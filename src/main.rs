//! `biped`: runs the experiment of Kondak & Hommel sec. 6 and inspects the generated models.
//!
//! ```text
//! biped walk [--scenario FILE] [--out DIR] [--projection NAME] [--rate HZ]
//! biped eval --model NAME (--state FILE.json | --q .. --w .. [--dw ..])
//! biped scenario --print-default
//! ```

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use controller::blocks::nonlinear_ctrl::Projection;
use controller::simulation::{run::simulate, scenario::Scenario, summary::Summary};

mod eval;
mod output;

/// Stable biped walking after Kondak & Hommel: the controller of Fig. 2 on symbolically
/// generated dynamics.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate a scenario (default: the paper's experiment) and write trajectory.csv,
    /// summary.json, the figures fig4..fig7 (SVG, PNG) and walk.html into the output folder
    /// (existing files there are overwritten).
    Walk {
        /// The scenario file (TOML). Default: the bundled scenarios/paper.toml.
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Output folder, created if missing.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Override the scenario's projection operator: perpendicular, scale, single,
        /// swing-protected or off.
        #[arg(long)]
        projection: Option<String>,
        /// Override the scenario's controller rate, Hz.
        #[arg(long)]
        rate: Option<f64>,
        /// Do not draw the figures and walk.html.
        #[arg(long)]
        no_figures: bool,
    },
    /// Evaluate a generated model at a state and print M, f, J, J̇ω, ZMP coefficients, centre
    /// of mass (and with --dw the ZMP and the inverse-dynamics torques) as JSON.
    Eval(eval::EvalArgs),
    /// Scenario files.
    Scenario {
        /// Print the annotated default scenario (a starting point for new ones).
        #[arg(long)]
        print_default: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Walk {
            scenario,
            out,
            projection,
            rate,
            no_figures,
        } => walk(
            scenario.as_deref(),
            &out,
            projection.as_deref(),
            rate,
            !no_figures,
        ),
        Command::Eval(args) => eval::run(&args),
        Command::Scenario { print_default } => {
            if print_default {
                print!("{}", controller::simulation::scenario::PAPER);
                Ok(())
            } else {
                Err("nothing to do: use `biped scenario --print-default`".into())
            }
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn walk(
    scenario: Option<&Path>,
    out: &Path,
    projection: Option<&str>,
    rate: Option<f64>,
    figures: bool,
) -> Result<(), String> {
    let mut s = match scenario {
        Some(path) => Scenario::from_path(path).map_err(|e| e.to_string())?,
        None => Scenario::paper(),
    };
    if let Some(name) = projection {
        s.controller.projection = Projection::from_name(name).ok_or_else(|| {
            format!("--projection {name:?}: must be one of perpendicular, scale, single, swing-protected, off")
        })?;
    }
    if let Some(hz) = rate {
        if !(hz.is_finite() && (50.0..=1e6).contains(&hz)) {
            return Err(format!(
                "--rate {hz}: must be a rate in Hz between 50 and 1e6"
            ));
        }
        s.rate = hz;
    }
    std::fs::create_dir_all(out)
        .map_err(|e| format!("{}: cannot create the output folder: {e}", out.display()))?;
    let run = {
        use std::io::IsTerminal;
        // a progress bar when a person watches (stdout is a terminal)
        let bar = std::io::stdout().is_terminal().then(|| {
            let bar = indicatif::ProgressBar::new(1000);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "simulating {bar:40} {percent:>3}% ({elapsed})",
            ) {
                bar.set_style(style);
            }
            bar
        });
        let run = simulate(&s, |fraction| {
            if let Some(bar) = &bar {
                bar.set_position((fraction * 1000.0) as u64);
            }
        });
        if let Some(bar) = bar {
            bar.finish_and_clear();
        }
        run
    };
    let csv_path = out.join("trajectory.csv");
    let file = std::fs::File::create(&csv_path)
        .map_err(|e| format!("{}: cannot write: {e}", csv_path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    output::csv::write(&run, &mut w)
        .and_then(|()| w.flush())
        .map_err(|e| format!("{}: cannot write: {e}", csv_path.display()))?;
    let summary = Summary::new(&s, &run);
    let json_path = out.join("summary.json");
    let json = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    std::fs::write(&json_path, json + "\n")
        .map_err(|e| format!("{}: cannot write: {e}", json_path.display()))?;
    print!("{}", summary.text());
    println!("wrote {} and {}", csv_path.display(), json_path.display());
    if figures {
        let files = output::figures::write(&s, &run, out)?;
        let html = output::animation::write(&s, &run, out, 0.02)?;
        println!(
            "wrote {} figure files (fig4..fig7, SVG and PNG) and {}",
            files.len(),
            html.display()
        );
    }
    Ok(())
}
