//! [`FitnessCurveWriter`]: the fitness curve as a JSON file, rewritten after each generation.

use std::path::PathBuf;

use crate::atomic::write_json_atomic;
use crate::{EvoError, GenerationReport, Observer, Progress};

/// Writes the whole history of the run, a JSON array of
/// [`GenerationStats`](crate::GenerationStats), to a file after every generation (and at the
/// end), atomically.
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
    fn generation(
        &mut self,
        progress: &Progress,
        _report: &GenerationReport<'_>,
    ) -> Result<(), EvoError> {
        write_json_atomic(&self.path, &progress.history, true)
    }

    fn finish(&mut self, progress: &Progress) -> Result<(), EvoError> {
        write_json_atomic(&self.path, &progress.history, true)
    }
}
