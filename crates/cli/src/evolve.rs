//! `ares evolve`: run the optimiser of an experiment file, or resume a stopped run.

use crate::clock::now_utc;
use crate::output::write_stdout;
use crate::progress_bar::ProgressBar;
use crate::run_folder::{
    CHAMPION_FILE, CHECKPOINT_FILE, ChampionSummary, FITNESS_FILE, FITNESS_LOG_FILE,
    REPLICATES_FILE, RUN_FILE, ReadError, Replicates, RunRecord, Session, claim, claim_run_folder,
    lock_for_resume, replicate_folder, write_json,
};
use crate::run_lock::RunLock;
use crate::{Cluster, Engine, Failure};
use ares_evo::Optimizer;
use ares_evo::{
    AnyOptimizer, AnyState, Budget, Executor, FitnessCurveWriter, GenerationReport, Observer,
    Progress, RunState,
};
use ares_experiment::{ChampionWriter, Experiment, ExperimentConfig};
use ares_sim::scenario::{locate_problem, parse_toml};
use clap::Args;
use std::path::{Path, PathBuf};
use std::time::Instant;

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
    /// replicate is bit for bit the run of its seed alone. With --resume of a replicates
    /// folder: the new number of replicates, the next seeds added after the last.
    #[arg(long, value_name = "N")]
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
    /// Skip the champion's measurement on `task.measure_trials` fresh trials at the end of the
    /// session (for quick tests; champion.json then records `"measurement_skipped": true`).
    #[arg(long)]
    skip_measure: bool,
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
        skip_measure: args.skip_measure,
    };
    match (&args.resume, args.replicates) {
        (Some(dir), _) if dir.join(REPLICATES_FILE).exists() => resume_replicates(dir, args, &node),
        (Some(dir), Some(_)) if dir.is_dir() => Err(Failure::bad_input(format!(
            "--replicates with --resume: {} is a single run, not a replicates folder (no {REPLICATES_FILE})",
            dir.display()
        ))),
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
    /// `--skip-measure`: every rank leaves the champion's end-of-session measurement out.
    skip_measure: bool,
}

