//! Evaluating a champion on fresh trials at one noise level (in parallel, through
//! [`Experiment::run_trials`]).

use crate::error::ValidateError;
use crate::keys::validation_key;
use ares_evo::Evaluator;
use ares_experiment::{ChampionFile, Experiment, NoiseConfig, TrialOutcome};

/// The outcomes of validation trials 0..`trials` of `champion` (of the checked experiment
/// `experiment`) with the noise `noise`, in order, their keys derived from `trials_seed`.
/// The experiment's derived data (task grid, top speed, start region) is shared, not rebuilt.
/// `done` is called after each trial (for a progress bar).
pub fn evaluate_level(
    experiment: &Experiment,
    champion: &ChampionFile,
    noise: &NoiseConfig,
    trials: u64,
    trials_seed: u64,
    evaluator: &impl Evaluator,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<TrialOutcome>, ValidateError> {
    let experiment = experiment.with_noise(noise).map_err(|p| {
        ValidateError::BadRequest(format!(
            "the experiment does not check at this noise level: {p}"
        ))
    })?;
    let keys: Vec<_> = (0..trials)
        .map(|i| validation_key(trials_seed, i))
        .collect();
    Ok(experiment.run_trials(&champion.network, &keys, evaluator, done))
}
