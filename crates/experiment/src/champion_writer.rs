//! The observer that keeps `champion.json` up to date during a run.

use crate::champion::{CHAMPION_FORMAT, ChampionFile};
use crate::experiment::Experiment;
use ares_evo::{EvoError, GenerationStats, Observer, Population};
use std::path::PathBuf;

/// Writes the best individual so far, atomically, whenever it changes.
pub struct ChampionWriter<'a> {
    path: PathBuf,
    experiment: &'a Experiment,
    written: Option<(u64, u64)>,
}

impl<'a> ChampionWriter<'a> {
    /// A writer of `path` for a run of `experiment`.
    pub fn new(path: PathBuf, experiment: &'a Experiment) -> Self {
        Self {
            path,
            experiment,
            written: None,
        }
    }

    /// The champion file of the best individual of `state`, if there is one.
    pub fn champion(experiment: &Experiment, state: &Population) -> Option<ChampionFile> {
        let best = state.best.as_ref()?;
        let mut network = experiment.spec().decode(&best.genome).ok()?;
        let (_, trials) = experiment.evaluate_network(&mut network, best.generation);
        Some(ChampionFile {
            format: CHAMPION_FORMAT.into(),
            ares_version: env!("CARGO_PKG_VERSION").into(),
            experiment: experiment.config().clone(),
            seed: experiment.config().seed,
            generation: best.generation,
            individual: best.individual,
            fitness: best.fitness,
            trials,
            genome: best.genome.clone(),
            network,
        })
    }
}

impl Observer for ChampionWriter<'_> {
    fn observe(&mut self, state: &Population, _stats: &GenerationStats) -> Result<(), EvoError> {
        let Some(best) = state.best.as_ref() else {
            return Ok(());
        };
        let id = (best.generation, best.individual);
        if self.written == Some(id) {
            return Ok(());
        }
        if let Some(champion) = Self::champion(self.experiment, state) {
            let text = serde_json::to_string_pretty(&champion)
                .map_err(|e| EvoError::Io(format!("encoding the champion: {e}")))?;
            ares_sim::export::write_atomic(&self.path, text.as_bytes())
                .map_err(|e| EvoError::Io(format!("{}: {e}", self.path.display())))?;
            self.written = Some(id);
        }
        Ok(())
    }
}
