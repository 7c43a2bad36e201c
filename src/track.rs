//! `biped track`: the controller along an existing trajectory (the paper's "local control
//! along an existing trajectory"), with `walk`'s outputs.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use simulation::{Overrides, Reference};

use crate::error::CliError;

/// Arguments of `biped track`.
#[derive(Args, Debug)]
pub struct TrackArgs {
    /// The reference (CSV with a header: t, the six task coordinates and their rates, optional
    /// accelerations and stance changes; README "Tracking" lists the columns). A walk's
    /// trajectory.csv is one.
    #[arg(long)]
    reference: PathBuf,
    /// The scenario giving the robot, the controller's settings and the plant (default: the
    /// bundled scenarios/paper.toml); its duration, initial state and phases are the
    /// reference's.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// The horizon H of the tracking law, s: eq. (5) aims at the reference's state H ahead
    /// (error dynamics with natural frequency √6/H and damping 0.82).
    #[arg(long, default_value_t = controller::TRACKING_HORIZON)]
    horizon: f64,
    /// Play the reference this many times slower (t × S, rates / S, accelerations / S²; 0.8
    /// plays it faster), from 0.25 to 4.
    #[arg(long, default_value_t = 1.0)]
    time_scale: f64,
    /// Output folder, created if missing.
    #[arg(long, default_value = "out-track")]
    out: PathBuf,
    /// Override the scenario's projection operator (as `walk --projection`).
    #[arg(long)]
    projection: Option<String>,
    /// Override the scenario's plant type: rigid-foot or contact.
    #[arg(long)]
    plant: Option<String>,
    /// Write one row of trajectory.csv every N ticks.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    record_every: u64,
    /// Do not draw the figures and walk.html.
    #[arg(long)]
    no_figures: bool,
}

/// Runs `biped track`.
pub fn run(args: &TrackArgs) -> Result<(), CliError> {
    let overrides = Overrides {
        projection: args.projection.clone(),
        plant_type: args.plant.clone(),
        ..Overrides::default()
    };
    let base = crate::walk::scenario_or_paper(args.scenario.as_deref(), &overrides)?;
    let output = args.out.join("trajectory.csv");
    if same_file(&output, &args.reference) {
        return Err(CliError::Flag {
            flag: "--out",
            value: args.out.display().to_string(),
            reason: format!(
                "the run's trajectory.csv would overwrite the reference {}; choose another folder",
                args.reference.display()
            ),
        });
    }
    let reference = Reference::from_path(&args.reference)?
        .time_scaled(args.time_scale)
        .ok_or_else(|| CliError::Flag {
            flag: "--time-scale",
            value: args.time_scale.to_string(),
            reason: "must be from 0.25 to 4".into(),
        })?;
    let reference = Arc::new(reference);
    let scenario = base.tracking(reference, args.horizon)?;
    crate::walk::write_run(&scenario, &args.out, args.record_every, args.no_figures)
}

/// Whether `a` and `b` name the same existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}
