//! The generated code of every model file is committed in `controller/generated/` (the code a
//! build without Symbolica uses, see build.rs); this test fails when the generator's output for
//! a model differs from the committed file, so committed code cannot drift and every change of
//! the derivation shows as a diff. To accept a change:
//! `BIPED_BLESS=1 cargo test --release --test snapshot`, then commit controller/generated/.

use std::path::{Path, PathBuf};

fn committed(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("controller/generated/{name}.rs"))
}

/// (file stem, source) of every generated file of this build: each model and the index.
fn generated() -> Vec<(&'static str, &'static str)> {
    let mut all = controller::models::SOURCES.to_vec();
    all.push(("models", controller::models::INDEX_SOURCE));
    all
}

#[test]
fn committed_code_is_what_the_generator_makes() {
    let bless = std::env::var_os("BIPED_BLESS").is_some();
    let mut stale = Vec::new();
    for (name, source) in generated() {
        let path = committed(name);
        if bless {
            std::fs::write(&path, source).expect("write the committed code");
            continue;
        }
        let expected = std::fs::read_to_string(&path).unwrap_or_default();
        if expected != source {
            let line = expected
                .lines()
                .zip(source.lines())
                .position(|(a, b)| a != b)
                .map_or(
                    expected.lines().count().min(source.lines().count()) + 1,
                    |i| i + 1,
                );
            stale.push(format!(
                "{} (first difference at line {line})",
                path.display()
            ));
        }
    }
    assert!(
        stale.is_empty(),
        "the generator's output differs from the committed code: {}; if the change is \
         intended, rerun with BIPED_BLESS=1 and commit controller/generated/",
        stale.join(", ")
    );
    // no committed file without a model
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("controller/generated");
    for entry in std::fs::read_dir(dir).unwrap() {
        let stem = entry
            .unwrap()
            .path()
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        assert!(
            generated().iter().any(|(n, _)| *n == stem),
            "orphan {stem}.rs"
        );
    }
}

/// Each model's code names its model file, that file's hash and the generator, and documents
/// its conventions.
#[test]
fn generated_headers_name_the_model_file_the_hashes_and_the_generator() {
    for (name, source) in controller::models::SOURCES {
        let header = biped_codegen_header::Header::parse(source).expect("a header");
        assert_eq!(header.model_file, format!("models/{name}.toml"));
        let bytes = std::fs::read(
            Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("models/{name}.toml")),
        )
        .unwrap();
        assert_eq!(
            header.model_sha256,
            biped_codegen_header::sha256_hex(&bytes)
        );
        let model = controller::models::by_name(name).unwrap();
        assert_eq!(model.parameters().source_sha256, header.model_sha256);
        let generator = biped_codegen_header::sources_sha256(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("codegen/src"),
        )
        .unwrap();
        assert_eq!(header.generator_sha256, generator);
        assert!(source.contains("+x forward, +y up"));
    }
}
