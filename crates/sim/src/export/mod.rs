//! Writing runs out: CSV and JSON tables, SVG drawings (of a robot or a team), and atomic file
//! writes.

pub mod csv;
pub mod json;
pub mod svg;
pub mod team_svg;

use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` atomically: to a temporary file beside it, then renamed, so that
/// a reader never sees a half-written file and a failed write leaves nothing behind.
pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
