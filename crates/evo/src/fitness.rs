//! [`FitnessFunction`]: what the genetic algorithm maximises, and [`EvalContext`]: where an
//! evaluation sits in the run.

use ares_rng::RngKey;
use serde::{Deserialize, Serialize};

use crate::descriptor::{DescriptorSpace, mean_descriptor};

/// Where an evaluation sits in a run, so a fitness function can derive its own random streams
/// (one per trial) from it and stay reproducible whatever the threads do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct EvalContext {
    /// The run's master seed.
    pub seed: u64,
    /// The generation being evaluated.
    pub generation: u64,
    /// The individual's index in its generation.
    pub individual: u64,
    /// Which trials the evaluation is for.
    pub purpose: EvalPurpose,
}

/// Which trials an evaluation runs: the generation's own, or the fixed selection set on which
/// champion candidates are re-tested.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EvalPurpose {
    /// The generation's evaluation (its trials change from generation to generation).
    #[default]
    Evaluation,
    /// A re-test on the fixed selection trials (the same for every candidate of the run).
    Selection,
    /// The champion's measurement when a session ends, on trials that chose nothing (see
    /// [`Executor::measure_champion`](crate::Executor::measure_champion)).
    Measurement,
}

impl EvalContext {
    /// The context of individual `individual` of generation `generation`'s evaluation.
    pub fn evaluation(seed: u64, generation: u64, individual: u64) -> Self {
        Self {
            seed,
            generation,
            individual,
            purpose: EvalPurpose::Evaluation,
        }
    }

    /// The [`RngKey`] of trial `trial` of this evaluation: take streams from it with
    /// [`RngKey::stream`].
    pub fn rng_key(&self, trial: u64) -> RngKey {
        RngKey {
            seed: self.seed,
            generation: self.generation,
            individual: self.individual,
            trial,
            robot: 0,
        }
    }
}

/// A function to maximise over real-valued genomes.
///
/// It is called from several threads at once (hence `Sync`), so any randomness it needs must
/// come from streams derived from the [`EvalContext`], never from shared state. A NaN or
/// infinite result is not an error: the individual is scored as the worst, `f64::MIN`, and
/// counted in [`Population::non_finite`](crate::Progress::non_finite).
///
/// Closures `Fn(&[f64], &EvalContext) -> f64 + Sync` are fitness functions.
pub trait FitnessFunction: Sync {
    /// The fitness of `genome` (higher is better).
    fn evaluate(&self, genome: &[f64], ctx: &EvalContext) -> f64;

    /// Into how many independent parts (a robot task's trials) the evaluation `ctx` splits, so
    /// that an evaluator can spread the parts of one evaluation over its workers. Default 1:
    /// not split. With more, [`FitnessFunction::evaluate_part`] and
    /// [`FitnessFunction::combine_parts`] must give exactly what `evaluate` gives.
    fn parts(&self, _ctx: &EvalContext) -> u64 {
        1
    }

    /// The value of part `part` (below [`FitnessFunction::parts`]) of the evaluation. Default:
    /// the whole evaluation.
    fn evaluate_part(&self, genome: &[f64], ctx: &EvalContext, _part: u64) -> f64 {
        self.evaluate(genome, ctx)
    }

    /// The fitness from the values of all parts, in order. Default: the first value.
    fn combine_parts(&self, _ctx: &EvalContext, values: &[f64]) -> f64 {
        values.first().copied().unwrap_or(f64::NAN)
    }

    /// The names and bounds of the behaviour descriptor the function reports beside fitness.
    /// Default: none (the function reports no descriptor; quality-diversity optimisers refuse
    /// it).
    fn descriptor_space(&self) -> DescriptorSpace {
        DescriptorSpace::default()
    }

    /// Fitness and descriptor of part `part`, from the one simulation. Default: the part's
    /// [`FitnessFunction::evaluate_part`] and no descriptor. The fitness must be exactly what
    /// `evaluate_part` gives, so that a run that asks for descriptors scores as one that does
    /// not.
    fn evaluate_part_described(
        &self,
        genome: &[f64],
        ctx: &EvalContext,
        part: u64,
    ) -> (f64, Vec<f64>) {
        (self.evaluate_part(genome, ctx, part), Vec::new())
    }

    /// The evaluation's descriptor from its parts' descriptors, in order. Default: the
    /// component-wise mean ([`mean_descriptor`]).
    fn combine_descriptors(&self, _ctx: &EvalContext, parts: &[Vec<f64>]) -> Vec<f64> {
        mean_descriptor(parts)
    }

    /// The work this process has spent in the function so far, in the function's own units
    /// (robot-steps for a robot task), counting every call: what a [`Budget`]'s `cost` is
    /// measured in. A monotone counter, so that the executor can take differences. Default 0:
    /// the function reports no cost, and a cost budget never runs out.
    ///
    /// [`Budget`]: crate::Budget
    fn cost(&self) -> u64 {
        0
    }
}

impl<F> FitnessFunction for F
where
    F: Fn(&[f64], &EvalContext) -> f64 + Sync,
{
    fn evaluate(&self, genome: &[f64], ctx: &EvalContext) -> f64 {
        self(genome, ctx)
    }
}
