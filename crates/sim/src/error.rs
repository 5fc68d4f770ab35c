//! Errors of the simulator library.

use std::path::PathBuf;

/// A scenario file that cannot be used. Its message names the file, the line where known, the
/// key, and what is allowed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{}: cannot read the file: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not valid TOML, has an unknown key or a value of the wrong type, or a value
    /// that is out of range or inconsistent.
    #[error("{}{}: {}{message}", file.display(), location(*line, *column), key_prefix(key))]
    Invalid {
        /// The file.
        file: PathBuf,
        /// 1-based line of the offending key, where known.
        line: Option<usize>,
        /// 1-based column, where known.
        column: Option<usize>,
        /// The key path, e.g. `robot.ir_sensors[1].rays` (empty if none applies).
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
}

fn location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(":{l}:{c}"),
        (Some(l), None) => format!(":{l}"),
        _ => String::new(),
    }
}

fn key_prefix(key: &str) -> String {
    if key.is_empty() {
        String::new()
    } else {
        format!("key `{key}`: ")
    }
}
