//! The observer that keeps `champion.json` up to date with the executor's champion.
//!
//! The executor picks the champion (see [`Experiment::champion_policy`]) and holds it in
//! memory; this observer only writes it, with its evaluation's trials, whenever it changes,
//! and once at the start of a resumed session so that the file carries the current experiment.
//! When a session ends it writes the champion's measurement on fresh trials
//! (`task.measure_trials`), which the executor made ([`Experiment::measure_champion`]): the
//! figure a champion was chosen by is the best of many noisy measurements, so it is optimistic;
//! the measured one is not.

use crate::champion::{CHAMPION_FORMAT, ChampionFile};
use crate::experiment::Experiment;
use ares_evo::{Champion, EvoError, GenerationReport, Observer, Progress};
use std::path::PathBuf;

/// Writes `champion.json` whenever the executor's champion changes.
pub struct ChampionWriter<'a> {
    path: PathBuf,
    experiment: &'a Experiment,
    skipped: bool,
}

impl<'a> ChampionWriter<'a> {
    /// A writer of `experiment`'s champion to `path`.
    pub fn new(path: PathBuf, experiment: &'a Experiment) -> Self {
        Self {
            path,
            experiment,
            skipped: false,
        }
    }

    /// Records in the file that the end-of-session measurement was skipped (`--skip-measure`),
    /// so that a champion without a measured fitness is not taken for one whose experiment
    /// asked for none.
    pub fn measurement_skipped(mut self, skipped: bool) -> Self {
        self.skipped = skipped;
        self
    }

    fn write(&self, champion: &Champion) -> Result<(), EvoError> {
        let mut file = ChampionFile::of(self.experiment, champion).ok_or_else(|| {
            EvoError::Io("the champion's genome does not decode into its network".into())
        })?;
        if champion.measured_fitness.is_some() {
            file.measured_fitness = champion.measured_fitness;
            file.measured_trials = self.experiment.config().task.measure_trials;
        }
        file.measurement_skipped = self.skipped;
        let text = serde_json::to_string_pretty(&file)
            .map_err(|e| EvoError::Io(format!("encoding the champion: {e}")))?;
        let path = &self.path;
        ares_sim::export::write_atomic(path, format!("{text}\n").as_bytes())
            .map_err(|e| EvoError::Io(format!("{}: {e}", path.display())))
    }
}

impl Observer for ChampionWriter<'_> {
    fn start(&mut self, progress: &Progress, _until: u64) -> Result<(), EvoError> {
        match &progress.champion {
            Some(champion) => self.write(champion),
            None => Ok(()),
        }
    }

    fn finish(&mut self, progress: &Progress) -> Result<(), EvoError> {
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

impl ChampionFile {
    /// The champion file of `champion` in a run of `experiment` (its evaluation's trials are
    /// replayed to record them), or None if its genome does not decode.
    pub fn of(experiment: &Experiment, champion: &Champion) -> Option<ChampionFile> {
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
            measured_fitness: None,
            measured_trials: 0,
            measurement_skipped: false,
            genome: champion.genome.clone(),
            network,
        })
    }
}
