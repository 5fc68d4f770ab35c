//! An experiment is the fitness function of its optimiser: an evaluation's parts are its
//! trials, so that the evaluator spreads trials, not whole evaluations.

use crate::experiment::Experiment;
use ares_evo::{DescriptorSpace, EvalContext, EvalPurpose, FitnessFunction};
use ares_rng::RngKey;

impl Experiment {
    /// The key of trial `trial` of the evaluation `ctx`: its generation's trials, or the
    /// selection set's.
    fn evaluation_key(&self, ctx: &EvalContext, trial: u64) -> RngKey {
        match ctx.purpose {
            EvalPurpose::Evaluation => self.trial_key(ctx.generation, trial),
            EvalPurpose::Selection => self.trial_key(Self::SELECTION_GENERATION, trial),
            EvalPurpose::Measurement => self.trial_key(Self::MEASURE_GENERATION, trial),
        }
    }
}

impl Experiment {
    /// The names and bounds of the task's behaviour descriptor (`task.descriptor`), empty
    /// without one.
    pub fn descriptor_space(&self) -> DescriptorSpace {
        self.describer
            .as_ref()
            .map_or_else(DescriptorSpace::default, |d| {
                DescriptorSpace::new(d.names(), d.bounds())
            })
    }
}

impl FitnessFunction for Experiment {
    fn evaluate(&self, genome: &[f64], ctx: &EvalContext) -> f64 {
        let values: Vec<f64> = (0..self.parts(ctx))
            .map(|t| self.evaluate_part(genome, ctx, t))
            .collect();
        self.combine_parts(ctx, &values)
    }

    /// The evaluation's trials: `task.trials`, `task.selection_trials` for a re-test, or
    /// `task.measure_trials` for the champion's measurement.
    fn parts(&self, ctx: &EvalContext) -> u64 {
        match ctx.purpose {
            EvalPurpose::Evaluation => self.config.task.trials,
            EvalPurpose::Selection => self.config.task.selection_trials,
            EvalPurpose::Measurement => self.config.task.measure_trials,
        }
        .max(1)
    }

    fn evaluate_part(&self, genome: &[f64], ctx: &EvalContext, part: u64) -> f64 {
        match self.spec.decode(genome) {
            Ok(mut network) => {
                self.run_trial(&mut network, &self.evaluation_key(ctx, part), None)
                    .fitness
            }
            Err(_) => f64::NAN,
        }
    }

    /// Combines the trials' fitness as the task says (mean or min), in order: exactly
    /// [`Experiment::combine`] of the outcomes.
    fn combine_parts(&self, _ctx: &EvalContext, values: &[f64]) -> f64 {
        self.combine_fitness(values)
    }

    /// The task's behaviour descriptor (`task.descriptor`), empty without one.
    fn descriptor_space(&self) -> DescriptorSpace {
        self.descriptor_space()
    }

    /// The trial's fitness and its behaviour descriptor, from one simulation (the evaluation's
    /// descriptor is the mean of its trials').
    fn evaluate_part_described(
        &self,
        genome: &[f64],
        ctx: &EvalContext,
        part: u64,
    ) -> (f64, Vec<f64>) {
        match self.spec.decode(genome) {
            Ok(mut network) => {
                let key = self.evaluation_key(ctx, part);
                let (outcome, descriptor) = self.run_described_trial(&mut network, &key);
                (outcome.fitness, descriptor)
            }
            Err(_) => (f64::NAN, Vec::new()),
        }
    }

    /// The robot-steps this process has simulated for the experiment (every robot of a team
    /// counts): what `[optimizer] robot_steps` budgets.
    fn cost(&self) -> u64 {
        self.robot_steps()
    }
}
