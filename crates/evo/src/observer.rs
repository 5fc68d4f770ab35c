//! [`Observer`]: what watches a run (progress bars, curve writers, checkpoint writers are
//! observers, not engine code).

use crate::{EvoError, GenerationStats, GeneticAlgorithm, Population};

/// Watches a run of [`GeneticAlgorithm::run`]; an error from any method stops the run and is
/// returned by it.
pub trait Observer {
    /// Called once before the first step, with the algorithm, the state the run starts from
    /// and the generation it runs until (exclusive). Default: nothing.
    fn start(
        &mut self,
        _ga: &GeneticAlgorithm,
        _state: &Population,
        _until_generation: u64,
    ) -> Result<(), EvoError> {
        Ok(())
    }

    /// Called after each generation is evaluated, before it is bred: `state` is evaluated and
    /// its `history` ends with `stats`. A checkpoint of `state` taken here resumes exactly.
    fn observe(&mut self, state: &Population, stats: &GenerationStats) -> Result<(), EvoError>;

    /// Called once when the run ends without error, with the final state. Default: nothing.
    fn finish(&mut self, _state: &Population) -> Result<(), EvoError> {
        Ok(())
    }
}
