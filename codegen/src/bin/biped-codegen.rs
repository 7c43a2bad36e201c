//! `biped-codegen`: writes the generated Rust of any model file and reports its size and timing.
//!
//! ```text
//! cargo run --release -p biped-codegen -- --model models/paper.toml --out paper.rs --stats
//! cargo run --release -p biped-codegen -- --models models --out-dir controller/generated
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use biped_codegen::{Model, generate, optimize::Settings, write};
use clap::Parser;

/// Derive, optimise and emit the Kane equations, task kinematics and ZMP coefficients of a biped
/// model file as flat Rust.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// The model file (TOML), e.g. models/paper.toml.
    #[arg(long, required_unless_present = "models", conflicts_with = "models")]
    model: Option<PathBuf>,
    /// Every `*.toml` of this folder, written with the index `models.rs` into `--out-dir` (the
    /// committed code of controller/generated/).
    #[arg(long, requires = "out_dir")]
    models: Option<PathBuf>,
    /// The folder for `--models`.
    #[arg(long)]
    out_dir: Option<PathBuf>,
    /// Where to write the generated Rust; without it, the source goes to standard output.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print per-function operation counts and the derive/optimise/emit times to standard error.
    #[arg(long)]
    stats: bool,
    /// Horner-scheme iterations of Symbolica's optimiser.
    #[arg(long, default_value_t = Settings::default().horner_iterations)]
    horner_iterations: usize,
    /// Horner-scheme iterations for tick_terms, mass_matrix and forces (the real-time path).
    #[arg(long, default_value_t = Settings::default().hot_horner_iterations)]
    hot_horner_iterations: usize,
}

fn main() -> ExitCode {
    let args = Args::parse();
    biped_codegen::hide_banner();
    if let (Some(models), Some(out_dir)) = (&args.models, &args.out_dir) {
        return match biped_codegen::write_models(models, out_dir) {
            Ok(generated) => {
                if args.stats {
                    for g in &generated {
                        eprint!("{}", g.report());
                    }
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let Some(model) = &args.model else {
        eprintln!("error: give --model FILE or --models DIR --out-dir DIR");
        return ExitCode::FAILURE;
    };
    let result = Model::from_path(model)
        .map_err(biped_codegen::CodegenError::from)
        .and_then(|model| {
            let settings = Settings {
                horner_iterations: args.horner_iterations,
                hot_horner_iterations: args.hot_horner_iterations,
                ..Settings::default()
            };
            generate(&model, &settings)
        });
    let generated = match result {
        Ok(g) => g,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if args.stats {
        eprint!("{}", generated.report());
    }
    match &args.out {
        Some(path) => {
            if let Err(e) = write(path, &generated.source) {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
            if args.stats {
                eprintln!("wrote {}", path.display());
            }
        }
        None => print!("{}", generated.source),
    }
    ExitCode::SUCCESS
}
