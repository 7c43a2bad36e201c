//! The `biped` command's errors: each names the file, flag or value at fault.

use std::path::PathBuf;

/// Why a `biped` command failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A bad scenario file or command-line override.
    #[error(transparent)]
    Scenario(#[from] simulation::ScenarioError),
    /// A bad reference trajectory (`track`).
    #[error(transparent)]
    Reference(#[from] simulation::ReferenceError),
    /// A folder could not be created.
    #[error("{}: cannot create the output folder: {source}", path.display())]
    CreateFolder {
        /// The folder.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{}: cannot write: {message}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The trajectory would be unreasonably large.
    #[error(
        "the trajectory would be about {} in {rows} rows (duration × rate / --record-every \
         {every}), more than the {} limit; write one row in N ticks with --record-every N \
         (N ≥ {needed} fits)",
        human(*bytes),
        human(*limit)
    )]
    OutputTooLarge {
        /// Estimated size, bytes.
        bytes: u64,
        /// Rows.
        rows: u64,
        /// The decimation asked for.
        every: u64,
        /// The limit, bytes.
        limit: u64,
        /// The smallest `--record-every` that fits.
        needed: u64,
    },
    /// A flag's value is invalid.
    #[error("{flag} {value}: {reason}")]
    Flag {
        /// The flag.
        flag: &'static str,
        /// Its value.
        value: String,
        /// Why.
        reason: String,
    },
    /// A JSON state file of `eval` is malformed.
    #[error("{}: {message}", path.display())]
    StateFile {
        /// The file.
        path: PathBuf,
        /// What is wrong, with line and column.
        message: String,
    },
    /// Nothing to do.
    #[error("{0}")]
    Usage(&'static str),
}

/// Bytes as kB, MB or GB (powers of 1000).
fn human(bytes: u64) -> String {
    let b = bytes as f64;
    match b {
        b if b >= 1e9 => format!("{:.2} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.1} MB", b / 1e6),
        b => format!("{:.0} kB", b / 1e3),
    }
}
