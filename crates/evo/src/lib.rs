//! # ares-evo: the genetic algorithm of ares
//!
//! A generational genetic algorithm over real-valued genomes with per-gene bounds, maximising a
//! [`FitnessFunction`]. It knows nothing about robots: the experiment crate supplies a fitness
//! function that builds worlds and scores trajectories.
//!
//! The shape follows argmin: a small trait at the extension point ([`FitnessFunction`]), an
//! owned state passed through the iterations ([`Population`]), observers for everything that
//! watches a run ([`Observer`]: [`ProgressBar`], [`FitnessCurveWriter`], [`CheckpointWriter`]),
//! and parallel evaluation confined to one place (rayon, inside [`GeneticAlgorithm::run`]) with
//! no random stream inside it.
//!
//! - Parameters come from an experiment file's `[ga]` table as [`GaParams`] and are validated
//!   once by [`GaParams::check`].
//! - Every random draw comes from an [`ares_rng`] stream keyed by (seed, purpose, generation,
//!   individual): results never depend on the number of threads, and a run resumed from a
//!   [`Checkpoint`] gives the same bits as an uninterrupted one (see [`GeneticAlgorithm`] and
//!   [`GeneticAlgorithm::run`]).
//! - Other search algorithms sit behind the ask/tell [`Optimizer`] trait, in [`optimizers`]:
//!   [`OpenAiEs`] (Salimans et al. 2017, as evorobotpy2 runs it).
//! - A fitness that comes out NaN or infinite is scored as the worst, `f64::MIN`, and counted;
//!   nothing non-finite is ever stored or written.
//!
//! ```
//! use ares_evo::{EvalContext, GaParams, GeneticAlgorithm};
//!
//! // Maximise -(x - 1)^2 - (y + 2)^2 over [-5, 5]^2: the optimum is (1, -2).
//! let params = GaParams { population: 40, generations: 60, ..GaParams::default() };
//! let ga = GeneticAlgorithm::new(params, vec![(-5.0, 5.0); 2], 42)?;
//! let fitness = |g: &[f64], _: &EvalContext| -(g[0] - 1.0).powi(2) - (g[1] + 2.0).powi(2);
//! let pool = ares_evo::thread_pool(2)?;
//! let done = ga.run(&fitness, ga.initial_population(), ga.params.generations, &pool, &mut [])?;
//!
//! let champion = done.best.expect("a champion");
//! assert!(champion.fitness > -0.01, "{}", champion.fitness);
//! assert!((champion.genome[0] - 1.0).abs() < 0.1 && (champion.genome[1] + 2.0).abs() < 0.1);
//! assert_eq!(done.history.len(), 60);
//! assert_eq!(done.evaluations, 40 * 60);
//! # Ok::<(), ares_evo::EvoError>(())
//! ```

mod atomic;
mod checkpoint;
mod error;
mod fitness;
mod genetic_algorithm;
mod observer;
pub mod observers;
mod operators;
mod optimizer;
pub mod optimizers;
mod params;
mod population;
mod stats;
mod thread_pool;

pub use checkpoint::{CHECKPOINT_FORMAT, Checkpoint};
pub use error::EvoError;
pub use fitness::{EvalContext, FitnessFunction};
pub use genetic_algorithm::GeneticAlgorithm;
pub use observer::Observer;
pub use observers::{CheckpointWriter, FitnessCurveWriter, ProgressBar};
pub use optimizer::Optimizer;
pub use optimizers::openai_es::{OpenAiEs, OpenAiEsParams, OpenAiEsState};
pub use params::{Crossover, GaParams, MutationKind, Selection};
pub use population::{Champion, Population};
pub use rayon::ThreadPool;
pub use stats::GenerationStats;
pub use thread_pool::thread_pool;
