//! The run folder: the names of its files, `run.json` ([`RunRecord`], with its sessions),
//! `replicates.json` ([`Replicates`]), claiming a new folder (made, locked, empty) and the sweep
//! of a killed writer's temporary files. `evolve`, `plot`, `compare`, `validate` and resume read
//! and write the folder through this module.
//!
//! ```text
//! <run>/run.json          what was run, how, when and how fast (RunRecord)
//! <run>/fitness.jsonl     one line per generation, appended as the run goes
//! <run>/fitness.json      the fitness curve, written when a session ends
//! <run>/champion.json     the champion
//! <run>/checkpoint.json   the latest checkpoint
//! <run>/validation.json   written by `ares validate`
//! <run>/.ares-lock        the lock (never removed)
//! <replicates>/replicates.json, <replicates>/seed-<s>/...   one run folder per seed
//! ```

use crate::Failure;
use crate::run_lock::{RunLock, in_use, is_housekeeping};
use anyhow::Context;
use ares_experiment::{Experiment, ExperimentConfig};
use ares_sim::export::write_atomic;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub(crate) use crate::run_lock::sweep_temp_files;

/// The run record.
pub const RUN_FILE: &str = "run.json";
/// The fitness curve (written when a session ends).
pub const FITNESS_FILE: &str = "fitness.json";
/// The fitness log: one JSON line per generation, appended as the run goes.
pub const FITNESS_LOG_FILE: &str = "fitness.jsonl";
/// The champion.
pub const CHAMPION_FILE: &str = "champion.json";
/// The latest checkpoint.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";
/// The summary of a replicates folder.
pub const REPLICATES_FILE: &str = "replicates.json";
/// The validation of the champion (written by `ares validate`).
pub const VALIDATION_FILE: &str = "validation.json";
/// The format tag of `replicates.json`.
pub const REPLICATES_FORMAT: &str = "ares-replicates-1";

/// `run.json`: what was run, how, when, and how fast.
#[derive(Debug, Serialize, Deserialize)]
pub struct RunRecord {
    /// The ares version.
    pub ares_version: String,
    /// The experiment with every default filled in.
    pub experiment: ExperimentConfig,
    /// The master seed.
    pub seed: u64,
    /// The experiment's fingerprint (checkpoints must carry the same).
    pub fingerprint: String,
    /// Threads used by the latest session.
    pub threads: usize,
    /// When the run started.
    pub started: String,
    /// When it last ended; None while running (or if killed).
    pub finished: Option<String>,
    /// Generations completed.
    pub generations: u64,
    /// Genome evaluations in all.
    pub evaluations: u64,
    /// Fitnesses that came out NaN or infinite (scored as the worst).
    pub non_finite_fitness: u64,
    /// The optimiser's kind.
    #[serde(default)]
    pub optimizer: String,
    /// Best fitness of any evaluation (the GA's own record; often a lucky one).
    pub best_fitness: Option<f64>,
    /// The champion (champion.json): its generation, individual, evaluation fitness and
    /// selection-set fitness.
    #[serde(default)]
    pub champion: Option<ChampionSummary>,
    /// Wall time of the sessions (s).
    pub seconds: f64,
    /// Evaluations per second over the sessions.
    pub evaluations_per_second: f64,
    /// Robot-steps the evolution simulated, on every process: evaluations, selection re-tests
    /// and the champion's measurement (what `[optimizer] robot_steps` budgets).
    pub robot_steps: u64,
    /// Robot-steps per second over the sessions.
    pub robot_steps_per_second: f64,
    /// Each session: start time, threads, generations reached.
    pub sessions: Vec<Session>,
}

/// The champion as run.json records it.
#[derive(Debug, Serialize, Deserialize)]
pub struct ChampionSummary {
    /// Generation of its evaluation.
    pub generation: u64,
    /// Its index there.
    pub individual: u64,
    /// Its fitness in that evaluation.
    pub fitness: f64,
    /// Its fitness on the selection set, by which it was chosen.
    pub selection_fitness: Option<f64>,
}

/// One invocation of `ares evolve` on a run.
#[derive(Debug, Serialize, Deserialize)]
pub struct Session {
    /// When it started.
    pub started: String,
    /// Threads.
    pub threads: usize,
    /// Generation count it ran to.
    pub until_generation: u64,
}

/// Why a file of the run folder could not be read.
#[derive(Debug)]
pub(crate) enum ReadError {
    /// The file could not be read.
    Io(std::io::Error),
    /// It is not the JSON expected.
    Json(serde_json::Error),
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Io(e) => e.fmt(f),
            Self::Json(e) => e.fmt(f),
        }
    }
}

/// Reads the JSON file `path` as a `T`.
fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T, ReadError> {
    let text = ares_rng::input::read_capped_text(path, ares_rng::input::MAX_RECORD_BYTES)
        .map_err(ReadError::Io)?;
    serde_json::from_str(&text).map_err(ReadError::Json)
}