impl Node<'_> {
    /// Whether this process writes the run's files and prints (rank 0, or alone).
    fn writes(&self) -> bool {
        self.cluster.is_coordinator()
    }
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
        Replicates::write(&dir, &config.name, &seeds)?;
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
            Replicates::write(&dir, &config.name, &seeds)?;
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
    let mut summary = Replicates::read(dir).map_err(|e| {
        Failure::bad_input(format!(
            "{}: not an ares replicates file: {e}",
            path.display()
        ))
    })?;
    if let Some(n) = args.replicates {
        summary.seeds = more_seeds(&summary.seeds, n, &path)?;
    }
    for &seed in &summary.seeds {
        let one = dir.join(replicate_folder(seed));
        if one.join(RUN_FILE).exists() {
            resume(&one, args, node)?;
        } else {
            // Killed before this replicate began: start it afresh from the first one's record.
            let first = dir.join(replicate_folder(summary.seeds[0]));
            let record = RunRecord::read(&first).ok().ok_or_else(|| {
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
            Replicates::write(dir, &summary.experiment, &summary.seeds)?;
        }
    }
    Ok(())
}

/// The seeds of a replicates study grown to `n` replicates by the seeds that follow its last
/// (`path`: its summary, for errors).
fn more_seeds(seeds: &[u64], n: u64, path: &Path) -> Result<Vec<u64>, Failure> {
    let have = seeds.len() as u64;
    if !(have..=10_000).contains(&n) {
        return Err(Failure::bad_input(format!(
            "--replicates {n}: {} holds {have} replicates; give a number from {have} to 10000",
            path.display()
        )));
    }
    let last = seeds.last().copied().unwrap_or(0);
    let mut grown = seeds.to_vec();
    for i in 1..=n - have {
        let seed = last.checked_add(i).ok_or_else(|| {
            Failure::bad_input(format!(
                "--replicates {n}: the seeds after {last} would pass {}",
                u64::MAX
            ))
        })?;
        grown.push(seed);
    }
    Ok(grown)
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
    let mut record = RunRecord::new(experiment, threads, started.clone());
    if node.writes() {
        record.write(dir)?;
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
        Some(lock_for_resume(dir)?)
    } else {
        None
    };
    let mut record = RunRecord::read(dir).map_err(|e| {
        let what = match e {
            ReadError::Io(_) => "cannot read the run record",
            ReadError::Json(_) => "not an ares run record",
        };
        Failure::bad_input(format!("{}: {what}: {e}", run_path.display()))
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
    clock: Instant,
    seconds_before: f64,
    /// The record's robot-steps and the executor's cost when the session started.
    robot_steps_before: u64,
    cost_before: u64,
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
        // The executor's cost counts every process's robot-steps.
        r.robot_steps = self.robot_steps_before + p.cost.saturating_sub(self.cost_before);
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

/// A worker rank's session: the same run with nothing written; it takes part in the
/// champion's re-measurement as in every evaluation.
fn run_worker(
    experiment: &Experiment,
    optimizer: &AnyOptimizer,
    state: RunState<AnyState>,
    budget: Budget,
    node: &Node<'_>,
) -> Result<(), Failure> {
    let evaluator = node.evaluator;
    let seed = experiment.config().seed;
    // The same run with nothing written: the executor measures the champion on every rank,
    // as it evaluates.
    let executor = Executor::new(optimizer, experiment, evaluator, seed)
        .champion_policy(experiment.champion_policy())
        .measure_champion(experiment.measure_champion() && !node.skip_measure);
    let clock = Instant::now();
    executor
        .run(state, budget, &mut [])
        .map_err(|e| Failure::Other(anyhow::anyhow!("{e}")))?;
    node.cluster
        .report_traffic(evaluator, clock.elapsed().as_secs_f64());
    Ok(())
}

/// What a session did, for its closing lines.
struct Summary {
    /// Generations done before the session.
    done_before: u64,
    /// Evaluations done before the session.
    evaluations_before: u64,
    /// The executor's cost (robot-steps of every process) before the session.
    cost_before: u64,
    /// The session's wall time (s).
    seconds: f64,
    /// Threads per process.
    threads: usize,
}

impl Summary {
    /// The lines printed at the end of a session: the run folder, the work done and how fast,
    /// the champion and the pictures.
    fn text(
        &self,
        dir: &Path,
        optimizer: &AnyOptimizer,
        state: &RunState<AnyState>,
        pictures: &[PathBuf],
    ) -> String {
        let Self {
            done_before,
            evaluations_before,
            cost_before,
            seconds,
            threads,
        } = *self;
        let generations = state.progress.generation;
        let new_evaluations = state.progress.evaluations - evaluations_before;
        let best = state.progress.champion.as_ref();
        format!(
            "run folder  {}\ngenerations {} (this session {}), {} evaluations in {:.1} s ({:.0} evaluations/s, {:.3e} robot-steps/s, {} threads, {})\nchampion    fitness {:.6} (generation {}, individual {}), {} on the selection set\npictures    {}\n",
            dir.display(),
            generations,
            generations.saturating_sub(done_before),
            new_evaluations,
            seconds,
            new_evaluations as f64 / seconds.max(1e-9),
            state.progress.cost.saturating_sub(cost_before) as f64 / seconds.max(1e-9),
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
        )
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
    let cost_before = state.progress.cost;
    record.finished = None;
    record.sessions.push(Session {
        started: session_start,
        threads,
        until_generation: budget.generations,
    });
    let seed = experiment.config().seed;
    if !node.writes() {
        return run_worker(experiment, optimizer, state, budget, node);
    }
    record.write(dir)?;
    let measure = experiment.measure_champion() && !node.skip_measure;
    let mut progress = ProgressBar::new(budget, &state.progress, quiet)
        .with_measure_trials(experiment.config().task.measure_trials);
    let mut curve = FitnessCurveWriter::new(dir.join(FITNESS_FILE), dir.join(FITNESS_LOG_FILE));
    let mut champion = ChampionWriter::new(dir.join(CHAMPION_FILE), experiment)
        .measurement_skipped(experiment.measure_champion() && node.skip_measure);
    let clock = Instant::now();
    let mut run_record = RunRecordWriter {
        path: dir.join(RUN_FILE),
        seconds_before: record.seconds,
        robot_steps_before: record.robot_steps,
        cost_before,
        record,
        clock,
    };
    let executor = Executor::new(optimizer, experiment, evaluator, seed)
        .champion_policy(experiment.champion_policy())
        .measure_champion(measure)
        .checkpoint_to(
            dir.join(CHECKPOINT_FILE),
            run_record.record.fingerprint.clone(),
            1,
        );
    let result = {
        let mut stop = crate::stop::StopObserver;
        let mut observers: [&mut dyn Observer; 5] = [
            &mut stop,
            &mut progress,
            &mut curve,
            &mut champion,
            &mut run_record,
        ];
        executor.run(state, budget, &mut observers)
    };
    let state = result.map_err(|e| Failure::Other(anyhow::anyhow!("{e}")))?;
    crate::archive::write_archive(dir, experiment, optimizer, &state.optimizer)?;
    let seconds = clock.elapsed().as_secs_f64();
    node.cluster.report_traffic(evaluator, seconds);
    let pictures = crate::plot::write_run_pictures(dir)?;
    let summary = Summary {
        done_before,
        evaluations_before,
        cost_before,
        seconds,
        threads,
    };
    write_stdout(&summary.text(dir, optimizer, &state, &pictures))
}
