//! A hand-written baseline to beat: a linear Braitenberg obstacle avoider whose five gains are
//! tuned on trials of their own, written as a champion file that `ares replay` and
//! `ares validate` accept.
//!
//! ```sh
//! cargo run --release -p ares-experiment --example tune_braitenberg -- \
//!     experiments/obstacle-avoidance.toml results/baselines/braitenberg
//! ```
//!
//! The controller drives each wheel with a bias `b` plus the four IR readings (sensors 1 and 2
//! ahead-left and ahead-right, 3 and 4 left and right), mirror-symmetric:
//!
//! ```text
//! left  = clamp(b + pf ir1 + qf ir2 + ps ir3 + qs ir4)
//! right = clamp(b + qf ir1 + pf ir2 + qs ir3 + ps ir4)
//! ```
//!
//! Tuning, on `TUNING_TRIALS` trials of the experiment drawn with seed `TUNING_SEED` (never
//! the seed of a report: `ares compare` and `ares validate` draw theirs with `--trials-seed K`
//! and another generation number): CMA-ES with IPOP restarts (ares's own, its defaults) over
//! the five gains, `b` in [-2, 2] and the others in [-10, 10], for `EVALUATIONS` evaluations,
//! each of the same tuning trials; the best evaluation is the baseline.

use ares_evo::{
    AnyOptimizer, Budget, Champion, CmaesParams, EvalContext, Evaluator, Executor, OptimizerConfig,
    ParallelEvaluator, SerialEvaluator,
};
use ares_experiment::{ChampionFile, Experiment, ExperimentConfig};
use ares_sim::scenario::parse_toml;
use serde::Serialize;
use std::path::{Path, PathBuf};

const TUNING_SEED: u64 = 7_001;
const TUNING_TRIALS: u64 = 100;
const EVALUATIONS: u64 = 2_000;
/// The range of each gain, in the order of [`Gains`].
const BOUNDS: [(f64, f64); 5] = [
    (-2.0, 2.0),
    (-10.0, 10.0),
    (-10.0, 10.0),
    (-10.0, 10.0),
    (-10.0, 10.0),
];

/// `[b, pf, ps, qf, qs]`.
type Gains = [f64; 5];

fn genome(experiment: &Experiment, g: &Gains) -> Vec<f64> {
    let [b, pf, ps, qf, qs] = *g;
    let mut genome = vec![0.0; experiment.spec().genome_len()];
    for segment in experiment.spec().layout() {
        let r = segment.range();
        if segment.name.ends_with("weights") {
            genome[r].copy_from_slice(&[pf, qf, ps, qs, qf, pf, qs, ps]);
        } else {
            genome[r].copy_from_slice(&[b, b]);
        }
    }
    genome
}

fn score(experiment: &Experiment, evaluator: &impl Evaluator, g: &Gains, trials: u64) -> f64 {
    let genome = genome(experiment, g);
    let network = experiment.spec().decode(&genome).expect("a linear network");
    let keys: Vec<_> = (0..trials).map(|t| experiment.trial_key(0, t)).collect();
    experiment.combine(&experiment.run_trials(&network, &keys, evaluator, &|| {}))
}

#[derive(Serialize)]
struct Tuning {
    procedure: &'static str,
    tuning_seed: u64,
    tuning_trials: u64,
    bounds: [(f64, f64); 5],
    gains: Gains,
    gains_order: &'static str,
    fitness: f64,
    evaluations: u64,
}

/// The experiment of `file` made the baseline's: a linear network with clamped outputs, the
/// tuning seed, its own name.
fn baseline_experiment(file: &str) -> Result<Experiment, Box<dyn std::error::Error>> {
    let src = std::fs::read_to_string(file)?;
    let mut config: ExperimentConfig = parse_toml(&src, Path::new(file))?;
    config.name = format!("{}-braitenberg", config.name);
    config.description = "A hand-written linear Braitenberg obstacle avoider (the baseline), \
         tuned by crates/experiment/examples/tune_braitenberg.rs"
        .into();
    config.seed = TUNING_SEED;
    config.brain.hidden = Vec::new();
    config.brain.output_activation = ares_brain::Activation::Clamp;
    // The gains' range (BOUNDS), wider than the evolved networks' weights.
    config.brain.weight_bound = 10.0;
    let experiment =
        Experiment::from_config(config).map_err(|p| format!("{}: {}", p.key, p.message))?;
    assert_eq!(
        experiment.spec().inputs,
        4,
        "the baseline expects 4 IR sensors"
    );
    Ok(experiment)
}

