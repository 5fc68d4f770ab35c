//! Evaluating a champion on fresh trials at one noise level: the one place validation runs in
//! parallel.

use crate::error::ValidateError;
use crate::keys::validation_key;
use ares_experiment::{ChampionFile, Experiment, NoiseConfig, TrialOutcome};
use rayon::prelude::*;

/// The outcomes of validation trials 0..`trials` of `champion` with the noise `noise`, in
/// order. `done` is called after each trial (for a progress bar).
pub fn evaluate_level(
    champion: &ChampionFile,
    noise: &NoiseConfig,
    trials: u64,
    pool: &rayon::ThreadPool,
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
    Ok(pool.install(|| {
        (0..trials)
            .into_par_iter()
            .map(|i| {
                let mut network = champion.network.clone();
                let outcome =
                    experiment.run_trial(&mut network, &validation_key(champion.seed, i), None);
                done();
                outcome
            })
            .collect()
    }))
}
