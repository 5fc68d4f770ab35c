//! Errors of validation.

/// Why a validation cannot run. Messages say what is allowed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ValidateError {
    /// A noise grid that cannot be used.
    #[error("--noise: {0}")]
    BadNoise(String),
    /// Zero trials, a matrix of fewer than two runs, and the like.
    #[error("{0}")]
    BadRequest(String),
    /// A champion (or run folder) that cannot be used.
    #[error(transparent)]
    Champion(#[from] ares_experiment::ExperimentError),
}
