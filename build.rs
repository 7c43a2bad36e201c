//! Build script of the `controller` crate (controller/Cargo.toml: `build = "../build.rs"`).
//!
//! The generated code of every `models/*.toml` is committed in `controller/generated/` (one
//! `NAME.rs` per model and the index `models.rs`, each with the SHA-256 of its model file and of
//! the generator's sources in its header). This script puts the code for the build into OUT_DIR,
//! where `controller/src/models.rs` includes it:
//!
//! - feature `regenerate` (on by default): derives every model anew with biped-codegen
//!   (Symbolica) and warns when the committed code differs (then commit it:
//!   `BIPED_BLESS=1 cargo test --release --test snapshot`);
//! - without it: uses the committed code, after checking that every model file has committed
//!   code whose header names its current hash and the current generator; otherwise the build
//!   fails with a message naming the model file and how to regenerate. No Symbolica is compiled
//!   or run.

#[cfg(not(feature = "regenerate"))]
use std::path::Path;
use std::path::PathBuf;

#[cfg(not(feature = "regenerate"))]
use biped_codegen_header::{Header, sha256_hex, sources_sha256};

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let root = manifest.parent().unwrap_or(&manifest).to_path_buf();
    let dirs = Dirs {
        models: root.join("models"),
        committed: manifest.join("generated"),
        generator: root.join("codegen").join("src"),
        out: PathBuf::from(std::env::var_os("OUT_DIR").expect("set by cargo")),
    };
    for watched in [&dirs.models, &dirs.committed, &dirs.generator] {
        println!("cargo::rerun-if-changed={}", watched.display());
    }
    println!("cargo::rerun-if-changed=../build.rs");
    if let Err(message) = build(&dirs) {
        eprintln!("error: {message}");
        std::process::exit(1);
    }
}

struct Dirs {
    models: PathBuf,
    committed: PathBuf,
    generator: PathBuf,
    out: PathBuf,
}

/// The model files, sorted, as (name, path).
#[cfg(not(feature = "regenerate"))]
fn model_files(models: &Path) -> Result<Vec<(String, PathBuf)>, String> {
    let entries = std::fs::read_dir(models)
        .map_err(|e| format!("{}: cannot read the model folder: {e}", models.display()))?;
    let mut files: Vec<(String, PathBuf)> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned());
            (stem.unwrap_or_default(), p)
        })
        .collect();
    files.sort();
    Ok(files)
}

#[cfg(feature = "regenerate")]
fn build(dirs: &Dirs) -> Result<(), String> {
    biped_codegen::hide_banner();
    let generated =
        biped_codegen::write_models(&dirs.models, &dirs.out).map_err(|e| e.to_string())?;
    let report: String = generated.iter().map(|g| g.report()).collect();
    // kept next to the generated code; `biped-codegen --stats` prints the same table
    let _ = std::fs::write(dirs.out.join("codegen-report.txt"), report);
    let mut files: Vec<String> = generated.iter().map(|g| g.name.clone()).collect();
    files.push("models".into()); // the index
    for name in files {
        let (committed, fresh) = (
            dirs.committed.join(format!("{name}.rs")),
            dirs.out.join(format!("{name}.rs")),
        );
        if std::fs::read(&committed).ok() != std::fs::read(&fresh).ok() {
            println!(
                "cargo::warning={} is not what the generator makes of models/ now (generated \
                 anew for this build); commit the new code: \
                 BIPED_BLESS=1 cargo test --release --test snapshot",
                committed.display()
            );
        }
    }
    Ok(())
}

#[cfg(not(feature = "regenerate"))]
fn build(dirs: &Dirs) -> Result<(), String> {
    let how = "regenerate with the default feature `regenerate` (a plain `cargo build`, which \
               needs Symbolica) or `cargo run --release -p biped-codegen -- --models models \
               --out-dir controller/generated`, and commit controller/generated/ \
               (`BIPED_BLESS=1 cargo test --release --test snapshot` writes it too)";
    // the generator's identity; absent where only the runtime is checked out
    let generator = sources_sha256(&dirs.generator).ok();
    let models = model_files(&dirs.models)?;
    for (name, path) in &models {
        let committed = dirs.committed.join(format!("{name}.rs"));
        let file = format!("models/{name}.toml");
        let source = std::fs::read_to_string(&committed).map_err(|_| {
            format!(
                "{file} has no committed generated code ({} is missing): {how}",
                committed.display()
            )
        })?;
        let header = Header::parse(&source)
            .ok_or_else(|| format!("{}: no biped-codegen header: {how}", committed.display()))?;
        let bytes = std::fs::read(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
        let hash = sha256_hex(&bytes);
        if header.model_sha256 != hash {
            return Err(format!(
                "{file} changed (sha256 {hash}) since {} was generated from it (sha256 {}): {how}",
                committed.display(),
                header.model_sha256
            ));
        }
        if let Some(g) = &generator
            && header.generator_sha256 != *g
        {
            return Err(format!(
                "the generator (codegen/src, sources sha256 {g}) changed since {} was generated \
                 (sources sha256 {}): {how}",
                committed.display(),
                header.generator_sha256
            ));
        }
        copy(&committed, &dirs.out.join(format!("{name}.rs")))?;
    }
    let names: Vec<&str> = models.iter().map(|(n, _)| n.as_str()).collect();
    check_no_orphans(&dirs.committed, &names, how)?;
    copy(
        &dirs.committed.join("models.rs"),
        &dirs.out.join("models.rs"),
    )
}

/// Every committed `NAME.rs` but the index has its model file.
#[cfg(not(feature = "regenerate"))]
fn check_no_orphans(committed: &Path, names: &[&str], how: &str) -> Result<(), String> {
    let entries = std::fs::read_dir(committed)
        .map_err(|e| format!("{}: cannot read: {e}", committed.display()))?;
    for entry in entries.filter_map(|e| e.ok()) {
        let path = entry.path();
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
        if let Some(stem) = stem
            && path.extension().is_some_and(|x| x == "rs")
            && stem != "models"
            && !names.contains(&stem.as_str())
        {
            return Err(format!(
                "{} has no model file models/{stem}.toml (removed?): {how}",
                path.display()
            ));
        }
    }
    Ok(())
}

#[cfg(not(feature = "regenerate"))]
fn copy(from: &Path, to: &Path) -> Result<(), String> {
    std::fs::copy(from, to)
        .map(|_| ())
        .map_err(|e| format!("{}: cannot copy to {}: {e}", from.display(), to.display()))
}
