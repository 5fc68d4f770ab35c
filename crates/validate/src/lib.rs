//! # ares-validate: replays, noise grids and the reality-gap matrix
//!
//! A brain evolved in simulation transfers best when the simulation's noise matches the real
//! robot's (Jakobi, Husbands and Harvey 1995, reference 17 of the chapter). This crate tests
//! champions that way:
//!
//! - [`replay()`] re-runs one trial of a champion's evaluation exactly (the same start pose and
//!   noise draws), or a fresh one, with the full trace;
//! - [`validate`] runs a champion on fresh trials at each level of a noise grid, with common
//!   random numbers across levels (trial i starts from the same pose and draws the same
//!   deviates at every level);
//! - [`reality_gap_matrix`] tests champions evolved at different noise levels at each of
//!   those levels;
//! - [`compare`] tests groups of runs (say one per optimiser) on the very same fresh trials
//!   and compares them with the Mann-Whitney U test ([`mann_whitney`]) and the Vargha-Delaney
//!   A12 effect size ([`a12`]), summarising each by its median and quartiles ([`quantiles`]).
//!
//! Trials run in parallel through an `ares_evo::Evaluator` and are collected in order, so
//! results do not depend on the number of threads.
//!
//! ```no_run
//! use ares_validate::{load_champion, noise_grid::default_grid, validate};
//! use std::path::Path;
//!
//! let loaded = load_champion(Path::new("results/obstacle-avoidance")).unwrap();
//! let grid = default_grid(&loaded.experiment.config().noise);
//! let evaluator = ares_evo::ParallelEvaluator::new(2).unwrap();
//! let v = validate(&loaded, &grid, 100, None, &evaluator, &|| {}).unwrap();
//! for level in &v.levels {
//!     println!("{} {:.3}", level.label, level.summary.mean);
//! }
//! ```

pub mod a12;
pub mod bootstrap;
pub mod champion;
pub mod comparison;
pub mod correction;
pub mod error;
pub mod fisher;
pub mod group_matrix;
pub mod keys;
pub mod level;
pub mod mann_whitney;
pub mod matrix;
pub mod median_ci;
pub mod noise_grid;
pub mod quantiles;
pub mod replay;
pub mod search;
pub mod sign_test;
pub mod stats;
pub mod validation;

pub use champion::{LoadedChampion, load_champion};
pub use comparison::{Comparison, compare};
pub use correction::Correction;
pub use error::ValidateError;
pub use group_matrix::{GroupMatrix, MatrixGroup, group_matrix};
pub use matrix::{RealityGapMatrix, reality_gap_matrix};
pub use replay::{Replay, TrialSet, replay, replay_in, trial_key};
pub use stats::Summary;
pub use validation::{LevelReport, Validation, validate};
