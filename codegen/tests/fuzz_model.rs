//! A bounded structured fuzz of the model parser: random edits of models/paper.toml
//! (bytes replaced, inserted, deleted; numbers swapped for extreme ones) must give a model or
//! an error message naming the file — never a panic.

use biped_codegen::Model;

const PAPER: &str = include_str!("../../models/paper.toml");
use proptest::prelude::*;

#[path = "../../tests/support/mutate.rs"]
mod mutate;
use mutate::{apply, edits};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]
    #[test]
    fn model_parser_never_panics(e in edits()) {
        let text = apply(PAPER, &e);
        match Model::from_toml(&text, Some(std::path::Path::new("fuzz.toml"))) {
            Ok(m) => {
                prop_assert!(m.total_mass() > 0.0 && m.total_mass().is_finite());
                prop_assert!(m.footprint_min < m.footprint_max);
                prop_assert!(m.shank.inertia > 0.0 && m.trunk.com <= m.trunk.length);
            }
            Err(err) => prop_assert!(err.to_string().starts_with("fuzz.toml: "), "{err}"),
        }
    }
}