/// Writes `value` to `path` as pretty JSON with a final newline, atomically.
pub(crate) fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).context("encoding JSON")?;
    write_atomic(path, format!("{text}\n").as_bytes())
        .with_context(|| format!("{}: cannot write the file", path.display()))?;
    Ok(())
}

impl RunRecord {
    /// The record of a new run of `experiment`, started at `started` on `threads` threads:
    /// nothing done yet, no session.
    pub fn new(experiment: &Experiment, threads: usize, started: String) -> Self {
        Self {
            ares_version: env!("CARGO_PKG_VERSION").into(),
            experiment: experiment.config().clone(),
            seed: experiment.config().seed,
            fingerprint: experiment.fingerprint(),
            threads,
            started,
            finished: None,
            generations: 0,
            evaluations: 0,
            non_finite_fitness: 0,
            optimizer: experiment.config().optimizer.kind().into(),
            best_fitness: None,
            champion: None,
            seconds: 0.0,
            evaluations_per_second: 0.0,
            robot_steps: 0,
            robot_steps_per_second: 0.0,
            sessions: Vec::new(),
        }
    }

    /// The record of the run folder `dir`.
    pub(crate) fn read(dir: &Path) -> Result<Self, ReadError> {
        read_json(&dir.join(RUN_FILE))
    }

    /// Writes it to the run folder `dir`.
    pub(crate) fn write(&self, dir: &Path) -> Result<(), Failure> {
        write_json(&dir.join(RUN_FILE), self)
    }
}

/// `replicates.json`: the runs of one experiment with consecutive seeds.
#[derive(Debug, Serialize, Deserialize)]
pub struct Replicates {
    /// Always "ares-replicates-1".
    pub format: String,
    /// The experiment's name.
    pub experiment: String,
    /// The seeds, in order.
    pub seeds: Vec<u64>,
    /// One entry per replicate, filled in as each finishes.
    pub runs: Vec<ReplicateSummary>,
}

/// One replicate as `replicates.json` records it.
#[derive(Debug, Serialize, Deserialize)]
pub struct ReplicateSummary {
    /// Its seed.
    pub seed: u64,
    /// Its folder, relative to the replicates folder.
    pub folder: String,
    /// Generations completed.
    pub generations: u64,
    /// Evaluations spent.
    pub evaluations: u64,
    /// The champion's evaluation fitness and selection-set fitness.
    pub champion: Option<ChampionSummary>,
}

/// The folder of the replicate of seed `seed`, relative to the replicates folder.
pub(crate) fn replicate_folder(seed: u64) -> String {
    format!("seed-{seed}")
}

/// Whether `dir` is a replicates folder (holds `replicates.json`).
pub(crate) fn is_replicates(dir: &Path) -> bool {
    dir.join(REPLICATES_FILE).is_file()
}

fn summarise(dir: &Path, seed: u64) -> ReplicateSummary {
    let folder = replicate_folder(seed);
    let record = RunRecord::read(&dir.join(&folder)).ok();
    ReplicateSummary {
        seed,
        folder,
        generations: record.as_ref().map_or(0, |r| r.generations),
        evaluations: record.as_ref().map_or(0, |r| r.evaluations),
        champion: record.and_then(|r| r.champion),
    }
}

impl Replicates {
    /// The summary of the replicates folder `dir`.
    pub(crate) fn read(dir: &Path) -> Result<Self, ReadError> {
        read_json(&dir.join(REPLICATES_FILE))
    }

    /// The run folders of the replicates, in seed order.
    pub(crate) fn folders(&self, dir: &Path) -> Vec<PathBuf> {
        self.seeds
            .iter()
            .map(|&s| dir.join(replicate_folder(s)))
            .collect()
    }

    /// Writes the summary of the replicates folder `dir` of `experiment` with `seeds`, from
    /// the run records of the replicates begun so far.
    pub(crate) fn write(dir: &Path, experiment: &str, seeds: &[u64]) -> Result<(), Failure> {
        let summary = Self {
            format: REPLICATES_FORMAT.into(),
            experiment: experiment.into(),
            seeds: seeds.to_vec(),
            runs: seeds
                .iter()
                .filter(|&&s| dir.join(replicate_folder(s)).join(RUN_FILE).exists())
                .map(|&s| summarise(dir, s))
                .collect(),
        };
        write_json(&dir.join(REPLICATES_FILE), &summary)
    }
}

/// Whether `dir` holds a run, or anything else that is not ares's housekeeping (the lock, the
/// temporary files of a killed writer).
fn holds_files(dir: &Path) -> bool {
    dir.exists()
        && std::fs::read_dir(dir).map_or(true, |entries| {
            entries
                .flatten()
                .any(|e| !is_housekeeping(&e.file_name().to_string_lossy()))
        })
}

fn not_empty(dir: &Path) -> Failure {
    Failure::bad_input(format!(
        "{}: the folder exists and is not empty; a run never overwrites another: choose another --out, or continue it with --resume {}",
        dir.display(),
        dir.display()
    ))
}

