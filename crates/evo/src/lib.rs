//! # ares-evo: optimisers, an executor and parallel, reproducible evaluation
//!
//! Search algorithms over real-valued genomes with per-gene bounds, maximising a
//! [`FitnessFunction`]. The crate knows nothing about robots: the experiment crate supplies a
//! fitness function that builds worlds and scores trajectories.
//!
//! The shape follows argmin:
//!
//! - [`Optimizer`]: the ask/tell seam, over an owned, serialisable state. Behind it: the
//!   [`GeneticAlgorithm`] (`ga`), [`CmaEs`] (IPOP-CMA-ES with full or separable covariance,
//!   `cmaes` and `sep-cmaes`) and [`OpenAiEs`] (Salimans et al. 2017 as
//!   evorobotpy2 runs it, `openai-es`); [`AnyOptimizer`] picks one from an experiment file's
//!   `[optimizer]` table ([`OptimizerConfig`]).
//! - Quality diversity: a [`FitnessFunction`] may report a behaviour descriptor beside fitness
//!   ([`DescriptorSpace`], [`FitnessFunction::evaluate_part_described`]). [`MapElites`]
//!   (`map-elites` on a grid, `cvt-map-elites` on k-means centroids), [`CmaMe`] (`cma-me`) and
//!   [`NoveltySearch`] (`novelty-search`) need it ([`Optimizer::needs_descriptors`]): the
//!   executor then evaluates through [`Evaluator::evaluate_described`] and calls
//!   [`Optimizer::tell_described`]; their archives show through [`Optimizer::archive`]
//!   ([`ArchiveView`]) and each generation's [`GenerationStats::qd`] ([`QdStats`]). Build them
//!   with [`AnyOptimizer::new_described`].
//! - [`Evaluator`]: where the work runs ([`ParallelEvaluator`] on rayon threads,
//!   [`SerialEvaluator`]); results come back in order, so the thread count never changes them.
//! - [`Executor`]: runs optimiser, evaluator, [`Observer`]s, [`Checkpoint`]s and the
//!   [`ChampionPolicy`], and holds the champion in memory ([`Progress::champion`]).
//!
//! Every random draw comes from an [`ares_rng`] stream keyed by (seed, purpose, generation,
//! individual): results never depend on the number of threads, and a run resumed from a
//! [`Checkpoint`] gives the same bits as an uninterrupted one. A fitness that comes out NaN or
//! infinite is scored as the worst, `f64::MIN`, and counted.
//!
//! ```
//! use ares_evo::{Budget, EvalContext, Executor, GaParams, GeneticAlgorithm, ParallelEvaluator};
//!
//! // Maximise -(x - 1)^2 - (y + 2)^2 over [-5, 5]^2: the optimum is (1, -2).
//! let ga = GeneticAlgorithm::new(GaParams { population: 40, ..GaParams::default() }, vec![(-5.0, 5.0); 2], 42)?;
//! let fitness = |g: &[f64], _: &EvalContext| -(g[0] - 1.0).powi(2) - (g[1] + 2.0).powi(2);
//! let evaluator = ParallelEvaluator::new(2)?;
//! let run = Executor::new(&ga, &fitness, &evaluator, 42);
//! let done = run.run(run.initial_state(), Budget { generations: 60, evaluations: 0 , cost: 0}, &mut [])?;
//!
//! let champion = done.progress.champion.expect("a champion");
//! assert!(champion.fitness > -0.01, "{}", champion.fitness);
//! assert!((champion.genome[0] - 1.0).abs() < 0.1 && (champion.genome[1] + 2.0).abs() < 0.1);
//! assert_eq!(done.progress.history.len(), 60);
//! assert_eq!(done.progress.evaluations, 40 * 60);
//! # Ok::<(), ares_evo::EvoError>(())
//! ```
//!
//! MAP-Elites on the same function, with the first two genes as the behaviour:
//!
//! ```
//! use ares_evo::{
//!     AnyOptimizer, Budget, DescribedFitness, DescriptorSpace, EvalContext, Executor,
//!     Optimizer, OptimizerConfig, SerialEvaluator,
//! };
//!
//! let space = DescriptorSpace::new(vec!["x".into(), "y".into()], vec![(-5.0, 5.0); 2]);
//! let fitness = DescribedFitness::new(space.clone(), |g: &[f64], _: &EvalContext| {
//!     (-(g[0] - 1.0).powi(2) - (g[1] + 2.0).powi(2), vec![g[0], g[1]])
//! });
//! let config: OptimizerConfig =
//!     serde_json::from_str(r#"{"kind": "map-elites", "cells": 10, "batch": 50, "initial": 50}"#)
//!         .unwrap();
//! let me = AnyOptimizer::new_described(&config, vec![(-5.0, 5.0); 2], &space, 42)?;
//! let run = Executor::new(&me, &fitness, &SerialEvaluator, 42);
//! let done = run.run(run.initial_state(), Budget { generations: 40, evaluations: 0 , cost: 0}, &mut [])?;
//!
//! let archive = me.archive(&done.optimizer).expect("an archive");
//! assert!(archive.coverage().unwrap() > 0.9, "{:?}", archive.coverage());
//! let qd = done.progress.history.last().unwrap().qd.as_ref().unwrap();
//! assert_eq!(qd.archive_size, archive.len() as u64);
//! # Ok::<(), ares_evo::EvoError>(())
//! ```

mod any;
mod archive;
mod atomic;
pub mod bounds;
mod champion;
mod checkpoint;
mod descriptor;
mod error;
mod evaluator;
mod executor;
mod fitness;
mod fitness_log;
pub mod kdtree;
mod observer;
pub mod observers;
mod optimizer;
pub mod optimizers;
mod stats;

pub use any::{AnyOptimizer, AnyState, MAX_GENERATION_GENES, MAX_OPTIMIZER_BYTES, OptimizerConfig};
pub use archive::{Archive, ArchiveView, Elite, QdStats, Tessellation};
pub use champion::{Champion, ChampionPolicy};
pub use checkpoint::{CHECKPOINT_FORMAT, Checkpoint};
pub use descriptor::{DescribedFitness, DescriptorSpace, mean_descriptor};
pub use error::EvoError;
pub use evaluator::{Evaluator, ParallelEvaluator, SerialEvaluator};
pub use executor::{Budget, Executor, Progress, RunState};
pub use fitness::{EvalContext, EvalPurpose, FitnessFunction};
pub use fitness_log::{read_fitness_log, restore_history};
pub use observer::{GenerationReport, Observer};
pub use observers::FitnessCurveWriter;
pub use optimizer::Optimizer;
pub use optimizers::cma_me::{CmaMe, CmaMeParams, CmaMeState};
pub use optimizers::cmaes::{CmaEs, CmaesParams, CmaesState};
pub use optimizers::ga::{Crossover, GaParams, GaState, GeneticAlgorithm, MutationKind, Selection};
pub use optimizers::map_elites::{
    Cells, CvtMapElitesParams, MapElites, MapElitesParams, MapElitesState, Variation,
    kmeans_centroids,
};
pub use optimizers::novelty::{
    ArchivePolicy, NoveltyParams, NoveltySearch, NoveltyState, novelty_scores,
};
pub use optimizers::openai_es::{OpenAiEs, OpenAiEsParams, OpenAiEsState};
pub use stats::GenerationStats;
