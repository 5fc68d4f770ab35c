//! [`Observer`]: what watches a run (progress bars, curve writers, champion writers are
//! observers, not engine code).

use crate::{EvoError, GenerationStats, Progress};

/// What a generation brought, beside the run's [`Progress`].
#[derive(Clone, Copy, Debug)]
pub struct GenerationReport<'a> {
    /// The generation's statistics (also the last entry of `progress.history`).
    pub stats: &'a GenerationStats,
    /// Whether the champion changed in this generation.
    pub champion_changed: bool,
    /// The kind of optimiser (`ga`, `cmaes`, ...).
    pub kind: &'static str,
}

/// Watches a run of the [`Executor`](crate::Executor); an error from any method stops the run
/// and is returned by it. Observers see the executor's view of the run, never the optimiser's
/// own state, so one observer serves every optimiser.
pub trait Observer {
    /// Called once before the first generation of this session, with the run so far and the
    /// generation count it runs until. Default: nothing.
    fn start(&mut self, _progress: &Progress, _until_generation: u64) -> Result<(), EvoError> {
        Ok(())
    }

    /// Called after each generation has been evaluated, the champion updated and the
    /// optimiser told (a checkpoint taken now resumes exactly).
    fn generation(
        &mut self,
        progress: &Progress,
        report: &GenerationReport<'_>,
    ) -> Result<(), EvoError>;

    /// Called when the executor starts measuring the champion at the session's end
    /// ([`Executor::measure_champion`](crate::Executor::measure_champion)), which on a short run
    /// can take longer than its generations. Default: nothing.
    fn measuring(&mut self, _progress: &Progress) -> Result<(), EvoError> {
        Ok(())
    }

    /// Called once when the run ends without error. Default: nothing.
    fn finish(&mut self, _progress: &Progress) -> Result<(), EvoError> {
        Ok(())
    }
}
