//! Build script of the `controller` crate (controller/Cargo.toml: `build = "../build.rs"`).
//!
//! Runs the code generator on every `models/*.toml` and writes one Rust module per model, plus
//! the index `models.rs`, to OUT_DIR; `controller/src/models.rs` includes them. Cargo reruns it
//! whenever a file under `models/` (or the generator) changes.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let models = manifest.parent().unwrap_or(&manifest).join("models");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("set by cargo"));
    println!("cargo::rerun-if-changed={}", models.display());
    println!("cargo::rerun-if-changed=../build.rs");
    biped_codegen::hide_banner();
    match biped_codegen::write_models(&models, &out) {
        Ok(generated) => {
            let report: String = generated.iter().map(|g| g.report()).collect();
            // Kept next to the generated code; `biped-codegen --stats` prints the same table.
            let _ = std::fs::write(out.join("codegen-report.txt"), report);
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
