//! [`Champion`] and [`ChampionPolicy`]: which individual a run hands out as its result.

use serde::{Deserialize, Serialize};

/// An individual worth keeping: the best evaluation so far, or the run's champion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Champion {
    /// Its genome.
    pub genome: Vec<f64>,
    /// Its fitness in the evaluation it was found in (always finite).
    pub fitness: f64,
    /// The generation it was evaluated in.
    pub generation: u64,
    /// Its index in that generation.
    pub individual: u64,
    /// Its fitness on the selection trials, by which it was chosen (None under
    /// [`ChampionPolicy::BestEvaluation`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub selection_fitness: Option<f64>,
    /// Its fitness measured when the session ended, on trials that chose nothing
    /// ([`EvalPurpose::Measurement`](crate::EvalPurpose::Measurement)); None until then, or
    /// when the executor does not measure. Not part of a checkpoint's decisions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured_fitness: Option<f64>,
}

impl Champion {
    /// The score the policy compares champions by: the selection fitness if it has one.
    pub fn score(&self) -> f64 {
        self.selection_fitness.unwrap_or(self.fitness)
    }
}

/// How the executor picks the run's champion.
///
/// A fitness measured on a few random trials is noisy, so the best evaluation ever is often a
/// lucky one. Re-testing candidates on a fixed set of selection trials (the fitness function
/// sees [`EvalPurpose::Selection`](crate::EvalPurpose::Selection)) ranks them on equal terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ChampionPolicy {
    /// The best single evaluation of the run.
    BestEvaluation,
    /// After each generation, its `candidates` best individuals (by their evaluation) are
    /// re-tested on the selection trials; the champion is the best re-tested so far (ties
    /// keep the earlier one).
    Retest {
        /// How many of each generation's best are re-tested (at least 1).
        candidates: usize,
    },
}
