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
//! the seed of a validation: `ares validate --trials-seed K` with any other K, or the
//! champion's own validation trials, which use another generation number): a grid over
//! b in {0.4, 0.6, 0.8, 1.0} and each gain in {-2, -1, -0.5, 0, 0.5, 1, 2} on the first 20
//! trials, then a coordinate search from the grid's best on all of them, each gain moved by
//! +-step while that helps, the step halved from 0.5 down to 1/32.

use ares_evo::{Champion, Evaluator, ParallelEvaluator};
use ares_experiment::{ChampionFile, Experiment, ExperimentConfig};
use ares_sim::scenario::parse_toml;
use serde::Serialize;
use std::path::{Path, PathBuf};

const TUNING_SEED: u64 = 7_001;
const TUNING_TRIALS: u64 = 100;
const GRID_TRIALS: u64 = 20;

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
    grid_trials: u64,
    grid_best: Gains,
    grid_best_fitness: f64,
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
    let experiment =
        Experiment::from_config(config).map_err(|p| format!("{}: {}", p.key, p.message))?;
    assert_eq!(
        experiment.spec().inputs,
        4,
        "the baseline expects 4 IR sensors"
    );
    Ok(experiment)
}

/// The best gains of the grid on the first `GRID_TRIALS` trials, with their fitness;
/// `evaluations` counts the gains scored.
fn grid_search(
    experiment: &Experiment,
    evaluator: &impl Evaluator,
    evaluations: &mut u64,
) -> (Gains, f64) {
    let gains = [-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0];
    let mut best = ([0.0; 5], f64::MIN);
    for b in [0.4, 0.6, 0.8, 1.0] {
        for pf in gains {
            for ps in gains {
                for qf in gains {
                    for qs in gains {
                        let g = [b, pf, ps, qf, qs];
                        let f = score(experiment, evaluator, &g, GRID_TRIALS);
                        *evaluations += 1;
                        if f > best.1 {
                            best = (g, f);
                        }
                    }
                }
            }
        }
    }
    best
}

/// The coordinate search from `start` on all `TUNING_TRIALS` trials: each gain moved by
/// +-step while that helps, the step halved from 0.5 down to 1/32.
fn coordinate_search(
    experiment: &Experiment,
    evaluator: &impl Evaluator,
    start: Gains,
    evaluations: &mut u64,
) -> (Gains, f64) {
    let mut current = (start, score(experiment, evaluator, &start, TUNING_TRIALS));
    let mut step = 0.5;
    while step >= 1.0 / 32.0 {
        let mut improved = true;
        while improved {
            improved = false;
            for k in 0..5 {
                for sign in [1.0, -1.0] {
                    let mut g = current.0;
                    g[k] = (g[k] + sign * step).clamp(-5.0, 5.0);
                    let f = score(experiment, evaluator, &g, TUNING_TRIALS);
                    *evaluations += 1;
                    if f > current.1 {
                        current = (g, f);
                        improved = true;
                    }
                }
            }
        }
        step /= 2.0;
    }
    current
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
    let mut evaluations = 0u64;

    let grid_best = grid_search(&experiment, &evaluator, &mut evaluations);
    let (g, fitness) = coordinate_search(&experiment, &evaluator, grid_best.0, &mut evaluations);
    eprintln!(
        "grid best {:?} {:.4}; tuned {g:?} {fitness:.4}",
        grid_best.0, grid_best.1
    );

    let dir = PathBuf::from(out);
    std::fs::create_dir_all(&dir)?;
    write_champion(&experiment, &evaluator, &g, fitness, &dir)?;
    let tuning = Tuning {
        procedure: "grid (b in {0.4,0.6,0.8,1.0}, gains in {-2,-1,-0.5,0,0.5,1,2}) on the first \
                    grid_trials tuning trials, then coordinate search (steps 0.5 to 1/32) on all \
                    tuning_trials; tuning trials are the experiment's generation-0 trials of seed \
                    tuning_seed",
        tuning_seed: TUNING_SEED,
        tuning_trials: TUNING_TRIALS,
        grid_trials: GRID_TRIALS,
        grid_best: grid_best.0,
        grid_best_fitness: grid_best.1,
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
