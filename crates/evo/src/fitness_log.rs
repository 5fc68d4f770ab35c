//! Reading the fitness log: one JSON line of [`GenerationStats`] per generation, appended by
//! the [`FitnessCurveWriter`](crate::FitnessCurveWriter).

use std::path::Path;

use crate::{EvoError, GenerationStats, Progress};

/// The byte offsets just past each complete (newline-terminated) line of `text`.
pub(crate) fn complete_lines(text: &[u8]) -> Vec<usize> {
    text.iter()
        .enumerate()
        .filter(|&(_, &b)| b == b'\n')
        .map(|(i, _)| i + 1)
        .collect()
}

/// Every complete generation of the fitness log at `path`, in order (a partial last line, left
/// by a kill in the middle of an append, is left out), refusing a log that is not one: a line
/// that is not a generation's statistics, a generation out of order, a non-finite number.
pub fn read_fitness_log(path: &Path) -> Result<Vec<GenerationStats>, EvoError> {
    let bad = |reason: String| EvoError::CorruptCheckpoint {
        path: path.to_path_buf(),
        reason: ares_rng::shown::cut_words(&reason),
    };
    let text = ares_rng::input::read_capped(path, ares_rng::input::MAX_LOG_BYTES).map_err(|e| {
        EvoError::Io(format!(
            "{}: cannot read the fitness log: {e}",
            path.display()
        ))
    })?;
    let mut start = 0;
    let mut history = Vec::new();
    for end in complete_lines(&text) {
        let line = &text[start..end];
        start = end;
        let n = history.len();
        let stats: GenerationStats = serde_json::from_slice(line).map_err(|e| {
            bad(format!(
                "line {}: not a generation's statistics: {e}",
                n + 1
            ))
        })?;
        if stats.generation != n as u64 {
            return Err(bad(format!(
                "line {} holds generation {}, expected {n}",
                n + 1,
                stats.generation
            )));
        }
        let finite = [
            stats.best,
            stats.mean,
            stats.median,
            stats.min,
            stats.std,
            stats.seconds,
        ]
        .iter()
        .all(|v| v.is_finite())
            && stats.qd.as_ref().is_none_or(|q| {
                q.qd_score.is_finite()
                    && q.qd_offset.is_finite()
                    && q.coverage.is_none_or(f64::is_finite)
            });
        if !finite {
            return Err(bad(format!("line {}: a non-finite number", n + 1)));
        }
        history.push(stats);
    }
    Ok(history)
}

/// Fills `progress.history` (empty in a loaded [`Checkpoint`](crate::Checkpoint)) from the
/// fitness log at `path`, refusing a log that does not fit the checkpoint: fewer generations
/// than it completed, more than one generation beyond it (the one a kill may leave between the
/// log's line and the checkpoint), or evaluation counts that disagree.
pub fn restore_history(path: &Path, progress: &mut Progress) -> Result<(), EvoError> {
    let bad = |reason: String| EvoError::CorruptCheckpoint {
        path: path.to_path_buf(),
        reason,
    };
    let mut history = if progress.generation == 0 && !path.exists() {
        Vec::new()
    } else {
        read_fitness_log(path)?
    };
    let done = progress.generation;
    let logged = history.len() as u64;
    if logged < done || logged > done + 1 {
        return Err(bad(format!(
            "the log records {logged} generations, the checkpoint {done}: they belong to \
             different runs or were edited"
        )));
    }
    history.truncate(done as usize);
    let evaluations = history.last().map_or(0, |s| s.evaluations);
    if evaluations != progress.evaluations {
        return Err(bad(format!(
            "the log counts {evaluations} evaluations, the checkpoint {}",
            progress.evaluations
        )));
    }
    progress.history = history;
    Ok(())
}
