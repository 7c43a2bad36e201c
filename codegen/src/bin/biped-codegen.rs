//! `biped-codegen`: writes the generated Rust of any model file and reports its size and timing.
//!
//! ```text
//! cargo run --release -p biped-codegen -- --model models/paper.toml --out paper.rs --stats
//! cargo run --release -p biped-codegen -- --models models --out-dir controller/generated
//! cargo run --release -p biped-codegen -- --model my.toml --export urdf --out my.urdf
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
    /// Instead of generating code, write the model file's robot as `urdf` or `mjcf` to
    /// `--out` (as `biped export` does for a compiled-in model; no derivation).
    #[arg(long, requires = "model", requires = "out", value_parser = ["urdf", "mjcf"])]
    export: Option<String>,
    /// With --export: `fixed` (the stance foot fixed; URDF's default) or `floating` (MJCF's).
    #[arg(long, requires = "export", value_parser = ["fixed", "floating"])]
    base: Option<String>,
    /// With --export: the foot–floor friction coefficient written for the contacts.
    #[arg(long, requires = "export", default_value_t = 0.6)]
    friction: f64,
}

/// The export's description of a validated model file.
fn export_parameters(m: &Model) -> biped_export::Parameters {
    let segment = |s: &biped_codegen::model::Segment| biped_export::Segment {
        mass: s.mass,
        length: s.length,
        com: s.com,
        inertia: s.inertia,
    };
    let limit = |l: &biped_codegen::model::JointLimit| biped_export::JointLimit {
        angle: l.angle,
        torque: l.torque,
    };
    biped_export::Parameters {
        name: m.name.clone(),
        gravity: m.gravity,
        shank: segment(&m.shank),
        thigh: segment(&m.thigh),
        trunk: segment(&m.trunk),
        foot: biped_export::Foot {
            mass: m.foot.mass,
            com_x: m.foot.com_x,
            com_y: m.foot.com_y,
            inertia: m.foot.inertia,
        },
        footprint: [m.footprint_min, m.footprint_max],
        limits: [
            limit(&m.limits.ankle),
            limit(&m.limits.knee),
            limit(&m.limits.hip),
        ],
    }
}

/// `--export`: the model file's robot as URDF or MJCF.
fn export(args: &Args, path: &std::path::Path, format: &str) -> Result<(), String> {
    use biped_export::{Base, Format};
    let model = Model::from_path(path).map_err(|e| e.to_string())?;
    if !(args.friction.is_finite() && (0.0..=10.0).contains(&args.friction)) {
        return Err(format!(
            "--friction {}: must be a friction coefficient between 0 and 10",
            args.friction
        ));
    }
    let format = if format == "urdf" {
        Format::Urdf
    } else {
        Format::Mjcf
    };
    let base = match (args.base.as_deref(), format) {
        (Some("fixed"), _) | (None, Format::Urdf) => Base::Fixed,
        _ => Base::Floating,
    };
    let robot = biped_export::Robot::new(&export_parameters(&model), args.friction);
    let out = args.out.as_ref().ok_or("--export needs --out FILE")?;
    std::fs::write(out, biped_export::document(&robot, format, base))
        .map_err(|e| format!("{}: cannot write: {e}", out.display()))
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
    if let Some(format) = &args.export {
        return match export(&args, model, format) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        };
    }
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
