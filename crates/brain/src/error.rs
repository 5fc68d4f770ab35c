//! Errors of the brain library.

/// A network specification, genome or network file that cannot be used. The message names the
/// key or gene and says what is allowed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BrainError {
    /// A value of the specification (or of a network file) is out of range or inconsistent.
    #[error("key `{key}`: {message}")]
    Invalid {
        /// The key path, e.g. `brain.hidden` or `layers[0].weights[1][2]`.
        key: String,
        /// What is wrong, the value found, and what is allowed.
        message: String,
    },
    /// A genome of the wrong length for the specification.
    #[error("the genome has {found} genes; this {kind} network takes exactly {expected}")]
    GenomeLength {
        /// The network kind's name (`feedforward`, `recurrent`, `ctrnn`).
        kind: &'static str,
        /// The length the specification takes ([`crate::NetworkSpec::genome_len`]).
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A gene that is NaN (infinite genes are clamped into bounds like any other).
    #[error("gene {index} ({name}) is NaN; every gene must be a number")]
    NanGene {
        /// The gene's index in the genome.
        index: usize,
        /// Where it sits in the network, e.g. `output.weights[1][0]`.
        name: String,
    },
}

impl BrainError {
    /// An [`BrainError::Invalid`] for `key`.
    pub(crate) fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
        BrainError::Invalid {
            key: key.into(),
            message: message.into(),
        }
    }
}
