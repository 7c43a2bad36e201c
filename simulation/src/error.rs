//! Errors of the simulation crate: bad scenario files.

use std::path::PathBuf;

/// A scenario that cannot be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: cannot read the scenario file: {message}")]
    Read {
        /// The scenario file.
        file: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// Not valid TOML, or unknown, missing or mistyped fields.
    #[error("{file}: {message}")]
    Syntax {
        /// The scenario file.
        file: PathBuf,
        /// Line, column and what is wrong.
        message: String,
    },
    /// A field has a value that is not valid.
    #[error("{file}: field `{field}` = {value} is invalid: {reason}")]
    Invalid {
        /// The scenario file.
        file: PathBuf,
        /// The dotted field name.
        field: String,
        /// The value found.
        value: String,
        /// Why, and what would be valid.
        reason: String,
    },
    /// A value given on the command line in place of the file's is invalid.
    #[error("{flag} {value}: invalid (it replaces field `{field}` of {file}): {reason}")]
    Override {
        /// The command-line flag.
        flag: &'static str,
        /// The scenario file.
        file: PathBuf,
        /// The field it replaces.
        field: String,
        /// The value given.
        value: String,
        /// Why, and what would be valid.
        reason: String,
    },
}
