//! # biped-codegen
//!
//! Build-time code generator for the planar 7-body biped of Kondak & Hommel, "Control Algorithm
//! for Stable Walking of Biped Robots". From a model file (`models/*.toml`) it derives with
//! Symbolica, symbolically:
//!
//! 1. the forward kinematics of the six task coordinates (geometric gait parameters),
//! 2. their Jacobian J and J̇ω (p̈ = J ω̇ + J̇ω),
//! 3. Kane's equations M(q) ω̇ = f(q, ω) + T (paper eq. 1),
//! 4. the ground-reaction and zero-moment-point coefficients (eq. 7), the centre of mass,
//!    the energy and the stick-figure points;
//!
//! optimises them with Symbolica's evaluator (Horner schemes, common-subexpression elimination)
//! and emits flat, allocation-free, `no_std`-compatible Rust through quote, syn and prettyplease.
//!
//! The pipeline is model file → [`Model`] → [`ir::derive`] (symbolic IR) → [`optimize`]
//! (SSA programs) → [`emit`] (tokens) → source text. [`generate`] runs it for one model,
//! [`write_models`] for a build script.
//!
//! Symbolica without a license key runs restricted to one thread per user, machine-wide:
//! call this crate from one thread of one process at a time. A `SYMBOLICA_LICENSE` key lifts
//! the restriction.

#![deny(missing_docs)]
// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod emit;
pub mod error;
pub mod ir;
pub mod model;
pub mod optimize;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

pub use error::{CodegenError, ModelError};
pub use model::Model;

use emit::FunctionStats;

/// The result of generating one model.
#[derive(Debug, Clone)]
pub struct Generated {
    /// The model's name (module name).
    pub name: String,
    /// The complete source of the model's module, with its `// @generated` header.
    pub source: String,
    /// Per-function statistics, in emission order.
    pub functions: Vec<FunctionStats>,
    /// Time spent deriving the expressions.
    pub derive_time: Duration,
    /// Time spent in Symbolica's optimiser.
    pub optimise_time: Duration,
    /// Time spent emitting and pretty-printing.
    pub emit_time: Duration,
}

impl Generated {
    /// Total derive + optimise + emit time.
    pub fn total_time(&self) -> Duration {
        self.derive_time + self.optimise_time + self.emit_time
    }

