//! The state a resumed run continues from: read from its folder and checked against its run
//! record, its fitness log, its champion file and a re-evaluation of its champions, all before
//! anything is written, so that a refused resume changes no file.

use crate::Failure;
use crate::run_folder::{CHAMPION_FILE, CHECKPOINT_FILE, FITNESS_LOG_FILE, RUN_FILE, RunRecord};
use ares_evo::{AnyOptimizer, AnyState, Checkpoint, Optimizer, RunState, restore_history};
use ares_experiment::{ChampionFile, Experiment};
use std::path::Path;

/// The state to resume the run in `dir` from, whose record is `record` and experiment
/// `experiment`: its checkpoint's, or a new run's when it was stopped before its first
/// checkpoint (run.json alone: nothing was evaluated). Refused (exit code 2) when a file is
/// unreadable, corrupt or disagrees with another.
pub(crate) fn resume_state(
    dir: &Path,
    record: &RunRecord,
    experiment: &Experiment,
    optimizer: &AnyOptimizer,
) -> Result<RunState<AnyState>, Failure> {
    let checkpoint_path = dir.join(CHECKPOINT_FILE);
    check_record_seed(dir, record, experiment)?;
    let mut state = if checkpoint_path.exists() {
        Checkpoint::load(
            &checkpoint_path,
            &record.fingerprint,
            optimizer,
            experiment.config().seed,
        )
        .map_err(Failure::bad_input)?
        .state
    } else if record.generations == 0 {
        // Stopped between run.json and the first checkpoint, before any evaluation.
        RunState::new(optimizer.init())
    } else {
        return Err(Failure::bad_input(format!(
            "{}: missing, but {} records {} generations: the run folder was edited",
            checkpoint_path.display(),
            dir.join(RUN_FILE).display(),
            record.generations
        )));
    };
    let done = state.progress.generation;
    // run.json is written after each generation, before its checkpoint.
    if record.generations < done || record.generations > done + 1 {
        return Err(Failure::bad_input(format!(
            "{}: records {} generations, but {} holds {done}: the files belong to different runs \
             or were edited",
            dir.join(RUN_FILE).display(),
            record.generations,
            checkpoint_path.display()
        )));
    }
    let log = dir.join(FITNESS_LOG_FILE);
    restore_history(&log, &mut state.progress).map_err(Failure::bad_input)?;
    // A trial's fitness lies in [0, 1]; a generation without a finite one records f64::MIN.
    let sane = |v: f64| (0.0..=1.0).contains(&v) || v == f64::MIN;
    if let Some(s) = state
        .progress
        .history
        .iter()
        .find(|s| ![s.best, s.mean, s.median, s.min].into_iter().all(sane))
    {
        return Err(Failure::bad_input(format!(
            "{}: generation {} records a fitness outside [0, 1]: the log was edited",
            log.display(),
            s.generation
        )));
    }
    check_champion_file(&dir.join(CHAMPION_FILE), record)?;
    let p = &state.progress;
    for (name, champion) in [("best evaluation", &p.best), ("champion", &p.champion)] {
        if let Some(c) = champion {
            experiment.recheck(c).map_err(|e| {
                Failure::bad_input(format!(
                    "{}: the {name} does not re-evaluate to its record: {e}",
                    checkpoint_path.display()
                ))
            })?;
        }
    }
    optimizer
        .check_state(&state.optimizer)
        .map_err(|e| Failure::bad_input(format!("{}: {e}", checkpoint_path.display())))?;
    Ok(state)
}

/// Refuses a champion file that exists but cannot be read, is not a champion file, does not
/// fit its experiment, or belongs to another experiment than the run's. (A missing one is
/// written again from the checkpoint.)
fn check_champion_file(path: &Path, record: &RunRecord) -> Result<(), Failure> {
    if !path.exists() && path.symlink_metadata().is_err() {
        return Ok(());
    }
    let (champion, experiment) = ChampionFile::load(path).map_err(|e| {
        Failure::bad_input(format!(
            "{e}; the run's champion is never replaced unread: repair or move the file, then \
             resume"
        ))
    })?;
    if experiment.fingerprint() != record.fingerprint {
        return Err(Failure::bad_input(format!(
            "{}: the champion of another experiment (fingerprint {}, the run's is {})",
            path.display(),
            experiment.fingerprint(),
            record.fingerprint
        )));
    }
    let run = path.with_file_name(RUN_FILE);
    if champion.seed != record.seed {
        return Err(Failure::bad_input(format!(
            "{}: seed {} disagrees with {}, which records seed {}: one of them was edited",
            path.display(),
            champion.seed,
            run.display(),
            record.seed
        )));
    }
    // The champion of generation g may be written just before run.json records g + 1.
    if champion.generation > record.generations {
        return Err(Failure::bad_input(format!(
            "{}: a champion of generation {}, but {} records {} generations: one of them was \
             edited",
            path.display(),
            champion.generation,
            run.display(),
            record.generations
        )));
    }
    Ok(())
}

/// Refuses a run record whose seed is not its experiment's: the seed of `run.json` is what
/// `compare` and the summaries report, so a changed one would be kept as a false record.
fn check_record_seed(
    dir: &Path,
    record: &RunRecord,
    experiment: &Experiment,
) -> Result<(), Failure> {
    let seed = experiment.config().seed;
    if record.seed != seed {
        return Err(Failure::bad_input(format!(
            "{}: records seed {}, but its experiment (the one its fingerprint and {} were made \
             from) has seed {seed}: the run record was edited",
            dir.join(RUN_FILE).display(),
            record.seed,
            dir.join(CHECKPOINT_FILE).display()
        )));
    }
    Ok(())
}
