//! Errors of the experiment library.

use std::path::PathBuf;

/// An experiment or champion file that cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// The file could not be read.
    #[error("{}: cannot read the file: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file has a bad key or value (the message names the file, line and key).
    #[error(transparent)]
    Invalid(#[from] ares_sim::ScenarioError),
    /// A champion file that is not one, or of another format, or whose embedded experiment does
    /// not check.
    #[error("{}: {message}", file.display())]
    Champion {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
}
