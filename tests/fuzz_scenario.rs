//! A bounded structured fuzz of the scenario parser: random edits of the default scenario
//! (bytes replaced, inserted, deleted; numbers swapped for extreme ones) must give a scenario or
//! an error message naming the file — never a panic.

use proptest::prelude::*;
use simulation::{PAPER, Scenario};

#[path = "support/mutate.rs"]
mod mutate;
use mutate::{apply, edits};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]
    #[test]
    fn scenario_parser_never_panics(e in edits()) {
        let text = apply(PAPER, &e);
        match Scenario::from_toml(&text, std::path::Path::new("fuzz.toml")) {
            Ok(s) => {
                prop_assert!(s.duration > 0.0 && s.rate > 0.0 && !s.phases.is_empty());
                prop_assert!(s.initial.iter().all(|x| x.is_finite()));
            }
            Err(err) => prop_assert!(err.to_string().starts_with("fuzz.toml: "), "{err}"),
        }
    }
}
