//! Whether a champion's record is what its experiment gives it: a champion file must fit its
//! embedded experiment, and a checkpoint's champion must re-evaluate to its recorded fitness.
//! A record edited by hand, or written for another robot, is refused rather than trusted.

use crate::champion::ChampionFile;
use crate::experiment::Experiment;
use ares_evo::{Champion, SerialEvaluator};

/// Every trial's fitness and success lie in [0, 1] (see [`crate::TrialOutcome`]).
fn in_unit(v: f64) -> bool {
    (0.0..=1.0).contains(&v)
}

impl ChampionFile {
    /// Why this champion does not fit `experiment` (its embedded one, checked), if it does not:
    /// another seed; a network of another architecture than the experiment's brain (inputs
    /// other than the robot's sensors, ...); a genome that is not the network's parameters;
    /// trials other than the evaluation's count, or out of range; a fitness other than its
    /// trials combined; a non-finite or out-of-range selection or measured fitness.
    pub fn check(&self, experiment: &Experiment) -> Result<(), String> {
        let config = experiment.config();
        if self.seed != config.seed {
            return Err(format!(
                "seed {} disagrees with the embedded experiment's seed {}",
                self.seed, config.seed
            ));
        }
        let (spec, wanted) = (self.network.spec(), experiment.spec());
        if spec.inputs != wanted.inputs {
            return Err(format!(
                "the network has {} inputs, but the robot's sensors give {} ({})",
                spec.inputs,
                wanted.inputs,
                ares_rng::shown::cut_list(&experiment.world_config().robot.input_names())
            ));
        }
        if spec != wanted {
            return Err(
                "the network's architecture (kind, hidden layers, activation or bounds) is not \
                 the embedded experiment's brain"
                    .into(),
            );
        }
        if let Some(i) = (0..self.genome.len())
            .find(|&i| self.genome[i].to_bits() != self.network.genome()[i].to_bits())
        {
            return Err(format!(
                "the genome disagrees with the network: gene {i} is {} in the genome, {} in the \
                 network",
                self.genome[i],
                self.network.genome()[i]
            ));
        }
        let trials = config.task.trials;
        if self.trials.len() as u64 != trials {
            return Err(format!(
                "{} trials recorded, but its evaluation had {trials} (task.trials)",
                self.trials.len()
            ));
        }
        if let Some(i) = self.trials.iter().position(|t| {
            !(in_unit(t.fitness) && in_unit(t.success) && t.steps <= config.simulation.steps)
        }) {
            return Err(format!(
                "trial {i} is out of range: fitness and success must lie in [0, 1] and steps \
                 at most simulation.steps = {}",
                config.simulation.steps
            ));
        }
        let combined = experiment.combine(&self.trials);
        if combined.to_bits() != self.fitness.to_bits() {
            return Err(format!(
                "fitness {} disagrees with its trials, which combine to {combined}",
                self.fitness
            ));
        }
        for (name, value) in [
            ("selection_fitness", self.selection_fitness),
            ("measured_fitness", self.measured_fitness),
        ] {
            if let Some(v) = value
                && !in_unit(v)
            {
                return Err(format!(
                    "{name} {v} is out of range: fitness lies in [0, 1]"
                ));
            }
        }
        // selection_trials is not checked against task.selection_trials: a champion chosen
        // outside evolution (the tuned Braitenberg baseline) has a selection set of its own.
        Ok(())
    }
}

impl Experiment {
    /// Why `champion` (a checkpoint's best evaluation or champion) is not what this experiment
    /// gives it, if it is not: its genome does not decode, or re-evaluating it on its
    /// generation's trials (and on the selection trials, if it was chosen there) does not give
    /// its recorded fitness to the bit. Runs on the calling thread, so every rank of a
    /// distributed run can check alone.
    pub fn recheck(&self, champion: &Champion) -> Result<(), String> {
        let mut network = self
            .spec()
            .decode(&champion.genome)
            .map_err(|e| format!("its genome does not decode: {e}"))?;
        let (fitness, _) = self.evaluate_network(&mut network, champion.generation);
        if fitness.to_bits() != champion.fitness.to_bits() {
            return Err(format!(
                "recorded fitness {} of generation {}, individual {}, but re-evaluated {fitness}",
                champion.fitness, champion.generation, champion.individual
            ));
        }
        if let Some(recorded) = champion.selection_fitness {
            let selection = self.selection_fitness(&network, &SerialEvaluator);
            if selection.to_bits() != recorded.to_bits() {
                return Err(format!(
                    "recorded selection fitness {recorded}, but re-evaluated {selection}"
                ));
            }
        }
        Ok(())
    }
}
