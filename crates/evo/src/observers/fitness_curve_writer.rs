//! [`FitnessCurveWriter`]: the fitness curve as a JSON file, rewritten after each generation.

use std::path::PathBuf;

use crate::atomic::write_json_atomic;
use crate::{EvoError, GenerationStats, Observer, Population};

/// Writes the whole `history` of the state, a JSON array of [`GenerationStats`], to a file
/// after every generation (and at the end), atomically.
#[derive(Clone, Debug)]
pub struct FitnessCurveWriter {
    path: PathBuf,
}

impl FitnessCurveWriter {
    /// A writer to `path` (its folder must exist).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into() }
    }
}

impl Observer for FitnessCurveWriter {
    fn observe(&mut self, state: &Population, _stats: &GenerationStats) -> Result<(), EvoError> {
        write_json_atomic(&self.path, &state.history, true)
    }

    fn finish(&mut self, state: &Population) -> Result<(), EvoError> {
        write_json_atomic(&self.path, &state.history, true)
    }
}