/// Makes the new run folder `dir`, locks it and checks, under the lock, that it holds no
/// files, then sweeps a killed writer's temporary files. Refused (exit code 2) if another
/// command holds the folder or it holds files.
pub(crate) fn claim(dir: &Path) -> Result<RunLock, Failure> {
    if holds_files(dir) {
        return Err(if RunLock::is_held(dir) {
            in_use(dir)
        } else {
            not_empty(dir)
        });
    }
    make_folder(dir)?;
    let lock = RunLock::acquire(dir)?;
    if holds_files(dir) {
        return Err(not_empty(dir));
    }
    sweep_temp_files(dir)?;
    Ok(lock)
}

/// Makes the folder `dir` and its missing parents; if that fails, removes the parents it made
/// (a refused run leaves no empty `results/`). A path the user cannot have (a name too long, a
/// file where a folder goes, no permission) is bad input (exit code 2).
fn make_folder(dir: &Path) -> Result<(), Failure> {
    let missing: Vec<&Path> = dir
        .ancestors()
        .filter(|a| !a.as_os_str().is_empty())
        .take_while(|a| a.symlink_metadata().is_err())
        .collect();
    let Err(e) = std::fs::create_dir_all(dir) else {
        return Ok(());
    };
    for made in &missing {
        // Only empty folders go: the ones this call made, never a file or another's folder.
        let _ = std::fs::remove_dir(made);
    }
    use std::io::ErrorKind as K;
    let message = format!("{}: cannot create the run folder: {e}", dir.display());
    Err(match e.kind() {
        K::InvalidFilename | K::NotADirectory | K::AlreadyExists | K::PermissionDenied => {
            Failure::bad_input(message)
        }
        _ => Failure::Other(anyhow::anyhow!(message)),
    })
}

/// The run folder, claimed ([`claim`]): `--out` if given (refused if it holds anything), else
/// the first free one of `<output>/<name>`, `<output>/<name>-2`, ...
pub(crate) fn claim_run_folder(
    out: Option<&Path>,
    config: &ExperimentConfig,
) -> Result<(PathBuf, RunLock), Failure> {
    if let Some(dir) = out {
        return Ok((dir.to_path_buf(), claim(dir)?));
    }
    let base = Path::new(&config.output);
    for i in 1..10_000 {
        let dir = if i == 1 {
            base.join(&config.name)
        } else {
            base.join(format!("{}-{i}", config.name))
        };
        if holds_files(&dir) {
            continue;
        }
        // Taken by a command that started at the same moment: try the next name.
        match claim(&dir) {
            Ok(lock) => return Ok((dir, lock)),
            Err(Failure::BadInput(_)) => continue,
            Err(e) => return Err(e),
        }
    }
    Err(Failure::bad_input(format!(
        "{}: no free run folder name left",
        base.display()
    )))
}

/// Locks the existing run folder `dir` for a resume and sweeps a killed writer's temporary
/// files, before anything is read from it.
pub(crate) fn lock_for_resume(dir: &Path) -> Result<RunLock, Failure> {
    let lock = RunLock::acquire(dir)?;
    sweep_temp_files(dir)?;
    check_entry_kinds(dir)?;
    Ok(lock)
}

/// Refuses (exit code 2) a run folder where a file ares reads or writes (`*.json`, `*.jsonl`,
/// `*.svg`) is a symbolic link, a folder, a FIFO or a device: a resume would follow the link
/// out of the folder, block, or fail only after all its work. Entries are looked at without
/// following links.
pub(crate) fn check_entry_kinds(dir: &Path) -> Result<(), Failure> {
    let entries = std::fs::read_dir(dir)
        .with_context(|| format!("{}: cannot list the run folder", dir.display()))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let ours = [".json", ".jsonl", ".svg"]
            .iter()
            .any(|e| name.ends_with(e));
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        if ours && !kind.is_file() {
            let what = if kind.is_symlink() {
                "a symbolic link"
            } else if kind.is_dir() {
                "a folder"
            } else {
                "a FIFO, socket or device"
            };
            return Err(Failure::bad_input(format!(
                "{}: {what}, where the run keeps a regular file; the run folder was edited: \
                 move it away, then resume",
                entry.path().display()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replicate_folders_are_named_by_seed_in_order() {
        let r = Replicates {
            format: REPLICATES_FORMAT.into(),
            experiment: "x".into(),
            seeds: vec![7, 8, 10],
            runs: Vec::new(),
        };
        let dir = Path::new("reps");
        assert_eq!(
            r.folders(dir),
            [dir.join("seed-7"), dir.join("seed-8"), dir.join("seed-10")]
        );
    }

    #[test]
    fn a_missing_or_corrupt_record_is_told_apart() {
        let dir = std::env::temp_dir().join(format!("ares-run-folder-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert!(matches!(RunRecord::read(&dir), Err(ReadError::Io(_))));
        std::fs::write(dir.join(RUN_FILE), "{").unwrap();
        assert!(matches!(RunRecord::read(&dir), Err(ReadError::Json(_))));
        std::fs::remove_dir_all(dir).unwrap();
    }
}
