//! Errors of the code generator: every one names the file and, where there is one, the field.

use std::path::PathBuf;

/// A model file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{file}: cannot read the model file: {message}")]
    Read {
        /// The model file.
        file: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The file is not valid TOML, or has unknown, missing or mistyped fields.
    #[error("{file}: {message}")]
    Syntax {
        /// The model file.
        file: PathBuf,
        /// Line, column and what is wrong.
        message: String,
    },
    /// A field is missing that has no default.
    #[error("{file}: field `{field}` is missing: {reason}")]
    Missing {
        /// The model file.
        file: PathBuf,
        /// The dotted field name.
        field: String,
        /// What would be valid.
        reason: String,
    },
    /// A field has a value that is not valid.
    #[error("{file}: field `{field}` = {value} is invalid: {reason}")]
    Invalid {
        /// The model file.
        file: PathBuf,
        /// The dotted field name.
        field: String,
        /// The value found.
        value: String,
        /// Why it is invalid and what would be valid.
        reason: String,
    },
}

/// A failure of the derivation, optimisation or emission of one model.
#[derive(Debug, thiserror::Error)]
pub enum CodegenError {
    /// The model file is bad.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Symbolica refused to build an evaluator for a generated function.
    #[error(
        "model `{model}`, function `{function}`: Symbolica could not build the evaluator: {message}"
    )]
    Evaluator {
        /// The model's name.
        model: String,
        /// The generated function.
        function: String,
        /// Symbolica's message.
        message: String,
    },
    /// The optimised instruction list holds something the emitter cannot express as f64 code.
    #[error("model `{model}`, function `{function}`: cannot emit {what}")]
    Emit {
        /// The model's name.
        model: String,
        /// The generated function.
        function: String,
        /// What could not be emitted (a non-finite or complex constant, an unknown function...).
        what: String,
    },
    /// A function's layout does not match the runtime struct it is returned as (the contract
    /// of `emit/runtime.rs`): a derivation that would not compile against the runtime.
    #[error("model `{model}`, function `{function}`: breaks the runtime contract: {what}")]
    Contract {
        /// The model's name.
        model: String,
        /// The generated function.
        function: String,
        /// Which record and which fields differ.
        what: String,
    },
    /// The emitted tokens do not parse as Rust (a bug in the emitter).
    #[error("model `{model}`: the generated code does not parse: {message}")]
    Parse {
        /// The model's name.
        model: String,
        /// syn's message.
        message: String,
    },
    /// Writing an output failed.
    #[error("{file}: cannot write: {message}")]
    Write {
        /// The output file.
        file: PathBuf,
        /// The operating system's message.
        message: String,
    },
}
