//! Reading a file's text: bytes that are not UTF-8 are refused with the line and column of the
//! first bad byte, like any other error of the file.

use super::locate::line_column;
use crate::error::ScenarioError;
use std::path::Path;

/// The text of `path` (a regular file of at most
/// [`MAX_TOML_BYTES`](ares_rng::input::MAX_TOML_BYTES)); an unreadable file is [`ScenarioError::Read`], a file that is not UTF-8
/// is [`ScenarioError::Invalid`] at its first bad byte.
pub fn read_text(path: &Path) -> Result<String, ScenarioError> {
    let bytes =
        ares_rng::input::read_capped(path, ares_rng::input::MAX_TOML_BYTES).map_err(|source| {
            ScenarioError::Read {
                file: path.to_path_buf(),
                source,
            }
        })?;
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        let good = e.utf8_error().valid_up_to();
        // Everything before the bad byte is valid text, so its lines can be counted.
        let before = std::str::from_utf8(&bytes[..good]).unwrap_or_default();
        let (line, column) = line_column(before, good);
        ScenarioError::Invalid {
            file: path.to_path_buf(),
            line: Some(line),
            column: Some(column),
            key: String::new(),
            message: format!(
                "byte 0x{:02x} is not UTF-8: save the file as UTF-8 text",
                bytes[good]
            ),
        }
    })
}
