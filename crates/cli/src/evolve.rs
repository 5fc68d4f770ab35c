//! `ares evolve`: run the genetic algorithm of an experiment file, or resume a stopped run.

use crate::Failure;
use crate::clock::now_utc;
use crate::output::write_stdout;
use anyhow::Context;
use ares_evo::observers::{CheckpointWriter, FitnessCurveWriter, ProgressBar};
use ares_evo::{Checkpoint, GeneticAlgorithm, Observer, Population};
use ares_experiment::{ChampionWriter, Experiment, ExperimentConfig};
use ares_sim::export::write_atomic;
use ares_sim::scenario::{locate_problem, parse_toml};
use clap::Args;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The files of a run folder.
pub const RUN_FILE: &str = "run.json";
/// The fitness curve.
pub const FITNESS_FILE: &str = "fitness.json";
/// The champion.
pub const CHAMPION_FILE: &str = "champion.json";
/// The latest checkpoint.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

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
    #[arg(long, value_name = "DIR", conflicts_with = "resume")]
    out: Option<PathBuf>,
    /// Master seed, instead of the file's.
    #[arg(long, conflicts_with = "resume")]
    seed: Option<u64>,
    /// Threads evaluating the population (default: all cores). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Generations to run in all, instead of the file's (when resuming: the new total).
    #[arg(long)]
    generations: Option<u64>,
    /// No progress bar.
    #[arg(long)]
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

fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).context("encoding JSON")?;
    write_atomic(path, format!("{text}\n").as_bytes())
        .with_context(|| format!("{}: cannot write the file", path.display()))?;
    Ok(())
}

