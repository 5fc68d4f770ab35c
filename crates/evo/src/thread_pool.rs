//! [`thread_pool`]: the pool that evaluations run on.

use crate::EvoError;

/// A rayon pool of `threads` threads for [`GeneticAlgorithm::run`](crate::GeneticAlgorithm::run)
/// (0: one per CPU). The number of threads never changes results.
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, EvoError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("ares-evo-{i}"))
        .build()
        .map_err(|e| EvoError::ThreadPool(e.to_string()))
}
