//! The one error type of the crate.

/// What stops a distributed job before it evaluates anything. Every rank reaches the same
/// verdict (the facts are gathered to all), so every rank returns the same error.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MpiError {
    /// The local evaluation threads could not be started.
    Threads(String),
    /// Some ranks run another ares version than the coordinator.
    Version {
        /// The coordinator's version.
        coordinator: String,
        /// The disagreeing ranks and their versions.
        ranks: Vec<(usize, String)>,
    },
    /// Some ranks hold other inputs (experiment, checkpoint, champions) than the coordinator.
    Inputs {
        /// What was compared, e.g. "the experiment and its checkpoint".
        what: String,
        /// The disagreeing ranks.
        ranks: Vec<usize>,
    },
}

impl std::fmt::Display for MpiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MpiError::Threads(e) => write!(f, "starting the evaluation threads: {e}"),
            MpiError::Version { coordinator, ranks } => {
                let list: Vec<String> = ranks
                    .iter()
                    .map(|(r, v)| format!("rank {r} runs ares {v}"))
                    .collect();
                write!(
                    f,
                    "version mismatch: the coordinator (rank 0) runs ares {coordinator} but {}; run the same ares build on every rank",
                    list.join(", ")
                )
            }
            MpiError::Inputs { what, ranks } => {
                let list: Vec<String> = ranks.iter().map(|r| r.to_string()).collect();
                write!(
                    f,
                    "rank(s) {} read other inputs than the coordinator (rank 0): {what} differ; every rank must see the same files (a shared filesystem)",
                    list.join(", ")
                )
            }
        }
    }
}

impl std::error::Error for MpiError {}
