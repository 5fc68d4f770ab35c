//! One run of an ares optimiser on a classic test function, for the peer comparison in
//! `bench/optimizers/` (pycma, DEAP):
//!
//! ```text
//! cargo run --release -p ares-evo --example benchmark -- \
//!     --optimizer openai-es --function sphere --dimension 10 --evaluations 100000 --seed 1
//! ```
//!
//! prints one JSON object on one line: `optimizer`, `function`, `dimension`, `seed`,
//! `evaluations` (spent, at most the budget), `generations` (asked for, the last one possibly
//! cut at the budget), `best` (the lowest f seen) and `seconds`. Fitness is `-f`. `--dimension`
//! defaults to 10, `--evaluations` to 100000, `--seed` to 1.
//!
//! Functions and domains: `sphere` and `ellipsoid` (condition 1e6) on \[-5, 5\], `rosenbrock` on
//! \[-5, 10\], `rastrigin` (A = 10) on \[-5.12, 5.12\]. Each optimiser starts uniform in the
//! domain, with an initial step of a quarter of the domain's width where it has one
//! ([`Problem::initial_step`]): CMA-ES restarts (IPOP) until the budget is spent; the GA's
//! creep width is its own default. `--params '{"tournament_size": 3}'` overrides the
//! optimiser's parameters as an experiment file's `[optimizer]` table would. OpenAI-ES has none: its sigma is fixed, and the example runs
//! it with its defaults (sigma 0.02, learning rate 0.01, weight decay 0.005, 20 mirrored pairs,
//! evorobotpy2's values for network weights) and only the start changed to `uniform`, so the
//! numbers say what the shipped setup does away from networks.
//!
//! Bad flags or values: one line on stderr naming the flag and what is allowed, exit code 2.

use std::process::ExitCode;
use std::time::Instant;

use ares_evo::optimizers::openai_es::Init;
use ares_evo::{
    CmaEs, CmaesParams, EvoError, GaParams, GeneticAlgorithm, OpenAiEs, OpenAiEsParams, Optimizer,
};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

/// The optimisers this example knows, one line each: the name `--optimizer` takes and how to
/// build and run it on a problem.
const OPTIMIZERS: &[(&str, Runner)] = &[
    ("ga", |p, budget, set| {
        let params = with(GaParams::default(), set)?;
        run(
            &GeneticAlgorithm::new(params, p.bounds(), p.seed)?,
            p,
            budget,
        )
    }),
    ("cmaes", |p, budget, set| {
        let params = with(cmaes_params(p), set)?;
        run(&CmaEs::new(params, p.bounds(), p.seed)?, p, budget)
    }),
    ("sep-cmaes", |p, budget, set| {
        let params = with(cmaes_params(p), set)?;
        run(&CmaEs::separable(params, p.bounds(), p.seed)?, p, budget)
    }),
    ("openai-es", |p, budget, set| {
        let params = with(openai_es_params(), set)?;
        run(&OpenAiEs::new(params, p.bounds(), p.seed)?, p, budget)
    }),
];

/// Builds and runs one optimiser on a problem within a budget, its parameters the example's
/// defaults overridden by `--params`.
type Runner = fn(&Problem, u64, &Map<String, Value>) -> Result<Outcome, EvoError>;

/// `defaults` with the keys of `set` replaced (as an experiment file's `[optimizer]` table
/// would), checked by the optimiser's constructor.
fn with<T: Serialize + DeserializeOwned>(
    defaults: T,
    set: &Map<String, Value>,
) -> Result<T, EvoError> {
    let mut value = serde_json::to_value(defaults).map_err(|e| EvoError::Io(e.to_string()))?;
    if let Value::Object(map) = &mut value {
        map.extend(set.clone());
    }
    serde_json::from_value(value).map_err(|e| EvoError::Io(format!("--params: {e}")))
}

/// CMA-ES as the comparison runs it: IPOP restarts until the budget is spent, the initial
/// step a quarter of the domain (sigma is relative to each gene's width).
fn cmaes_params(p: &Problem) -> CmaesParams {
    let (lo, hi) = p.function.domain();
    CmaesParams {
        sigma: p.initial_step() / (hi - lo),
        max_restarts: 16,
        ..CmaesParams::default()
    }
}

fn openai_es_params() -> OpenAiEsParams {
    OpenAiEsParams {
        init: Init::Uniform,
        ..OpenAiEsParams::default()
    }
}

/// A test function to minimise.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Function {
    Sphere,
    Ellipsoid,
    Rosenbrock,
    Rastrigin,
}

const FUNCTIONS: [(&str, Function); 4] = [
    ("sphere", Function::Sphere),
    ("ellipsoid", Function::Ellipsoid),
    ("rosenbrock", Function::Rosenbrock),
    ("rastrigin", Function::Rastrigin),
];