/// The best gains CMA-ES finds in `EVALUATIONS` evaluations on all the tuning trials, with
/// their fitness and the evaluations made.
fn cmaes_search(
    experiment: &Experiment,
    evaluator: &ParallelEvaluator,
) -> Result<(Gains, f64, u64), Box<dyn std::error::Error>> {
    let config = OptimizerConfig::Cmaes(CmaesParams {
        generations: u64::MAX,
        evaluations: EVALUATIONS,
        ..CmaesParams::default()
    });
    let optimizer = AnyOptimizer::new(&config, BOUNDS.to_vec(), TUNING_SEED)?;
    let fitness = |g: &[f64], _: &EvalContext| {
        let gains: Gains = g.try_into().expect("five gains");
        score(experiment, evaluator, &gains, TUNING_TRIALS)
    };
    // The trials run in parallel inside each evaluation; the generation runs serially.
    let run = Executor::new(&optimizer, &fitness, &SerialEvaluator, TUNING_SEED);
    let budget: Budget = config.budget();
    let done = run.run(run.initial_state(), budget, &mut [])?;
    let best = done.progress.best.ok_or("no evaluation")?;
    let gains: Gains = best.genome[..].try_into()?;
    Ok((gains, best.fitness, done.progress.evaluations))
}

/// Writes the champion file of the gains `g` (of tuning fitness `fitness`) to `dir`.
fn write_champion(
    experiment: &Experiment,
    evaluator: &impl Evaluator,
    g: &Gains,
    fitness: f64,
    dir: &Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let genome = genome(experiment, g);
    let mut network = experiment.spec().decode(&genome)?;
    let (generation_fitness, _) = experiment.evaluate_network(&mut network, 0);
    let champion = Champion {
        genome,
        fitness: generation_fitness,
        generation: 0,
        individual: 0,
        selection_fitness: Some(fitness),
        measured_fitness: None,
    };
    let mut file = ChampionFile::of(experiment, &champion).ok_or("no champion")?;
    file.selection_trials = TUNING_TRIALS;
    file.measured_fitness = experiment.measured_fitness(&file.network, evaluator);
    file.measured_trials = experiment.config().task.measure_trials;
    std::fs::write(
        dir.join("champion.json"),
        serde_json::to_string_pretty(&file)? + "\n",
    )?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [file, out] = &args[..] else {
        eprintln!("usage: tune_braitenberg EXPERIMENT.toml OUT_DIR");
        std::process::exit(2);
    };
    let experiment = baseline_experiment(file)?;
    let evaluator = ParallelEvaluator::new(0)?;
    let (g, fitness, evaluations) = cmaes_search(&experiment, &evaluator)?;
    eprintln!("tuned {g:?} {fitness:.4} after {evaluations} evaluations");

    let dir = PathBuf::from(out);
    std::fs::create_dir_all(&dir)?;
    write_champion(&experiment, &evaluator, &g, fitness, &dir)?;
    let tuning = Tuning {
        procedure: "CMA-ES with IPOP restarts (ares's defaults) within bounds, the best of \
                    `evaluations` evaluations, each the mean fitness on the same tuning_trials \
                    trials: the experiment's generation-0 trials of seed tuning_seed",
        tuning_seed: TUNING_SEED,
        tuning_trials: TUNING_TRIALS,
        bounds: BOUNDS,
        gains: g,
        gains_order: "b, pf, ps, qf, qs",
        fitness,
        evaluations,
    };
    std::fs::write(
        dir.join("tuning.json"),
        serde_json::to_string_pretty(&tuning)? + "\n",
    )?;
    println!("{}", dir.join("champion.json").display());
    Ok(())
}
