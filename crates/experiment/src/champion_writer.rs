//! The observer that keeps `champion.json` up to date with the executor's champion.
//!
//! The executor picks the champion (see [`Experiment::champion_policy`]) and holds it in
//! memory; this observer only writes it, with its evaluation's trials, whenever it changes,
//! and once at the start of a resumed session so that the file carries the current experiment.
//! When a session ends it re-measures the champion on fresh trials (`task.measure_trials`):
//! the figure a champion was chosen by is the best of many noisy measurements, so it is
//! optimistic; the re-measured one is not.

use crate::champion::{CHAMPION_FORMAT, ChampionFile};
use crate::experiment::Experiment;
use ares_evo::{Champion, Evaluator, EvoError, GenerationReport, Observer, Progress};
use std::path::PathBuf;

/// Writes the champion, atomically, whenever it changes, and re-measures it when a session
/// ends (on `evaluator`'s workers).
pub struct ChampionWriter<'a, E: Evaluator> {
    /// None: a silent writer.
    path: Option<PathBuf>,
    experiment: &'a Experiment,
    evaluator: &'a E,
}

impl<'a, E: Evaluator> ChampionWriter<'a, E> {
    /// A writer of `path` for a run of `experiment`.
    pub fn new(path: PathBuf, experiment: &'a Experiment, evaluator: &'a E) -> Self {
        Self {
            path: Some(path),
            experiment,
            evaluator,
        }
    }

    /// A writer that writes nothing but takes its part in the re-measurement, as a worker rank
    /// of a distributed run must (every rank makes the same evaluations).
    pub fn silent(experiment: &'a Experiment, evaluator: &'a E) -> Self {
        Self {
            path: None,
            experiment,
            evaluator,
        }
    }

    fn write(&self, champion: &Champion, measure: bool) -> Result<(), EvoError> {
        let Some(path) = &self.path else {
            // The same network as the file's (decoded, its evaluation replayed), measured the
            // same way.
            if measure && let Ok(mut network) = self.experiment.spec().decode(&champion.genome) {
                let _ = self
                    .experiment
                    .evaluate_network(&mut network, champion.generation);
                let _ = self.experiment.measured_fitness(&network, self.evaluator);
            }
            return Ok(());
        };
        let mut file = ChampionFile::of(self.experiment, champion).ok_or_else(|| {
            EvoError::Io("the champion's genome does not decode into its network".into())
        })?;
        if measure {
            file.measured_fitness = self
                .experiment
                .measured_fitness(&file.network, self.evaluator);
            file.measured_trials = self.experiment.config().task.measure_trials;
        }
        let text = serde_json::to_string_pretty(&file)
            .map_err(|e| EvoError::Io(format!("encoding the champion: {e}")))?;
        ares_sim::export::write_atomic(path, format!("{text}\n").as_bytes())
            .map_err(|e| EvoError::Io(format!("{}: {e}", path.display())))
    }
}

impl<E: Evaluator> Observer for ChampionWriter<'_, E> {
    fn start(&mut self, progress: &Progress, _until: u64) -> Result<(), EvoError> {
        match &progress.champion {
            Some(champion) => self.write(champion, false),
            None => Ok(()),
        }
    }

    fn finish(&mut self, progress: &Progress) -> Result<(), EvoError> {
        match &progress.champion {
            Some(champion) => self.write(champion, true),
            None => Ok(()),
        }
    }

    fn generation(
        &mut self,
        progress: &Progress,
        report: &GenerationReport<'_>,
    ) -> Result<(), EvoError> {
        match &progress.champion {
            Some(champion) if report.champion_changed => self.write(champion, false),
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
            genome: champion.genome.clone(),
            network,
        })
    }
}