impl Function {
    fn name(self) -> &'static str {
        FUNCTIONS.iter().find(|(_, f)| *f == self).unwrap().0
    }

    /// `(lo, hi)` of every coordinate.
    fn domain(self) -> (f64, f64) {
        match self {
            Self::Sphere | Self::Ellipsoid => (-5.0, 5.0),
            Self::Rosenbrock => (-5.0, 10.0),
            Self::Rastrigin => (-5.12, 5.12),
        }
    }

    /// f(x); 0 at the optimum (the origin, or all ones for Rosenbrock).
    fn value(self, x: &[f64]) -> f64 {
        let n = x.len();
        match self {
            Self::Sphere => x.iter().map(|x| x * x).sum(),
            Self::Ellipsoid => x
                .iter()
                .enumerate()
                .map(|(i, x)| 1e6_f64.powf(i as f64 / (n - 1) as f64) * x * x)
                .sum(),
            Self::Rosenbrock => x
                .windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
                .sum(),
            Self::Rastrigin => {
                10.0 * n as f64
                    + x.iter()
                        .map(|x| x * x - 10.0 * (std::f64::consts::TAU * x).cos())
                        .sum::<f64>()
            }
        }
    }
}

/// What every optimiser is built from.
struct Problem {
    function: Function,
    dimension: usize,
    seed: u64,
}

impl Problem {
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![self.function.domain(); self.dimension]
    }

    /// A quarter of the domain's width: the initial step size of optimisers that have one.
    fn initial_step(&self) -> f64 {
        let (lo, hi) = self.function.domain();
        (hi - lo) / 4.0
    }
}

/// What a run found.
struct Outcome {
    evaluations: u64,
    generations: u64,
    best: f64,
}

/// Asks, evaluates (serially) and tells until `budget` evaluations are spent; a generation
/// that would overrun the budget is evaluated only up to it, and not told.
fn run<O: Optimizer>(optimizer: &O, problem: &Problem, budget: u64) -> Result<Outcome, EvoError> {
    let mut state = optimizer.init();
    let mut outcome = Outcome {
        evaluations: 0,
        generations: 0,
        best: f64::INFINITY,
    };
    while outcome.evaluations < budget {
        let generation = outcome.generations;
        let mut genomes = optimizer.ask(&state, generation);
        let room = usize::try_from(budget - outcome.evaluations).unwrap_or(usize::MAX);
        let cut = genomes.len() > room;
        genomes.truncate(room);
        let f: Vec<f64> = genomes.iter().map(|g| problem.function.value(g)).collect();
        outcome.evaluations += genomes.len() as u64;
        outcome.generations += 1;
        outcome.best = f.iter().copied().fold(outcome.best, f64::min);
        if cut {
            break;
        }
        let fitness: Vec<f64> = f
            .iter()
            .map(|&v| if v.is_finite() { -v } else { f64::MIN })
            .collect();
        state = optimizer.tell(state, generation, &genomes, &fitness);
    }
    Ok(outcome)
}

/// The line the example prints.
#[derive(Serialize)]
struct Report<'a> {
    optimizer: &'a str,
    function: &'a str,
    dimension: usize,
    seed: u64,
    budget: u64,
    evaluations: u64,
    generations: u64,
    best: f64,
    seconds: f64,
}

const USAGE: &str = "usage: benchmark --optimizer NAME --function NAME [--dimension D] \
                     [--evaluations N] [--seed S] [--params JSON]";

