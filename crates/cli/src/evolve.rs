//! `ares evolve`: run the optimiser of an experiment file, or resume a stopped run.

use crate::clock::now_utc;
use crate::output::write_stdout;
use crate::progress_bar::ProgressBar;
use crate::run_lock::{RunLock, in_use, is_housekeeping, sweep_temp_files};
use crate::{Cluster, Engine, Failure};
use anyhow::Context;
use ares_evo::Optimizer;
use ares_evo::{
    AnyOptimizer, AnyState, Executor, FitnessCurveWriter, GenerationReport, Observer, Progress,
    RunState,
};
use ares_experiment::{ChampionWriter, Experiment, ExperimentConfig};
use ares_sim::export::write_atomic;
use ares_sim::scenario::{locate_problem, parse_toml};
use clap::Args;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The files of a run folder.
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

/// Arguments of `ares evolve`.
#[derive(Debug, Args)]
pub struct EvolveArgs {
    /// The experiment file (TOML).
    #[arg(required_unless_present = "resume", conflicts_with = "resume")]
    experiment: Option<PathBuf>,
    /// Continue the stopped (or finished) run in this folder.
    #[arg(long, value_name = "RUN_DIR")]
    resume: Option<PathBuf>,
    /// The run folder (must not exist yet, or be empty). Default: `<output>/<name>`, or
    /// `<output>/<name>-2`, `-3`, ... if taken.
    #[arg(short, long, value_name = "DIR", conflicts_with = "resume")]
    out: Option<PathBuf>,
    /// Master seed, instead of the file's (with --replicates: the first seed).
    #[arg(long, conflicts_with = "resume")]
    seed: Option<u64>,
    /// Run N replicates, seeds S, S+1, ..., S+N-1 (S: --seed or the file's), each in its own
    /// folder `seed-<s>` under the run folder, with a summary in `replicates.json`. Each
    /// replicate is bit for bit the run of its seed alone.
    #[arg(long, value_name = "N", conflicts_with = "resume")]
    replicates: Option<u64>,
    /// Threads evaluating the population (default: all cores). Results do not depend on it.
    #[arg(short = 'j', long)]
    threads: Option<usize>,
    /// Generations to run in all, instead of the file's (when resuming: the new total).
    #[arg(long)]
    generations: Option<u64>,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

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
    /// Robot-steps simulated (champion re-evaluations included).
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

pub(crate) fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).context("encoding JSON")?;
    write_atomic(path, format!("{text}\n").as_bytes())
        .with_context(|| format!("{}: cannot write the file", path.display()))?;
    Ok(())
}

/// Runs `ares evolve` (on every rank of an MPI job: rank 0 alone writes and prints).
pub fn run(args: &EvolveArgs, cluster: &Cluster) -> Result<(), Failure> {
    let threads = crate::threads(args.threads)?;
    if args.generations == Some(0) {
        return Err(Failure::bad_input(
            "--generations 0: give at least 1 generation",
        ));
    }
    let evaluator = cluster.evaluator(threads)?;
    let node = Node {
        cluster,
        evaluator: &evaluator,
        threads,
    };
    match (&args.resume, args.replicates) {
        (Some(dir), _) if dir.join(REPLICATES_FILE).exists() => resume_replicates(dir, args, &node),
        (Some(dir), _) => resume(dir, args, &node),
        (None, Some(n)) => start_replicates(n, args, &node),
        (None, None) => start(args, &node),
    }
}

/// Where a command runs: its cluster, its evaluator, its threads per process.
struct Node<'a> {
    cluster: &'a Cluster,
    evaluator: &'a Engine,
    threads: usize,
}

