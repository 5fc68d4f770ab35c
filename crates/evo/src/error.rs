//! The one error type of the crate.

use std::path::PathBuf;

/// Everything that can go wrong in `ares-evo`: bad parameters, a population that does not fit
/// the algorithm, unreadable, corrupt or foreign checkpoints, failing observers.
///
/// Messages name the key or the file, the value, and what is allowed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EvoError {
    /// An optimiser parameter is outside its allowed range.
    #[error("{key} = {value}: {allowed}")]
    InvalidParameter {
        /// The key as written in an experiment file, e.g. `optimizer.population`.
        key: &'static str,
        /// The offending value, as text.
        value: String,
        /// What is allowed instead.
        allowed: String,
    },
    /// The gene bounds are unusable.
    #[error("{0}")]
    InvalidBounds(String),
    /// A state handed to the [`Executor`](crate::Executor) does not fit its optimiser (wrong
    /// population size, genome length, genes outside the bounds, ...).
    #[error("the state does not fit this optimizer: {0}")]
    InvalidState(String),
    /// Reading or writing a file failed; the message names the file and says what happened,
    /// e.g. `results/run/checkpoint.json: No such file or directory (os error 2)`. Observers
    /// outside this crate that write files of their own report their failures here too.
    #[error("{0}")]
    Io(String),
    /// A value could not be written as JSON (for instance a checkpoint holding a non-finite
    /// number, which JSON cannot represent).
    #[error("{}: cannot write: {reason}", path.display())]
    Serialise {
        /// The file being written.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// A checkpoint file is not a valid checkpoint.
    #[error("{}: corrupt checkpoint: {reason}", path.display())]
    CorruptCheckpoint {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// A checkpoint file belongs to another experiment.
    #[error(
        "{}: checkpoint of another experiment (fingerprint {found}, this experiment has \
         {expected}); start a new run or point to this experiment's checkpoint",
        path.display()
    )]
    ForeignCheckpoint {
        /// The file.
        path: PathBuf,
        /// The fingerprint the caller expected.
        expected: String,
        /// The fingerprint found in the file.
        found: String,
    },
    /// The thread pool could not be built.
    #[error("cannot start the evaluation threads: {0}")]
    ThreadPool(String),
    /// An observer asked the run to stop, or failed in a way of its own.
    #[error("observer: {0}")]
    Observer(String),
}
