//! [`Checkpoint`]: a run's state on disk, to resume it exactly, for any optimiser.
//!
//! State only: the fitness history, which grows with the run, is kept in an append-only log
//! (see [`FitnessCurveWriter`](crate::FitnessCurveWriter)), so that a checkpoint costs the
//! same to write in generation 10 000 as in generation 1.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::atomic::write_json_atomic;
use crate::{EvoError, Optimizer, Progress, RunState};

/// The `format` string of the checkpoints this version writes and reads.
/// (`ares-checkpoint-2` held the fitness history too; it is refused with a message saying so.)
pub const CHECKPOINT_FORMAT: &str = "ares-checkpoint-3";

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

/// A checkpoint borrowing its state, to write one without copying the state.
#[derive(Serialize)]
struct CheckpointRef<'a, S> {
    format: &'a str,
    ares_version: &'a str,
    fingerprint: &'a str,
    kind: &'a str,
    seed: u64,
    state: &'a RunState<S>,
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
        check_progress(&self.state.progress, None).map_err(|reason| EvoError::Serialise {
            path: path.to_path_buf(),
            reason,
        })?;
        write_json_atomic(path, self, false)
    }

    /// [`Checkpoint::new`] then [`Checkpoint::save`], without copying `state`.
    pub fn save_state<O: Optimizer<State = S>>(
        path: &Path,
        fingerprint: &str,
        optimizer: &O,
        seed: u64,
        state: &RunState<S>,
    ) -> Result<(), EvoError> {
        check_progress(&state.progress, None).map_err(|reason| EvoError::Serialise {
            path: path.to_path_buf(),
            reason,
        })?;
        let checkpoint = CheckpointRef {
            format: CHECKPOINT_FORMAT,
            ares_version: env!("CARGO_PKG_VERSION"),
            fingerprint,
            kind: optimizer.kind(),
            seed,
            state,
        };
        write_json_atomic(path, &checkpoint, false)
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
            reason: ares_rng::shown::cut_words(&reason),
        };
        let text = ares_rng::input::read_capped_text(path, ares_rng::input::MAX_STATE_BYTES)
            .map_err(|e| {
                EvoError::Io(format!(
                    "{}: cannot read the checkpoint: {e}",
                    path.display()
                ))
            })?;
        let header: Header = serde_json::from_str(&text)
            .map_err(|e| corrupt(format!("not an ares checkpoint ({e})")))?;
        if header.format == "ares-checkpoint-2" {
            return Err(corrupt(format!(
                "format \"ares-checkpoint-2\" (the fitness history inside), this version of ares \
                 reads {CHECKPOINT_FORMAT:?} (the history in a log beside it): resume it with \
                 the ares that wrote it"
            )));
        }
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
        check_progress(&checkpoint.state.progress, Some(optimizer.bounds().len()))
            .map_err(corrupt)?;
        optimizer
            .check_state(&checkpoint.state.optimizer)
            .map_err(corrupt)?;
        Ok(checkpoint)
    }
}

/// The most evaluations (so generations) a checkpoint may record: 2^53.
const MAX_COUNT: u64 = 1 << 53;

/// Why the executor's progress is inconsistent, if it is (`genes`: the genome length the
/// champions must have, when known). The history is the fitness log's to check.
fn check_progress(p: &Progress, genes: Option<usize>) -> Result<(), String> {
    if (p.generation == 0) != (p.evaluations == 0) || p.evaluations < p.generation {
        return Err(format!(
            "{} generations completed with {} evaluations: every generation evaluates at least \
             one genome",
            p.generation, p.evaluations
        ));
    }
    if p.non_finite > p.evaluations {
        return Err(format!(
            "{} non-finite fitnesses among {} evaluations",
            p.non_finite, p.evaluations
        ));
    }
    // Far beyond any run, and far from overflowing as the run goes on.
    if p.evaluations > MAX_COUNT || p.retests > MAX_COUNT || p.cost > MAX_COUNT {
        return Err(format!(
            "{} evaluations, {} re-tests and a cost of {}: more than 2^53, beyond any run",
            p.evaluations, p.retests, p.cost
        ));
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
            if let Some(n) = genes
                && c.genome.len() != n
            {
                return Err(format!(
                    "the {name}'s genome has {} genes, the optimiser's {n}",
                    c.genome.len()
                ));
            }
        }
    }
    Ok(())
}
