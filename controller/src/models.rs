//! The generated models: one module per file of `models/`, written by `build.rs` to OUT_DIR.

include!(concat!(env!("OUT_DIR"), "/models.rs"));

/// The generated model named `name` (the file name of `models/NAME.toml`), if there is one.
pub fn by_name(name: &str) -> Option<&'static dyn crate::model::BipedModel> {
    ALL.iter().copied().find(|m| m.parameters().name == name)
}

/// The names of all generated models.
pub fn names() -> impl Iterator<Item = &'static str> {
    ALL.iter().map(|m| m.parameters().name)
}