/// Runs `ares evolve`.
pub fn run(args: &EvolveArgs) -> Result<(), Failure> {
    let threads = match args.threads {
        Some(0) => return Err(Failure::bad_input("--threads 0: give at least 1 thread")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    if args.generations == Some(0) {
        return Err(Failure::bad_input(
            "--generations 0: give at least 1 generation",
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the evaluation threads")?;
    match &args.resume {
        Some(dir) => resume(dir, args, threads, &pool),
        None => start(args, threads, &pool),
    }
}

fn start(args: &EvolveArgs, threads: usize, pool: &rayon::ThreadPool) -> Result<(), Failure> {
    let file = args.experiment.as_deref().unwrap_or(Path::new(""));
    let src = std::fs::read_to_string(file).map_err(|e| {
        Failure::bad_input(format!("{}: cannot read the file: {e}", file.display()))
    })?;
    let mut config: ExperimentConfig = parse_toml(&src, file).map_err(Failure::bad_input)?;
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    if let Some(g) = args.generations {
        config.ga.generations = g;
    }
    let experiment = Experiment::from_config(config)
        .map_err(|p| Failure::bad_input(locate_problem(&src, file, p)))?;
    let dir = run_folder(args.out.as_deref(), experiment.config())?;
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("{}: cannot create the run folder", dir.display()))?;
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
        best_fitness: None,
        champion: None,
        seconds: 0.0,
        evaluations_per_second: 0.0,
        robot_steps: 0,
        robot_steps_per_second: 0.0,
        sessions: Vec::new(),
    };
    write_json(&dir.join(RUN_FILE), &record)?;
    let ga = genetic_algorithm(&experiment)?;
    let population = ga.initial_population();
    evolve(
        &experiment,
        &ga,
        population,
        &dir,
        &mut record,
        started,
        threads,
        pool,
        args.quiet,
    )
}

fn resume(
    dir: &Path,
    args: &EvolveArgs,
    threads: usize,
    pool: &rayon::ThreadPool,
) -> Result<(), Failure> {
    let run_path = dir.join(RUN_FILE);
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
    if let Some(g) = args.generations {
        config.ga.generations = g;
    }
    let experiment = Experiment::from_config(config).map_err(|p| {
        Failure::bad_input(format!(
            "{}: the recorded experiment does not check: key `{}`: {}",
            run_path.display(),
            p.key,
            p.message
        ))
    })?;
    if experiment.fingerprint() != record.fingerprint {
        return Err(Failure::bad_input(format!(
            "{}: the recorded experiment does not match its fingerprint; the run record was edited",
            run_path.display()
        )));
    }
    let checkpoint_path = dir.join(CHECKPOINT_FILE);
    let checkpoint =
        Checkpoint::load(&checkpoint_path, &record.fingerprint).map_err(Failure::bad_input)?;
    let done = checkpoint.population.generation + 1;
    let total = experiment.config().ga.generations;
    if total < done {
        return Err(Failure::bad_input(format!(
            "--generations {total}: the run has already completed {done} generations; give a larger total"
        )));
    }
    record.experiment = experiment.config().clone();
    record.threads = threads;
    let ga = genetic_algorithm(&experiment)?;
    evolve(
        &experiment,
        &ga,
        checkpoint.population,
        dir,
        &mut record,
        now_utc(),
        threads,
        pool,
        args.quiet,
    )
}

fn genetic_algorithm(experiment: &Experiment) -> Result<GeneticAlgorithm, Failure> {
    let c = experiment.config();
    GeneticAlgorithm::new(c.ga.clone(), experiment.spec().bounds(), c.seed)
        .map_err(Failure::bad_input)
}

/// Keeps `run.json` current after every generation, so that a run killed mid-way still says
/// how far it got, how long it took and which sessions it had.
struct RunRecordWriter<'a> {
    path: PathBuf,
    champion_path: PathBuf,
    record: &'a mut RunRecord,
    experiment: &'a Experiment,
    clock: Instant,
    seconds_before: f64,
    robot_steps_before: u64,
}

impl RunRecordWriter<'_> {
    fn update(&mut self, state: &Population) {
        let r = &mut *self.record;
        r.generations = if state.is_evaluated() {
            state.generation + 1
        } else {
            state.generation
        };
        r.evaluations = state.evaluations;
        r.non_finite_fitness = state.non_finite;
        r.best_fitness = state.best.as_ref().map(|b| b.fitness);
        r.champion = std::fs::read_to_string(&self.champion_path)
            .ok()
            .and_then(|t| serde_json::from_str::<ares_experiment::ChampionFile>(&t).ok())
            .map(|c| ChampionSummary {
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
    fn observe(
        &mut self,
        state: &Population,
        _stats: &ares_evo::GenerationStats,
    ) -> Result<(), ares_evo::EvoError> {
        self.update(state);
        self.write()
    }

    fn finish(&mut self, state: &Population) -> Result<(), ares_evo::EvoError> {
        self.update(state);
        self.record.finished = Some(now_utc());
        self.write()
    }
}

#[allow(clippy::too_many_arguments)]
fn evolve(
    experiment: &Experiment,
    ga: &GeneticAlgorithm,
    population: Population,
    dir: &Path,
    record: &mut RunRecord,
    session_start: String,
    threads: usize,
    pool: &rayon::ThreadPool,
    quiet: bool,
) -> Result<(), Failure> {
    let total = experiment.config().ga.generations;
    let done_before = if population.is_evaluated() {
        population.generation + 1
    } else {
        population.generation
    };
    let evaluations_before = population.evaluations;
    record.finished = None;
    record.sessions.push(Session {
        started: session_start,
        threads,
        until_generation: total,
    });
    write_json(&dir.join(RUN_FILE), record)?;
    let mut progress = ProgressBar::new(total, population.generation, quiet);
    let mut curve = FitnessCurveWriter::new(dir.join(FITNESS_FILE));
    let mut checkpoints =
        CheckpointWriter::new(dir.join(CHECKPOINT_FILE), record.fingerprint.clone(), 1);
    let mut champion = ChampionWriter::new(dir.join(CHAMPION_FILE), experiment).with_pool(pool);
    let clock = Instant::now();
    let mut run_record = RunRecordWriter {
        path: dir.join(RUN_FILE),
        champion_path: dir.join(CHAMPION_FILE),
        seconds_before: record.seconds,
        robot_steps_before: record.robot_steps,
        record,
        experiment,
        clock,
    };
    let result = {
        let mut observers: [&mut dyn Observer; 5] = [
            &mut progress,
            &mut curve,
            &mut champion,
            &mut checkpoints,
            &mut run_record,
        ];
        ga.run(experiment, population, total, pool, &mut observers)
    };
    let state = result.map_err(|e| Failure::Other(anyhow::anyhow!("{e}")))?;
    let seconds = clock.elapsed().as_secs_f64();
    let generations = run_record.record.generations;
    let new_evaluations = state.evaluations - evaluations_before;
    let champion: Option<ares_experiment::ChampionFile> =
        std::fs::read_to_string(dir.join(CHAMPION_FILE))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok());
    let best = champion.as_ref();
    let pictures = crate::plot::write_run_pictures(dir)?;
    write_stdout(&format!(
        "run folder  {}\ngenerations {} (this session {}), {} evaluations in {:.1} s ({:.0} evaluations/s, {:.3e} robot-steps/s, {} threads)\nchampion    fitness {:.6} (generation {}, individual {}), {} on the selection set\npictures    {}\n",
        dir.display(),
        generations,
        generations.saturating_sub(done_before),
        new_evaluations,
        seconds,
        new_evaluations as f64 / seconds.max(1e-9),
        experiment.robot_steps() as f64 / seconds.max(1e-9),
        threads,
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

/// The run folder: `--out` if given (refused if it holds anything), else the first free one of
/// `<output>/<name>`, `<output>/<name>-2`, ...
fn run_folder(out: Option<&Path>, config: &ExperimentConfig) -> Result<PathBuf, Failure> {
    let taken =
        |p: &Path| p.exists() && std::fs::read_dir(p).map_or(true, |mut d| d.next().is_some());
    if let Some(dir) = out {
        if taken(dir) {
            return Err(Failure::bad_input(format!(
                "{}: the folder exists and is not empty; a run never overwrites another: choose another --out, or continue it with --resume {}",
                dir.display(),
                dir.display()
            )));
        }
        return Ok(dir.to_path_buf());
    }
    let base = Path::new(&config.output);
    (1..10_000)
        .map(|i| {
            if i == 1 {
                base.join(&config.name)
            } else {
                base.join(format!("{}-{i}", config.name))
            }
        })
        .find(|p| !taken(p))
        .ok_or_else(|| {
            Failure::bad_input(format!("{}: no free run folder name left", base.display()))
        })
}
