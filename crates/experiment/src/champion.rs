//! The champion file: self-contained, so that replay and validation need nothing else.

use crate::config::ExperimentConfig;
use crate::error::ExperimentError;
use crate::experiment::Experiment;
use crate::task::TaskRegistry;
use crate::tasks::TrialOutcome;
use ares_brain::Network;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The format tag of champion files written by this version.
pub const CHAMPION_FORMAT: &str = "ares-champion-1";

/// The best individual of a run, with everything needed to rebuild its evaluation.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ChampionFile {
    /// Always [`CHAMPION_FORMAT`].
    pub format: String,
    /// The ares version that wrote it.
    pub ares_version: String,
    /// The experiment, every default filled in.
    pub experiment: ExperimentConfig,
    /// The run's master seed.
    pub seed: u64,
    /// The generation in which it was evaluated (its trials are that generation's).
    pub generation: u64,
    /// Its index in that generation.
    pub individual: u64,
    /// Its fitness in that evaluation.
    pub fitness: f64,
    /// Its trials in that evaluation.
    pub trials: Vec<TrialOutcome>,
    /// Its fitness on the fixed selection set, by which it was chosen (None when the
    /// experiment has no selection set and the champion is the best evaluation ever).
    #[serde(default)]
    pub selection_fitness: Option<f64>,
    /// How many trials `selection_fitness` rests on (0 without one).
    #[serde(default)]
    pub selection_trials: u64,
    /// Its fitness re-measured on `measured_trials` fresh trials when the session that found
    /// it ended (trials never used to choose it, so an unbiased record; None until then, or
    /// when `task.measure_trials` is 0).
    #[serde(default)]
    pub measured_fitness: Option<f64>,
    /// How many trials `measured_fitness` rests on.
    #[serde(default)]
    pub measured_trials: u64,
    /// Whether the session skipped the measurement (`ares evolve --skip-measure`); written only
    /// when true, so a measured champion's file is as before.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub measurement_skipped: bool,
    /// The genome (layout: see ares-brain).
    pub genome: Vec<f64>,
    /// The decoded network.
    pub network: Network,
}

impl ChampionFile {
    /// Reads a champion file and checks its experiment, and that the champion fits it
    /// ([`ChampionFile::check`]); returns both.
    pub fn load(path: &Path) -> Result<(Self, Experiment), ExperimentError> {
        let bad = |message: String| ExperimentError::Champion {
            file: path.to_path_buf(),
            message: ares_rng::shown::cut_words(&message),
        };
        let text = ares_rng::input::read_capped_text(path, ares_rng::input::MAX_STATE_BYTES)
            .map_err(|source| ExperimentError::Read {
                file: path.to_path_buf(),
                source,
            })?;
        let mut champion: ChampionFile = serde_json::from_str(&text)
            .map_err(|e| bad(format!("not an ares champion file: {e}")))?;
        // Champion files written while `[task]` was one flat table hold every task's keys.
        TaskRegistry::builtin().drop_foreign_keys(&mut champion.experiment.task);
        if champion.format != CHAMPION_FORMAT {
            return Err(bad(format!(
                "format {:?} is not supported: this ares reads {CHAMPION_FORMAT:?}",
                champion.format
            )));
        }
        if champion.ares_version != env!("CARGO_PKG_VERSION") {
            return Err(bad(format!(
                "written by ares {}, but this is ares {}: replay it with that version",
                champion.ares_version,
                env!("CARGO_PKG_VERSION")
            )));
        }
        let experiment = Experiment::from_config(champion.experiment.clone())
            .map_err(|p| bad(format!("the embedded experiment does not check: {p}")))?;
        if champion.genome.len() != experiment.spec().genome_len() {
            return Err(bad(format!(
                "the genome has {} genes but the embedded brain needs {}",
                champion.genome.len(),
                experiment.spec().genome_len()
            )));
        }
        champion.check(&experiment).map_err(bad)?;
        Ok((champion, experiment))
    }
}
