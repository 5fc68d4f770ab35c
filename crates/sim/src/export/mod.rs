//! Writing runs out: CSV and JSON tables, SVG drawings (of a robot or a team), and atomic file
//! writes.

pub mod csv;
pub mod json;
pub mod svg;
pub mod team_svg;

/// Writes `contents` to `path` atomically: to a temporary file beside it (created
/// exclusively, under an unpredictable name), then renamed, so that a reader never sees a
/// half-written file and a failed write leaves nothing behind. The one writer of ares,
/// [`ares_rng::atomic::write_atomic`].
pub use ares_rng::atomic::write_atomic;
