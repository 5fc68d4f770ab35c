//! Evaluating a champion on fresh trials at one noise level (in parallel, through
//! [`Experiment::run_trials`]).

use crate::error::ValidateError;
use crate::keys::validation_key;
use ares_evo::Evaluator;
use ares_experiment::{ChampionFile, Experiment, NoiseConfig, TrialOutcome};

/// The outcomes of validation trials 0..`trials` of `champion` with the noise `noise`, in
/// order, their keys derived from `trials_seed`. `done` is called after each trial (for a
/// progress bar).
pub fn evaluate_level(
    champion: &ChampionFile,
    noise: &NoiseConfig,
    trials: u64,
    trials_seed: u64,
    evaluator: &impl Evaluator,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<TrialOutcome>, ValidateError> {
    let mut config = champion.experiment.clone();
    config.noise = *noise;
    let experiment = Experiment::from_config(config).map_err(|p| {
        ValidateError::BadRequest(format!(
            "the experiment does not check at this noise level: key `{}`: {}",
            p.key, p.message
        ))
    })?;
    let keys: Vec<_> = (0..trials)
        .map(|i| validation_key(trials_seed, i))
        .collect();
    Ok(experiment.run_trials(&champion.network, &keys, evaluator, done))
}
