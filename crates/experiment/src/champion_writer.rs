//! The observer that keeps `champion.json` up to date with the executor's champion.
//!
//! The executor picks the champion (see [`Experiment::champion_policy`]) and holds it in
//! memory; this observer only writes it, with its evaluation's trials, whenever it changes,
//! and once at the start of a resumed session so that the file carries the current experiment.

use crate::champion::{CHAMPION_FORMAT, ChampionFile};
use crate::experiment::Experiment;
use ares_evo::{Champion, EvoError, GenerationReport, Observer, Progress};
use std::path::PathBuf;

/// Writes the champion, atomically, whenever it changes.
pub struct ChampionWriter<'a> {
    path: PathBuf,
    experiment: &'a Experiment,
}

impl<'a> ChampionWriter<'a> {
    /// A writer of `path` for a run of `experiment`.
    pub fn new(path: PathBuf, experiment: &'a Experiment) -> Self {
        Self { path, experiment }
    }

    /// The champion file of `champion` in a run of `experiment` (its evaluation's trials are
    /// replayed to record them), or None if its genome does not decode.
    pub fn file(experiment: &Experiment, champion: &Champion) -> Option<ChampionFile> {
        let mut network = experiment.spec().decode(&champion.genome).ok()?;
        let (_, trials) = experiment.evaluate_network(&mut network, champion.generation);
        let selection = champion.selection_fitness.is_some();
        Some(ChampionFile {
            format: CHAMPION_FORMAT.into(),
            ares_version: env!("CARGO_PKG_VERSION").into(),
            experiment: experiment.config().clone(),
            seed: experiment.config().seed,
            generation: champion.generation,
            individual: champion.individual,
            fitness: champion.fitness,
            trials,
            selection_fitness: champion.selection_fitness,
            selection_trials: if selection {
                experiment.config().task.selection_trials
            } else {
                0
            },
            genome: champion.genome.clone(),
            network,
        })
    }

    fn write(&self, champion: &Champion) -> Result<(), EvoError> {
        let file = Self::file(self.experiment, champion).ok_or_else(|| {
            EvoError::Io("the champion's genome does not decode into its network".into())
        })?;
        let text = serde_json::to_string_pretty(&file)
            .map_err(|e| EvoError::Io(format!("encoding the champion: {e}")))?;
        ares_sim::export::write_atomic(&self.path, format!("{text}\n").as_bytes())
            .map_err(|e| EvoError::Io(format!("{}: {e}", self.path.display())))
    }
}

impl Observer for ChampionWriter<'_> {
    fn start(&mut self, progress: &Progress, _until: u64) -> Result<(), EvoError> {
        match &progress.champion {
            Some(champion) => self.write(champion),
            None => Ok(()),
        }
    }

    fn generation(
        &mut self,
        progress: &Progress,
        report: &GenerationReport<'_>,
    ) -> Result<(), EvoError> {
        match &progress.champion {
            Some(champion) if report.champion_changed => self.write(champion),
            _ => Ok(()),
        }
    }
}