/// The parsed command line.
struct Args {
    optimizer: (&'static str, Runner),
    function: Function,
    dimension: usize,
    evaluations: u64,
    seed: u64,
    params: Map<String, Value>,
}

fn names<T>(table: &[(&str, T)]) -> String {
    table.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}

fn parse(mut argv: impl Iterator<Item = String>) -> Result<Option<Args>, String> {
    let (mut optimizer, mut function) = (None, None);
    let (mut dimension, mut evaluations, mut seed) = (10, 100_000, 1);
    let mut params = Map::new();
    while let Some(flag) = argv.next() {
        if flag == "--help" || flag == "-h" {
            return Ok(None);
        }
        let value = match flag.as_str() {
            "--optimizer" | "--function" | "--dimension" | "--evaluations" | "--seed"
            | "--params" => argv
                .next()
                .ok_or_else(|| format!("{flag}: missing value"))?,
            _ => {
                return Err(format!(
                    "unknown argument '{flag}'; allowed: --optimizer, --function, --dimension, \
                     --evaluations, --seed, --params, --help"
                ));
            }
        };
        match flag.as_str() {
            "--optimizer" => {
                let found = OPTIMIZERS.iter().find(|(n, _)| *n == value);
                optimizer = Some(*found.ok_or_else(|| {
                    format!(
                        "--optimizer: unknown '{value}'; allowed: {}",
                        names(OPTIMIZERS)
                    )
                })?);
            }
            "--function" => {
                let found = FUNCTIONS.iter().find(|(n, _)| *n == value);
                function = Some(found.map(|&(_, f)| f).ok_or_else(|| {
                    format!(
                        "--function: unknown '{value}'; allowed: {}",
                        names(&FUNCTIONS)
                    )
                })?);
            }
            "--dimension" => {
                dimension = value.parse().ok().filter(|&d| d >= 2).ok_or_else(|| {
                    format!("--dimension: '{value}' is not an integer of at least 2")
                })?;
            }
            "--evaluations" => {
                evaluations = value.parse().ok().filter(|&n| n >= 1).ok_or_else(|| {
                    format!("--evaluations: '{value}' is not an integer of at least 1")
                })?;
            }
            "--params" => match serde_json::from_str(&value) {
                Ok(Value::Object(map)) => params = map,
                _ => {
                    return Err(format!(
                        "--params: '{value}' is not a JSON object of the optimizer's keys"
                    ));
                }
            },
            _ => {
                seed = value.parse().map_err(|_| {
                    format!("--seed: '{value}' is not an integer from 0 to {}", u64::MAX)
                })?;
            }
        }
    }
    Ok(Some(Args {
        optimizer: optimizer
            .ok_or_else(|| format!("--optimizer: missing; allowed: {}", names(OPTIMIZERS)))?,
        function: function
            .ok_or_else(|| format!("--function: missing; allowed: {}", names(&FUNCTIONS)))?,
        dimension,
        evaluations,
        seed,
        params,
    }))
}

fn main() -> ExitCode {
    let args = match parse(std::env::args().skip(1)) {
        Ok(Some(args)) => args,
        Ok(None) => {
            println!("{USAGE}\noptimizers: {}", names(OPTIMIZERS));
            println!("functions: {}", names(&FUNCTIONS));
            return ExitCode::SUCCESS;
        }
        Err(message) => {
            eprintln!("benchmark: {message}");
            return ExitCode::from(2);
        }
    };
    let problem = Problem {
        function: args.function,
        dimension: args.dimension,
        seed: args.seed,
    };
    let (name, runner) = args.optimizer;
    let start = Instant::now();
    let outcome = match runner(&problem, args.evaluations, &args.params) {
        Ok(outcome) => outcome,
        Err(e) => {
            eprintln!("benchmark: {name}: {e}");
            return ExitCode::FAILURE;
        }
    };
    let report = Report {
        optimizer: name,
        function: args.function.name(),
        dimension: args.dimension,
        seed: args.seed,
        budget: args.evaluations,
        evaluations: outcome.evaluations,
        generations: outcome.generations,
        best: outcome.best,
        seconds: start.elapsed().as_secs_f64(),
    };
    println!(
        "{}",
        serde_json::to_string(&report).expect("finite numbers")
    );
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn functions_at_known_points() {
        for (_, f) in FUNCTIONS {
            let optimum = if f == Function::Rosenbrock { 1.0 } else { 0.0 };
            assert_eq!(f.value(&[optimum; 5]), 0.0, "{f:?}");
        }
        assert_eq!(Function::Sphere.value(&[1.0, -2.0]), 5.0);
        assert_eq!(Function::Ellipsoid.value(&[1.0, 0.0, 1.0]), 1.0 + 1e6);
        assert_eq!(Function::Rosenbrock.value(&[0.0, 0.0]), 1.0);
        assert!((Function::Rastrigin.value(&[0.5, 0.0]) - 20.25).abs() < 1e-12);
    }

    #[test]
    fn run_stops_at_the_budget_and_cuts_the_last_generation() {
        let problem = Problem {
            function: Function::Sphere,
            dimension: 3,
            seed: 4,
        };
        let outcome = (OPTIMIZERS[3].1)(&problem, 101, &Map::new()).unwrap();
        assert_eq!((outcome.evaluations, outcome.generations), (101, 3));
        assert!(outcome.best.is_finite() && outcome.best < 3.0 * 25.0);
    }

    #[test]
    fn bad_arguments_name_the_flag() {
        let parsed = |line: &str| parse(line.split_whitespace().map(String::from));
        let args = parsed("--optimizer openai-es --function rosenbrock --seed 3")
            .unwrap()
            .unwrap();
        assert_eq!(
            (args.dimension, args.evaluations, args.seed),
            (10, 100_000, 3)
        );
        for (line, says) in [
            (
                "--optimizer nope --function sphere",
                "--optimizer: unknown 'nope'; allowed: ga, cmaes, sep-cmaes, openai-es",
            ),
            (
                "--optimizer openai-es --function cube",
                "--function: unknown 'cube'",
            ),
            (
                "--optimizer openai-es --function sphere --dimension 1",
                "--dimension: '1'",
            ),
            (
                "--optimizer openai-es --function sphere --evaluations 0",
                "--evaluations: '0'",
            ),
            (
                "--optimizer openai-es --function sphere --seed -1",
                "--seed: '-1'",
            ),
            ("--function sphere", "--optimizer: missing"),
            ("--optimizer openai-es --seed", "--seed: missing value"),
            ("--verbose", "unknown argument '--verbose'"),
        ] {
            let e = parsed(line)
                .err()
                .unwrap_or_else(|| panic!("{line} accepted"));
            assert!(e.starts_with(says), "{line}: {e}");
        }
    }
}
