//! Atomic file writes, through the one writer of ares ([`ares_rng::atomic`]): a temporary file
//! in the same folder (created exclusively, under an unpredictable name), then a rename.

use std::path::Path;

use serde::Serialize;

use crate::EvoError;

/// Writes `bytes` to `path` atomically: readers see the old file or the new one, never a part.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), EvoError> {
    ares_rng::atomic::write_atomic(path, bytes)
        .map_err(|e| EvoError::Io(format!("{}: {e}", path.display())))
}

/// Serialises `value` as JSON (pretty or compact) and writes it to `path` atomically.
pub(crate) fn write_json_atomic<T: Serialize>(
    path: &Path,
    value: &T,
    pretty: bool,
) -> Result<(), EvoError> {
    let bytes = if pretty {
        serde_json::to_vec_pretty(value)
    } else {
        serde_json::to_vec(value)
    }
    .map_err(|e| EvoError::Serialise {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    write_atomic(path, &bytes)
}
