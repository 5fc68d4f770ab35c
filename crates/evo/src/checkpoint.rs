//! [`Checkpoint`]: a run's state on disk, to resume it exactly, for any optimiser.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::atomic::write_json_atomic;
use crate::{EvoError, Optimizer, Progress, RunState};

/// The `format` string of the checkpoints this version writes and reads.
pub const CHECKPOINT_FORMAT: &str = "ares-checkpoint-2";

/// A run's state on disk: enough, together with the experiment it belongs to, to resume the
/// run bit for bit with the [`Executor`](crate::Executor).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint<S> {
    /// Always [`CHECKPOINT_FORMAT`].
    pub format: String,
    /// The version of ares that wrote it (a checkpoint of another version is refused: its
    /// optimisers may draw differently).
    pub ares_version: String,
    /// The caller's hash of the experiment; a checkpoint with another fingerprint belongs to
    /// another experiment and is refused.
    pub fingerprint: String,
    /// The optimiser's kind (`ga`, `cmaes`, ...).
    pub kind: String,
    /// The run's master seed.
    pub seed: u64,
    /// The state.
    pub state: RunState<S>,
}

/// Just enough of a checkpoint to tell what it is before reading all of it.
#[derive(Deserialize)]
struct Header {
    format: String,
    ares_version: String,
    fingerprint: String,
    kind: String,
    seed: u64,
}

impl<S: Serialize + DeserializeOwned> Checkpoint<S> {
    /// The checkpoint of `state` in a run of `optimizer` with master seed `seed` for the
    /// experiment `fingerprint`.
    pub fn new<O: Optimizer<State = S>>(
        fingerprint: impl Into<String>,
        optimizer: &O,
        seed: u64,
        state: RunState<S>,
    ) -> Self {
        Self {
            format: CHECKPOINT_FORMAT.into(),
            ares_version: env!("CARGO_PKG_VERSION").into(),
            fingerprint: fingerprint.into(),
            kind: optimizer.kind().into(),
            seed,
            state,
        }
    }

    /// Writes the checkpoint as JSON to `path` atomically (temporary file, then rename). A
    /// checkpoint that would not load back (holding a non-finite number) is refused rather
    /// than written.
    pub fn save(&self, path: &Path) -> Result<(), EvoError> {
        check_progress(&self.state.progress).map_err(|reason| EvoError::Serialise {
            path: path.to_path_buf(),
            reason,
        })?;
        write_json_atomic(path, self, false)
    }

    /// Reads the checkpoint at `path` for a run of `optimizer` with seed `seed`, refusing one
    /// that is corrupt (not JSON, not a checkpoint, another format or version, a state that
    /// does not fit the optimiser, non-finite numbers) or foreign (another fingerprint, kind
    /// or seed). Never panics.
    pub fn load<O: Optimizer<State = S>>(
        path: &Path,
        expected_fingerprint: &str,
        optimizer: &O,
        seed: u64,
    ) -> Result<Self, EvoError> {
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
        if header.ares_version != env!("CARGO_PKG_VERSION") {
            return Err(corrupt(format!(
                "written by ares {}, this is ares {}: resume it with that version",
                header.ares_version,
                env!("CARGO_PKG_VERSION")
            )));
        }
        if header.fingerprint != expected_fingerprint {
            return Err(EvoError::ForeignCheckpoint {
                path: path.to_path_buf(),
                expected: expected_fingerprint.into(),
                found: header.fingerprint,
            });
        }
        if header.kind != optimizer.kind() || header.seed != seed {
            return Err(corrupt(format!(
                "a checkpoint of optimizer {:?} with seed {}, the run is {:?} with seed {seed}",
                header.kind,
                header.seed,
                optimizer.kind()
            )));
        }
        let checkpoint: Self = serde_json::from_str(&text).map_err(|e| corrupt(e.to_string()))?;
        check_progress(&checkpoint.state.progress).map_err(corrupt)?;
        optimizer
            .check_state(&checkpoint.state.optimizer)
            .map_err(corrupt)?;
        Ok(checkpoint)
    }
}

/// Why the executor's progress is inconsistent, if it is.
fn check_progress(p: &Progress) -> Result<(), String> {
    if p.history.len() as u64 != p.generation {
        return Err(format!(
            "{} generations completed but {} in the history",
            p.generation,
            p.history.len()
        ));
    }
    for s in &p.history {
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
    if p.history
        .last()
        .is_some_and(|s| s.evaluations != p.evaluations)
    {
        return Err("the evaluation count disagrees with the history".into());
    }
    for (name, c) in [("best", &p.best), ("champion", &p.champion)] {
        if let Some(c) = c {
            let finite = c.fitness.is_finite()
                && c.genome.iter().all(|x| x.is_finite())
                && c.selection_fitness.is_none_or(f64::is_finite);
            if !finite {
                return Err(format!("the {name} holds a non-finite number"));
            }
            if c.generation >= p.generation {
                return Err(format!(
                    "the {name} comes from generation {}, but only {} were completed",
                    c.generation, p.generation
                ));
            }
        }
    }
    Ok(())
}
