//! [`CheckpointWriter`]: checkpoints every few generations and at the end.

use std::path::PathBuf;

use crate::{
    Checkpoint, EvoError, GaParams, GenerationStats, GeneticAlgorithm, Observer, Population,
};

/// Writes a [`Checkpoint`] to a file atomically after every `every`-th evaluated generation
/// (generations `every - 1`, `2 * every - 1`, ...; never when `every` is 0) and when the run
/// finishes. It takes the seed and parameters from the run it observes.
#[derive(Clone, Debug)]
pub struct CheckpointWriter {
    path: PathBuf,
    fingerprint: String,
    every: u64,
    run: Option<(u64, GaParams)>,
}

impl CheckpointWriter {
    /// A writer to `path` (its folder must exist) for the experiment `fingerprint`.
    pub fn new(path: impl Into<PathBuf>, fingerprint: String, every: u64) -> Self {
        Self {
            path: path.into(),
            fingerprint,
            every,
            run: None,
        }
    }

    fn write(&self, state: &Population) -> Result<(), EvoError> {
        let Some((seed, params)) = &self.run else {
            return Err(EvoError::Observer(
                "CheckpointWriter used outside GeneticAlgorithm::run (start was not called)".into(),
            ));
        };
        Checkpoint {
            format: crate::CHECKPOINT_FORMAT.into(),
            ares_version: env!("CARGO_PKG_VERSION").into(),
            fingerprint: self.fingerprint.clone(),
            seed: *seed,
            params: params.clone(),
            population: state.clone(),
        }
        .save(&self.path)
    }
}

impl Observer for CheckpointWriter {
    fn start(
        &mut self,
        ga: &GeneticAlgorithm,
        _state: &Population,
        _until_generation: u64,
    ) -> Result<(), EvoError> {
        self.run = Some((ga.seed, ga.params.clone()));
        Ok(())
    }

    fn observe(&mut self, state: &Population, stats: &GenerationStats) -> Result<(), EvoError> {
        if self.every > 0 && (stats.generation + 1).is_multiple_of(self.every) {
            self.write(state)?;
        }
        Ok(())
    }

    fn finish(&mut self, state: &Population) -> Result<(), EvoError> {
        self.write(state)
    }
}