    /// A table of operation counts per function, and the times.
    pub fn report(&self) -> String {
        let mut s = format!(
            "model `{}`: derive {:.1} ms, optimise {:.1} ms, emit {:.1} ms, total {:.1} ms\n",
            self.name,
            ms(self.derive_time),
            ms(self.optimise_time),
            ms(self.emit_time),
            ms(self.total_time())
        );
        s += &format!(
            "  {:<18} {:>7} {:>6} {:>6} {:>5} {:>5} {:>6}\n",
            "function", "outputs", "adds", "muls", "divs", "trig", "total"
        );
        for f in &self.functions {
            s += &format!(
                "  {:<18} {:>7} {:>6} {:>6} {:>5} {:>5} {:>6}\n",
                f.name,
                f.outputs,
                f.ops.adds,
                f.ops.muls,
                f.ops.divs,
                f.ops.trig,
                f.ops.total()
            );
        }
        s
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// SHA-256 of this generator's sources (`codegen/src`, see
/// [`biped_codegen_header::sources_sha256`]), as written into every generated file's header;
/// "unknown" where the sources are not on this machine (an installed binary).
pub fn generator_sha256() -> &'static str {
    static DIGEST: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    DIGEST.get_or_init(|| {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        biped_codegen_header::sources_sha256(&src).unwrap_or_else(|_| "unknown".into())
    })
}

/// Hides Symbolica's banner (it would otherwise be printed on the first use). Call before any
/// other function of this crate; it only sets `SYMBOLICA_HIDE_BANNER` in this process.
pub fn hide_banner() {
    // SAFETY: called by the build script / command line before any other thread exists.
    unsafe { std::env::set_var("SYMBOLICA_HIDE_BANNER", "1") };
}

/// Derives, optimises and emits one model.
pub fn generate(model: &Model, settings: &optimize::Settings) -> Result<Generated, CodegenError> {
    let t0 = Instant::now();
    let derivation = ir::derive(model);
    let params = ir::symbols::Symbols::new().parameters();
    let t1 = Instant::now();
    let mut programs = Vec::with_capacity(derivation.functions.len());
    for f in &derivation.functions {
        programs.push(optimize::optimise(&model.name, f, &params, settings)?);
    }
    let t2 = Instant::now();
    let mut items = Vec::new();
    let mut stats = Vec::new();
    for (f, p) in derivation.functions.iter().zip(&programs) {
        let (tokens, s) = emit::function(&model.name, f, p)?;
        items.push(tokens);
        stats.push(s);
    }
    let functions: Vec<&ir::FunctionIr> = derivation.functions.iter().collect();
    items.push(emit::model_items(model, &functions));
    let tokens = quote::quote!(#(#items)*);
    let body = emit::pretty(&model.name, tokens)?;
    let source = header(model, &stats) + body.as_str();
    let t3 = Instant::now();
    Ok(Generated {
        name: model.name.clone(),
        source,
        functions: stats,
        derive_time: t1 - t0,
        optimise_time: t2 - t1,
        emit_time: t3 - t2,
    })
}

fn header(model: &Model, stats: &[FunctionStats]) -> String {
    let file = model
        .source
        .as_ref()
        .and_then(|p| p.file_name())
        .map(|n| format!("models/{}", n.to_string_lossy()))
        .unwrap_or_else(|| "<in-memory model>".into());
    let mut s = biped_codegen_header::Header {
        model_file: file,
        model_sha256: model.source_hash.clone(),
        generator_version: env!("CARGO_PKG_VERSION").into(),
        generator_sha256: generator_sha256().into(),
    }
    .lines();
    s += "//\n\
// The planar 7-body biped of Kondak & Hommel, Fig. 1, derived symbolically with Symbolica.\n\
// Conventions: +x forward, +y up, angles counter-clockwise positive, SI units. Origin: the\n\
// stance ankle O on the floor. q = 0 means every segment vertical (legs straight, trunk\n\
// upright) and both feet level. Joints q1..q6 = stance ankle, stance knee, stance hip, swing\n\
// hip, swing knee, swing ankle (relative angles); the absolute angle of body k is\n\
// θ_k = q1 + ... + qk for k = stance shank, stance thigh, trunk, swing thigh, swing shank,\n\
// swing foot. Every function is straight-line f64 arithmetic: no allocation, no loops, no\n\
// trigonometry (the caller passes the six sines and cosines in `Trig`), no std.\n//\n";
    s += "// Operation counts (adds / muls / divs):\n";
    for f in stats {
        s += &format!(
            "//   {:<18} {:>5} / {:>5} / {:>3}\n",
            f.name, f.ops.adds, f.ops.muls, f.ops.divs
        );
    }
    s += "\n";
    s
}

/// Generates every `*.toml` of `models_dir` into `out_dir` (`NAME.rs` per model and the index
/// `models.rs`). Returns the generated models, sorted by file name.
pub fn write_models(models_dir: &Path, out_dir: &Path) -> Result<Vec<Generated>, CodegenError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(models_dir)
        .map_err(|e| ModelError::Read {
            file: models_dir.to_path_buf(),
            message: e.to_string(),
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    // validate every file before deriving anything, so that a bad file fails fast
    let mut models = Vec::with_capacity(files.len());
    for file in &files {
        models.push(Model::from_path(file)?);
    }
    let mut generated = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for (file, model) in files.iter().zip(models) {
        let stem = file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        if model.name != stem {
            return Err(ModelError::Invalid {
                file: file.clone(),
                field: "name".into(),
                value: format!("{:?}", model.name),
                reason: format!("must equal the file name `{stem}`"),
            }
            .into());
        }
        let g = generate(&model, &optimize::Settings::default())?;
        write(&out_dir.join(format!("{}.rs", g.name)), &g.source)?;
        names.push(g.name.clone());
        generated.push(g);
    }
    write(&out_dir.join("models.rs"), &emit::index_source(&names))?;
    Ok(generated)
}

/// Writes `text` to `path`, creating parent folders.
pub fn write(path: &Path, text: &str) -> Result<(), CodegenError> {
    let fail = |e: std::io::Error| CodegenError::Write {
        file: path.to_path_buf(),
        message: e.to_string(),
    };
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(fail)?;
    }
    std::fs::write(path, text).map_err(fail)
}
