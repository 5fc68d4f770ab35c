//! `ares validate`: a champion on fresh trials at each level of a noise grid.

use crate::champion::LoadedChampion;
use crate::error::ValidateError;
use crate::level::evaluate_level;
use crate::noise_grid::NoiseLevel;
use crate::stats::Summary;
use ares_evo::Evaluator;
use ares_experiment::NoiseConfig;
use serde::{Deserialize, Serialize};

/// The format tag of validation files.
pub const VALIDATION_FORMAT: &str = "ares-validation-1";

/// One level's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LevelReport {
    /// The level as written.
    pub label: String,
    /// Its scale of the evolved noise, if it is a scaled level.
    pub scale: Option<f64>,
    /// The noise of every source.
    pub noise: NoiseConfig,
    /// Whether this is the noise the champion was evolved with.
    pub matched: bool,
    /// Fitness, collisions and success over the trials.
    pub summary: Summary,
}

/// The validation of one champion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Validation {
    /// Always [`VALIDATION_FORMAT`].
    pub format: String,
    /// The ares version.
    pub ares_version: String,
    /// The champion file validated.
    pub champion: String,
    /// The experiment's name.
    pub experiment: String,
    /// The task.
    pub task: String,
    /// The champion's seed.
    pub seed: u64,
    /// The seed the trials' start poses and noise draws derive from: the champion's own
    /// unless `--trials-seed` gave another (then champions of different runs meet the very
    /// same trials).
    #[serde(default)]
    pub trials_seed: u64,
    /// Trials per level.
    pub trials: u64,
    /// The noise the champion was evolved with.
    pub evolved_noise: NoiseConfig,
    /// One report per level, in grid order.
    pub levels: Vec<LevelReport>,
}

/// Validates `loaded` on `trials` fresh trials at each of `levels`, the trials drawn from
/// `trials_seed` (None: the champion's own seed).
pub fn validate(
    loaded: &LoadedChampion,
    levels: &[NoiseLevel],
    trials: u64,
    trials_seed: Option<u64>,
    evaluator: &impl Evaluator,
    done: &(dyn Fn() + Sync),
) -> Result<Validation, ValidateError> {
    if trials == 0 {
        return Err(ValidateError::BadRequest(
            "--trials 0: give at least 1 trial".into(),
        ));
    }
    let config = loaded.experiment.config();
    // Resolved, the evolved noise names every source (NoiseConfig::of), as every level does.
    let evolved = config.noise;
    let trials_seed = trials_seed.unwrap_or(loaded.champion.seed);
    let reports = levels
        .iter()
        .map(|level| {
            let outcomes = evaluate_level(
                &loaded.experiment,
                &loaded.champion,
                &level.noise,
                trials,
                trials_seed,
                evaluator,
                done,
            )?;
            Ok(LevelReport {
                label: level.label.clone(),
                scale: level.scale,
                noise: level.noise,
                matched: level.noise == evolved,
                summary: Summary::of(&outcomes),
            })
        })
        .collect::<Result<Vec<_>, ValidateError>>()?;
    Ok(Validation {
        format: VALIDATION_FORMAT.into(),
        ares_version: env!("CARGO_PKG_VERSION").into(),
        champion: loaded.path.display().to_string(),
        experiment: config.name.clone(),
        task: config.task.kind.clone(),
        seed: loaded.champion.seed,
        trials_seed,
        trials,
        evolved_noise: evolved,
        levels: reports,
    })
}
