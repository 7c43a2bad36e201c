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

/// A reference trajectory (`biped track`) that cannot be followed as given. Lines count from
/// 1, the header being line 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    /// The file could not be read.
    #[error("{file}: cannot read the reference: {message}")]
    Read {
        /// The reference file.
        file: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// Larger than a run may read.
    #[error("{file}: the reference is too large: {what}")]
    TooLarge {
        /// The reference file.
        file: PathBuf,
        /// What exceeds which limit.
        what: String,
    },
    /// A column the reference needs is not in the header.
    #[error("{file}: line 1: column `{column}` is missing: {reason}")]
    MissingColumn {
        /// The reference file.
        file: PathBuf,
        /// The column's name.
        column: String,
        /// Why it is needed.
        reason: String,
    },
    /// A column name appears twice in the header.
    #[error("{file}: line 1: column `{column}` appears twice")]
    DuplicateColumn {
        /// The reference file.
        file: PathBuf,
        /// The column's name.
        column: String,
    },
    /// A row with the wrong number of fields.
    #[error("{file}: line {line}: {found} fields, the header has {expected}")]
    FieldCount {
        /// The reference file.
        file: PathBuf,
        /// The line.
        line: usize,
        /// Fields found.
        found: usize,
        /// Fields in the header.
        expected: usize,
    },
    /// A value that is not valid.
    #[error("{file}: line {line}, column `{column}`: `{value}` is invalid: {reason}")]
    Value {
        /// The reference file.
        file: PathBuf,
        /// The line.
        line: usize,
        /// The column's name.
        column: String,
        /// The text found.
        value: String,
        /// Why, and what would be valid.
        reason: String,
    },
    /// Too few rows to follow.
    #[error("{file}: {rows} data rows; a reference needs at least 2")]
    TooShort {
        /// The reference file.
        file: PathBuf,
        /// Data rows found.
        rows: usize,
    },
    /// The reference's first state cannot be taken by the robot.
    #[error("{file}: line {line}: the first state cannot be taken: {reason}")]
    Unreachable {
        /// The reference file.
        file: PathBuf,
        /// The line.
        line: usize,
        /// Why.
        reason: String,
    },
    /// A tracking setting (or the run it asks for) is invalid.
    #[error("{file}: {setting} = {value} is invalid: {reason}")]
    Setting {
        /// The reference file.
        file: PathBuf,
        /// The setting.
        setting: &'static str,
        /// Its value.
        value: String,
        /// Why, and what would be valid.
        reason: String,
    },
}
