//! How a command fails: bad input (exit code 2) or anything else (exit code 1).

use ares_rng::shown::{cut_words, escaped};
use std::fmt;

/// A failure of a command, reported once on stderr.
#[derive(Debug)]
pub enum Failure {
    /// The user's input is wrong; nothing was written.
    BadInput(BadInput),
    /// Something else went wrong (e.g. an output file could not be written).
    Other(anyhow::Error),
}

/// The message of a bad-input failure.
#[derive(Debug)]
pub struct BadInput(pub String);

impl Failure {
    /// A bad-input failure with this message.
    pub fn bad_input(message: impl fmt::Display) -> Self {
        Failure::BadInput(BadInput(message.to_string()))
    }

    /// The process exit code: 2 for bad input, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Failure::BadInput(_) => 2,
            Failure::Other(_) => 1,
        }
    }
}

/// The message with its control characters escaped and its long words cut: it echoes values
/// from the user's files, which must neither drive the terminal it is printed to nor fill it.
impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let message = match self {
            Failure::BadInput(BadInput(m)) => escaped(&cut_words(m)),
            Failure::Other(e) => escaped(&cut_words(&format!("{e:#}"))),
        };
        f.write_str(&message)
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure::Other(e)
    }
}
