//! The observer that picks the run's champion and keeps `champion.json` up to date.
//!
//! A fitness is measured on a few trials whose start poses change every generation, so the best
//! evaluation ever is often a lucky one. With a selection set (`task.selection_trials` > 0) each
//! generation's best individual is re-tested on the same fixed trials, and the champion is the
//! one that did best there; without, it is the best evaluation ever.

use crate::champion::{CHAMPION_FORMAT, ChampionFile};
use crate::experiment::Experiment;
use ares_evo::{EvoError, GenerationStats, Observer, Population};
use std::path::PathBuf;

/// Writes the champion, atomically, whenever it changes.
pub struct ChampionWriter<'a> {
    path: PathBuf,
    experiment: &'a Experiment,
    /// (generation, individual, selection fitness) of the champion written last.
    written: Option<(u64, u64, f64)>,
    /// A champion read back from an earlier session whose embedded experiment is out of date
    /// (a resumed run with more generations): rewritten at the next generation.
    stale: Option<ChampionFile>,
    /// Threads for the selection trials, if any.
    pool: Option<&'a rayon::ThreadPool>,
}

impl<'a> ChampionWriter<'a> {
    /// A writer of `path` for a run of `experiment`. A champion already at `path` (a resumed
    /// run) is kept until a better one turns up.
    pub fn new(path: PathBuf, experiment: &'a Experiment) -> Self {
        let earlier = std::fs::read_to_string(&path)
            .ok()
            .and_then(|text| serde_json::from_str::<ChampionFile>(&text).ok());
        let written = earlier.as_ref().map(|c| {
            let score = c.selection_fitness.unwrap_or(c.fitness);
            (c.generation, c.individual, score)
        });
        let stale = earlier.filter(|c| &c.experiment != experiment.config());
        Self {
            path,
            experiment,
            written,
            stale,
            pool: None,
        }
    }

    /// Runs the selection trials on `pool`'s threads (the results are the same as without).
    pub fn with_pool(mut self, pool: &'a rayon::ThreadPool) -> Self {
        self.pool = Some(pool);
        self
    }

    /// The champion file of the best individual ever evaluated in `state`, if there is one.
    pub fn champion(experiment: &Experiment, state: &Population) -> Option<ChampionFile> {
        let best = state.best.as_ref()?;
        Self::file(
            experiment,
            &best.genome,
            best.fitness,
            best.generation,
            best.individual,
            None,
        )
    }

    fn file(
        experiment: &Experiment,
        genome: &[f64],
        fitness: f64,
        generation: u64,
        individual: u64,
        selection_fitness: Option<f64>,
    ) -> Option<ChampionFile> {
        let mut network = experiment.spec().decode(genome).ok()?;
        let (_, trials) = experiment.evaluate_network(&mut network, generation);
        Some(ChampionFile {
            format: CHAMPION_FORMAT.into(),
            ares_version: env!("CARGO_PKG_VERSION").into(),
            experiment: experiment.config().clone(),
            seed: experiment.config().seed,
            generation,
            individual,
            fitness,
            trials,
            selection_fitness,
            genome: genome.to_vec(),
            network,
        })
    }

    /// This generation's champion file, if its candidate beats the champion so far (on the
    /// selection set, or as the best evaluation ever without one).
    fn candidate(&self, state: &Population) -> Option<ChampionFile> {
        let selection = self.experiment.config().task.selection_trials > 0;
        if !selection {
            let best = state.best.as_ref()?;
            if self
                .written
                .is_some_and(|(g, i, _)| (g, i) == (best.generation, best.individual))
            {
                return None;
            }
            return Self::champion(self.experiment, state);
        }
        let &i = state.ranking().first()?;
        let fitness = state.fitness[i];
        if fitness == f64::MIN {
            return None;
        }
        let genome = &state.genomes[i];
        let network = self.experiment.spec().decode(genome).ok()?;
        let score = self.experiment.selection_fitness(&network, self.pool);
        if self.written.is_some_and(|(_, _, best)| score <= best) {
            return None;
        }
        Self::file(
            self.experiment,
            genome,
            fitness,
            state.generation,
            i as u64,
            Some(score),
        )
    }
}

impl Observer for ChampionWriter<'_> {
    fn observe(&mut self, state: &Population, _stats: &GenerationStats) -> Result<(), EvoError> {
        let Some(mut champion) = self.candidate(state).or_else(|| self.stale.take()) else {
            return Ok(());
        };
        self.stale = None;
        champion.experiment = self.experiment.config().clone();
        let text = serde_json::to_string_pretty(&champion)
            .map_err(|e| EvoError::Io(format!("encoding the champion: {e}")))?;
        ares_sim::export::write_atomic(&self.path, text.as_bytes())
            .map_err(|e| EvoError::Io(format!("{}: {e}", self.path.display())))?;
        let score = champion.selection_fitness.unwrap_or(champion.fitness);
        self.written = Some((champion.generation, champion.individual, score));
        Ok(())
    }
}
