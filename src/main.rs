//! `biped`: runs the experiment of Kondak & Hommel sec. 6 and inspects the generated models.
//!
//! ```text
//! biped walk [--scenario FILE] [--out DIR] [--projection NAME] [--rate HZ] [--substeps N]
//!            [--record-every N] [--no-figures]
//! biped track --reference FILE [--scenario FILE] [--horizon S] [--out DIR] [--plant NAME]
//! biped eval --model NAME (--state FILE.json | --q .. --w .. [--dw ..])
//! biped sweep [--step R] [--speed R] [--x NAME=R] [--y NAME=R] [--starts N --seed S]
//!             [--task-ramp V] [--out DIR]
//! biped robustness [--scenario FILE] [--samples N] [--seed S] [--out DIR]
//! biped export --model NAME --format urdf|mjcf [--base fixed|floating] --out FILE
//! biped scenario --print-default
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod error;
mod eval;
mod export;
mod output;
mod robustness;
mod sweep;
mod track;
mod walk;

use error::CliError;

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
    /// summary.json, the figures fig4..fig9 (SVG, PNG) and walk.html into the output folder
    /// (existing files there are overwritten).
    Walk(walk::WalkArgs),
    /// Follow an existing trajectory (a walk's trajectory.csv, motion capture, an optimiser's
    /// output): the paper's control along a reference; writes walk's outputs with the
    /// reference beside the actual motion (fig10_tracking) and the tracking error.
    Track(track::TrackArgs),
    /// Evaluate a generated model at a state and print M, f, J, J̇ω, ZMP coefficients, centre
    /// of mass (and with --dw the ZMP and the inverse-dynamics torques) as JSON.
    Eval(eval::EvalArgs),
    /// Simulate a grid on all cores — step size × speed (one walking phase from the base
    /// scenario's standing start, then a stop), or any two of step, speed, rate, push,
    /// trunk_mass, mass, task_ramp, angle_noise, rate_noise, delay, floor_step, floor_at (--x,
    /// --y), or random standing starts (--starts) — and write sweep.csv and the stability map
    /// (stability_map.svg, .png).
    Sweep(sweep::SweepArgs),
    /// Measure a scenario's robustness: the largest push at the trunk survived forwards and
    /// backwards, the controller rates that walk, the share of random standing starts that
    /// complete, the largest sensor delay and noise survived; writes robustness.json.
    Robustness(robustness::RobustnessArgs),
    /// Write a generated model as URDF (ROS, Pinocchio) or MJCF (MuJoCo): the same bodies,
    /// joints q1..q6, limits and the feet's heels and toes, for other tools.
    Export(export::ExportArgs),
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
        Command::Walk(args) => walk::run(&args),
        Command::Track(args) => track::run(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Export(args) => export::run(&args),
        Command::Robustness(args) => robustness::run(&args),
        Command::Scenario { print_default } => {
            if print_default {
                say(simulation::PAPER);
                Ok(())
            } else {
                Err(CliError::Usage(
                    "nothing to do: use `biped scenario --print-default`",
                ))
            }
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            use std::io::Write;
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Writes `text` to standard output; a closed pipe (`biped walk | head`) is not an error.
fn say(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().write_all(text.as_bytes());
}

/// The generated model named by `--model`.
fn model_named(name: &str) -> Result<&'static dyn controller::BipedModel, CliError> {
    controller::models::by_name(name).ok_or_else(|| CliError::Flag {
        flag: "--model",
        value: format!("{name:?}"),
        reason: format!(
            "no such model; the generated models are: {}",
            controller::models::names().collect::<Vec<_>>().join(", ")
        ),
    })
}

/// The output folder, created if missing.
fn create_folder(out: &std::path::Path) -> Result<(), CliError> {
    std::fs::create_dir_all(out).map_err(|source| CliError::CreateFolder {
        path: PathBuf::from(out),
        source,
    })
}
