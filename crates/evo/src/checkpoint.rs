//! [`Checkpoint`]: a run's state on disk, to resume it exactly.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::atomic::write_json_atomic;
use crate::{EvoError, GaParams, GeneticAlgorithm, Population};

/// The `format` string of the checkpoints this version writes and reads.
pub const CHECKPOINT_FORMAT: &str = "ares-checkpoint-1";

/// A run's state on disk: enough, together with the experiment it belongs to, to resume the
/// run bit for bit with [`GeneticAlgorithm::run`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Always [`CHECKPOINT_FORMAT`].
    pub format: String,
    /// The version of ares that wrote it.
    pub ares_version: String,
    /// The caller's hash of the experiment; a checkpoint with another fingerprint belongs to
    /// another experiment and is refused.
    pub fingerprint: String,
    /// The run's master seed.
    pub seed: u64,
    /// The run's GA parameters.
    pub params: GaParams,
    /// The state.
    pub population: Population,
}

/// Just enough of a checkpoint to tell what it is before reading all of it.
#[derive(Deserialize)]
struct Header {
    format: String,
    fingerprint: String,
}

impl Checkpoint {
    /// The checkpoint of `population` in a run of `ga` for the experiment `fingerprint`.
    pub fn new(
        fingerprint: impl Into<String>,
        ga: &GeneticAlgorithm,
        population: Population,
    ) -> Self {
        Self {
            format: CHECKPOINT_FORMAT.into(),
            ares_version: env!("CARGO_PKG_VERSION").into(),
            fingerprint: fingerprint.into(),
            seed: ga.seed,
            params: ga.params.clone(),
            population,
        }
    }

    /// Writes the checkpoint as JSON to `path` atomically (temporary file, then rename). A
    /// checkpoint that would not load back (inconsistent, or holding a non-finite number) is
    /// refused rather than written.
    pub fn save(&self, path: &Path) -> Result<(), EvoError> {
        self.validate().map_err(|reason| EvoError::Serialise {
            path: path.to_path_buf(),
            reason,
        })?;
        write_json_atomic(path, self, false)
    }

    /// Reads the checkpoint at `path`, refusing one that is corrupt (not JSON, not a
    /// checkpoint, another format, inconsistent genomes or fitness) or foreign (its
    /// fingerprint is not `expected_fingerprint`). Never panics.
    pub fn load(path: &Path, expected_fingerprint: &str) -> Result<Checkpoint, EvoError> {
        let corrupt = |reason: String| EvoError::CorruptCheckpoint {
            path: path.to_path_buf(),
            reason,
        };
        let text = std::fs::read_to_string(path).map_err(|e| {
            EvoError::Io(format!(
                "{}: cannot read the checkpoint: {e}",
                path.display()
            ))
        })?;
        let header: Header = serde_json::from_str(&text)
            .map_err(|e| corrupt(format!("not an ares checkpoint ({e})")))?;
        if header.format != CHECKPOINT_FORMAT {
            return Err(corrupt(format!(
                "format {:?}, this version of ares reads {CHECKPOINT_FORMAT:?}",
                header.format
            )));
        }
        if header.fingerprint != expected_fingerprint {
            return Err(EvoError::ForeignCheckpoint {
                path: path.to_path_buf(),
                expected: expected_fingerprint.into(),
                found: header.fingerprint,
            });
        }
        let checkpoint: Checkpoint =
            serde_json::from_str(&text).map_err(|e| corrupt(e.to_string()))?;
        checkpoint.validate().map_err(corrupt)?;
        Ok(checkpoint)
    }

    /// Why the checkpoint is inconsistent, if it is.
    fn validate(&self) -> Result<(), String> {
        self.params.check().map_err(|e| e.to_string())?;
        self.population.consistency()?;
        if self.population.len() != self.params.population {
            return Err(format!(
                "{} genomes, but ga.population is {}",
                self.population.len(),
                self.params.population
            ));
        }
        for s in &self.population.history {
            if ![s.best, s.mean, s.median, s.min, s.std, s.seconds]
                .iter()
                .all(|v| v.is_finite())
            {
                return Err(format!(
                    "the statistics of generation {} hold a non-finite number",
                    s.generation
                ));
            }
        }
        Ok(())
    }
}