impl Node<'_> {
    /// Whether this process writes the run's files and prints (rank 0, or alone).
    fn writes(&self) -> bool {
        self.cluster.is_coordinator()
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

fn replicate_folder(seed: u64) -> String {
    format!("seed-{seed}")
}

fn summarise(dir: &Path, seed: u64) -> ReplicateSummary {
    let folder = replicate_folder(seed);
    let record: Option<RunRecord> = std::fs::read_to_string(dir.join(&folder).join(RUN_FILE))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    ReplicateSummary {
        seed,
        folder,
        generations: record.as_ref().map_or(0, |r| r.generations),
        evaluations: record.as_ref().map_or(0, |r| r.evaluations),
        champion: record.and_then(|r| r.champion),
    }
}

fn write_replicates(dir: &Path, experiment: &str, seeds: &[u64]) -> Result<(), Failure> {
    let summary = Replicates {
        format: "ares-replicates-1".into(),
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

fn start_replicates(n: u64, args: &EvolveArgs, node: &Node<'_>) -> Result<(), Failure> {
    if !(1..=10_000).contains(&n) {
        return Err(Failure::bad_input(format!(
            "--replicates {n}: give a number of replicates from 1 to 10000"
        )));
    }
    let (src, file, config) = read_experiment(args)?;
    // Check the experiment once, before any folder is made.
    Experiment::from_config(config.clone())
        .map_err(|p| Failure::bad_input(locate_problem(&src, &file, p)))?;
    let first = config.seed;
    let seeds: Vec<u64> = (0..n)
        .map(|i| first.checked_add(i))
        .collect::<Option<_>>()
        .ok_or_else(|| {
            Failure::bad_input(format!(
                "--seed {first} --replicates {n}: the seeds would pass {}",
                u64::MAX
            ))
        })?;
    let (dir, _lock) = if node.writes() {
        let (dir, lock) = claim_run_folder(args.out.as_deref(), &config)?;
        write_replicates(&dir, &config.name, &seeds)?;
        (dir, Some(lock))
    } else {
        (PathBuf::new(), None)
    };
    for &seed in &seeds {
        let mut one = config.clone();
        one.seed = seed;
        let experiment = Experiment::from_config(one)
            .map_err(|p| Failure::bad_input(locate_problem(&src, &file, p)))?;
        let one = dir.join(replicate_folder(seed));
        let _lock = if node.writes() {
            Some(claim(&one)?)
        } else {
            None
        };
        run_new(&experiment, &one, node, args.quiet)?;
        if node.writes() {
            write_replicates(&dir, &config.name, &seeds)?;
        }
    }
    if !node.writes() {
        return Ok(());
    }
    write_stdout(&format!(
        "replicates  {} seeds {}..{} in {}\n",
        seeds.len(),
        first,
        seeds[seeds.len() - 1],
        dir.display()
    ))
}

fn resume_replicates(dir: &Path, args: &EvolveArgs, node: &Node<'_>) -> Result<(), Failure> {
    let path = dir.join(REPLICATES_FILE);
    let _lock = if node.writes() {
        Some(RunLock::acquire(dir)?)
    } else {
        None
    };
    let summary: Replicates = std::fs::read_to_string(&path)
        .map_err(|e| e.to_string())
        .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
        .map_err(|e| {
            Failure::bad_input(format!(
                "{}: not an ares replicates file: {e}",
                path.display()
            ))
        })?;
    for &seed in &summary.seeds {
        let one = dir.join(replicate_folder(seed));
        if one.join(RUN_FILE).exists() {
            resume(&one, args, node)?;
        } else {
            // Killed before this replicate began: start it afresh from the first one's record.
            let first = dir.join(replicate_folder(summary.seeds[0]));
            let record: RunRecord = std::fs::read_to_string(first.join(RUN_FILE))
                .ok()
                .and_then(|t| serde_json::from_str(&t).ok())
                .ok_or_else(|| {
                    Failure::bad_input(format!(
                        "{}: no run record to restart replicate {seed} from",
                        first.display()
                    ))
                })?;
            let mut config = record.experiment;
            config.seed = seed;
            if let Some(g) = args.generations {
                config.optimizer.set_generations(g);
            }
            let experiment = Experiment::from_config(config)
                .map_err(|p| Failure::bad_input(format!("{}: {p}", first.display())))?;
            let _lock = if node.writes() {
                let _ = std::fs::remove_dir_all(&one);
                Some(claim(&one)?)
            } else {
                None
            };
            run_new(&experiment, &one, node, args.quiet)?;
        }
        if node.writes() {
            write_replicates(dir, &summary.experiment, &summary.seeds)?;
        }
    }
    Ok(())
}

/// The experiment file of `args` with `--seed` and `--generations` applied: its text, its
/// path and the parsed configuration.
fn read_experiment(args: &EvolveArgs) -> Result<(String, PathBuf, ExperimentConfig), Failure> {
    let file = args.experiment.clone().unwrap_or_default();
    // Text that is not UTF-8 is refused at the line and column of its first bad byte.
    let src = ares_sim::scenario::read_text(&file).map_err(Failure::bad_input)?;
    let mut config: ExperimentConfig = parse_toml(&src, &file).map_err(Failure::bad_input)?;
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    if let Some(g) = args.generations {
        config.optimizer.set_generations(g);
    }
    Ok((src, file, config))
}

fn start(args: &EvolveArgs, node: &Node<'_>) -> Result<(), Failure> {
    let (src, file, config) = read_experiment(args)?;
    let experiment = Experiment::from_config(config)
        .map_err(|p| Failure::bad_input(locate_problem(&src, &file, p)))?;
    let (dir, _lock) = if node.writes() {
        let (dir, lock) = claim_run_folder(args.out.as_deref(), experiment.config())?;
        (dir, Some(lock))
    } else {
        (PathBuf::new(), None)
    };
    run_new(&experiment, &dir, node, args.quiet)
}

/// A new run of `experiment` in the folder `dir` (claimed by the caller: made, locked, empty).
fn run_new(
    experiment: &Experiment,
    dir: &Path,
    node: &Node<'_>,
    quiet: bool,
) -> Result<(), Failure> {
    let threads = node.threads;
    let started = now_utc();
    let mut record = RunRecord {
        ares_version: env!("CARGO_PKG_VERSION").into(),
        experiment: experiment.config().clone(),
        seed: experiment.config().seed,
        fingerprint: experiment.fingerprint(),
        threads,
        started: started.clone(),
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
    };
    if node.writes() {
        write_json(&dir.join(RUN_FILE), &record)?;
    }
    let optimizer = optimizer(experiment)?;
    if node.writes() {
        crate::archive::store_centroids(dir, &optimizer)?;
    }
    let state = RunState::new(optimizer.init());
    evolve(
        experiment,
        &optimizer,
        state,
        dir,
        &mut record,
        started,
        node,
        quiet,
    )
}

fn resume(dir: &Path, args: &EvolveArgs, node: &Node<'_>) -> Result<(), Failure> {
    let threads = node.threads;
    let run_path = dir.join(RUN_FILE);
    if !run_path.is_file() {
        return Err(Failure::bad_input(format!(
            "{}: cannot read the run record: no such file; --resume takes a run folder written \
             by ares evolve",
            run_path.display()
        )));
    }
    // Locked before anything is read: what is read is not being written.
    let _lock = if node.writes() {
        let lock = RunLock::acquire(dir)?;
        sweep_temp_files(dir)?;
        Some(lock)
    } else {
        None
    };
    let text = std::fs::read_to_string(&run_path).map_err(|e| {
        Failure::bad_input(format!(
            "{}: cannot read the run record: {e}",
            run_path.display()
        ))
    })?;
    let mut record: RunRecord = serde_json::from_str(&text).map_err(|e| {
        Failure::bad_input(format!(
            "{}: not an ares run record: {e}",
            run_path.display()
        ))
    })?;
    let mut config = record.experiment.clone();
    // Run records written while `[task]` was one flat table hold every task's keys.
    ares_experiment::TaskRegistry::builtin().drop_foreign_keys(&mut config.task);
    if let Some(g) = args.generations {
        config.optimizer.set_generations(g);
    }
    let experiment = Experiment::from_config(config).map_err(|p| {
        Failure::bad_input(format!(
            "{}: the recorded experiment does not check: {p}",
            run_path.display()
        ))
    })?;
    let version = format!("{}-", Experiment::FINGERPRINT_VERSION);
    if !record.fingerprint.starts_with(&version) {
        return Err(Failure::bad_input(format!(
            "{}: the run was made by an earlier ares, whose experiments had another shape \
             (fingerprint {:?}, this ares writes {version}...); it cannot be resumed: start a \
             new run",
            run_path.display(),
            record.fingerprint
        )));
    }
    if experiment.fingerprint() != record.fingerprint {
        return Err(Failure::bad_input(format!(
            "{}: the recorded experiment does not match its fingerprint; the run record was edited",
            run_path.display()
        )));
    }
    let optimizer = crate::archive::stored_optimizer(&experiment, dir)?;
    let state = crate::resume_state::resume_state(dir, &record, &experiment, &optimizer)?;
    let done = state.progress.generation;
    let total = experiment.config().optimizer.budget().generations;
    if total < done {
        return Err(Failure::bad_input(format!(
            "--generations {total}: the run has already completed {done} generations; give a larger total"
        )));
    }
    record.experiment = experiment.config().clone();
    record.threads = threads;
    evolve(
        &experiment,
        &optimizer,
        state,
        dir,
        &mut record,
        now_utc(),
        node,
        args.quiet,
    )
}

fn optimizer(experiment: &Experiment) -> Result<AnyOptimizer, Failure> {
    let c = experiment.config();
    let (bounds, space) = (experiment.spec().bounds(), experiment.descriptor_space());
    AnyOptimizer::new_described(&c.optimizer, bounds, &space, c.seed).map_err(Failure::bad_input)
}

/// Keeps `run.json` current after every generation, so that a run killed mid-way still says
/// how far it got, how long it took and which sessions it had.
struct RunRecordWriter<'a> {
    path: PathBuf,
    record: &'a mut RunRecord,
    experiment: &'a Experiment,
    clock: Instant,
    seconds_before: f64,
    robot_steps_before: u64,
}

impl RunRecordWriter<'_> {
    fn update(&mut self, p: &Progress) {
        let r = &mut *self.record;
        r.generations = p.generation;
        r.evaluations = p.evaluations;
        r.non_finite_fitness = p.non_finite;
        r.best_fitness = p.best.as_ref().map(|b| b.fitness);
        r.champion = p.champion.as_ref().map(|c| ChampionSummary {
            generation: c.generation,
            individual: c.individual,
            fitness: c.fitness,
            selection_fitness: c.selection_fitness,
        });
        r.seconds = self.seconds_before + self.clock.elapsed().as_secs_f64();
        r.robot_steps = self.robot_steps_before + self.experiment.robot_steps();
        r.evaluations_per_second = r.evaluations as f64 / r.seconds.max(1e-9);
        r.robot_steps_per_second = r.robot_steps as f64 / r.seconds.max(1e-9);
    }

    fn write(&self) -> Result<(), ares_evo::EvoError> {
        write_json(&self.path, &*self.record)
            .map_err(|e| ares_evo::EvoError::Io(format!("{}: {e}", self.path.display())))
    }
}

impl Observer for RunRecordWriter<'_> {
    fn generation(
        &mut self,
        progress: &Progress,
        _report: &GenerationReport<'_>,
    ) -> Result<(), ares_evo::EvoError> {
        self.update(progress);
        self.write()
    }

    fn finish(&mut self, progress: &Progress) -> Result<(), ares_evo::EvoError> {
        self.update(progress);
        self.record.finished = Some(now_utc());
        self.write()
    }
}

#[allow(clippy::too_many_arguments)]
fn evolve(
    experiment: &Experiment,
    optimizer: &AnyOptimizer,
    state: RunState<AnyState>,
    dir: &Path,
    record: &mut RunRecord,
    session_start: String,
    node: &Node<'_>,
    quiet: bool,
) -> Result<(), Failure> {
    let (threads, evaluator) = (node.threads, node.evaluator);
    // Every rank has read its inputs; none is written before all agree on them.
    node.cluster
        .agree(evaluator, "the experiment and its starting state", || {
            format!("{:?}", (&record.fingerprint, &state))
        })?;
    let budget = experiment.config().optimizer.budget();
    let done_before = state.progress.generation;
    let evaluations_before = state.progress.evaluations;
    record.finished = None;
    record.sessions.push(Session {
        started: session_start,
        threads,
        until_generation: budget.generations,
    });
    let seed = experiment.config().seed;
    if !node.writes() {
        // A worker rank: the same run with nothing written (the executor measures the champion
        // on every rank, as it evaluates).
        let executor = Executor::new(optimizer, experiment, evaluator, seed)
            .champion_policy(experiment.champion_policy())
            .measure_champion(experiment.measure_champion());
        let clock = Instant::now();
        executor
            .run(state, budget, &mut [])
            .map_err(|e| Failure::Other(anyhow::anyhow!("{e}")))?;
        node.cluster
            .report_traffic(evaluator, clock.elapsed().as_secs_f64());
        return Ok(());
    }
    write_json(&dir.join(RUN_FILE), record)?;
    let mut progress = ProgressBar::new(budget.generations, done_before, quiet);
    let mut curve = FitnessCurveWriter::new(dir.join(FITNESS_FILE), dir.join(FITNESS_LOG_FILE));
    let mut champion = ChampionWriter::new(dir.join(CHAMPION_FILE), experiment);
    let clock = Instant::now();
    let mut run_record = RunRecordWriter {
        path: dir.join(RUN_FILE),
        seconds_before: record.seconds,
        robot_steps_before: record.robot_steps,
        record,
        experiment,
        clock,
    };
    let executor = Executor::new(optimizer, experiment, evaluator, seed)
        .champion_policy(experiment.champion_policy())
        .measure_champion(experiment.measure_champion())
        .checkpoint_to(
            dir.join(CHECKPOINT_FILE),
            run_record.record.fingerprint.clone(),
            1,
        );
    let result = {
        let mut observers: [&mut dyn Observer; 4] =
            [&mut progress, &mut curve, &mut champion, &mut run_record];
        executor.run(state, budget, &mut observers)
    };
    let state = result.map_err(|e| Failure::Other(anyhow::anyhow!("{e}")))?;
    crate::archive::write_archive(dir, experiment, optimizer, &state.optimizer)?;
    let seconds = clock.elapsed().as_secs_f64();
    node.cluster.report_traffic(evaluator, seconds);
    let generations = state.progress.generation;
    let new_evaluations = state.progress.evaluations - evaluations_before;
    let best = state.progress.champion.as_ref();
    let pictures = crate::plot::write_run_pictures(dir)?;
    write_stdout(&format!(
        "run folder  {}\ngenerations {} (this session {}), {} evaluations in {:.1} s ({:.0} evaluations/s, {:.3e} robot-steps/s, {} threads, {})\nchampion    fitness {:.6} (generation {}, individual {}), {} on the selection set\npictures    {}\n",
        dir.display(),
        generations,
        generations.saturating_sub(done_before),
        new_evaluations,
        seconds,
        new_evaluations as f64 / seconds.max(1e-9),
        experiment.robot_steps() as f64 / seconds.max(1e-9),
        threads,
        optimizer.kind(),
        best.map_or(f64::NAN, |b| b.fitness),
        best.map_or(0, |b| b.generation),
        best.map_or(0, |b| b.individual),
        best.and_then(|b| b.selection_fitness)
            .map_or_else(|| "not tested".to_string(), |f| format!("{f:.6}")),
        pictures
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", "),
    ))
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
fn claim(dir: &Path) -> Result<RunLock, Failure> {
    if holds_files(dir) {
        return Err(if RunLock::is_held(dir) {
            in_use(dir)
        } else {
            not_empty(dir)
        });
    }
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the run folder", dir.display()))?;
    let lock = RunLock::acquire(dir)?;
    if holds_files(dir) {
        return Err(not_empty(dir));
    }
    sweep_temp_files(dir)?;
    Ok(lock)
}

/// The run folder, claimed ([`claim`]): `--out` if given (refused if it holds anything), else
/// the first free one of `<output>/<name>`, `<output>/<name>-2`, ...
fn claim_run_folder(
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
