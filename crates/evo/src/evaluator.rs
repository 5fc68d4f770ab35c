//! [`Evaluator`]: the one place where work runs in parallel.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::{EvalContext, EvoError, FitnessFunction};

/// Runs independent units of work and returns their results **in order**.
///
/// Everything that runs in parallel in ares goes through an evaluator: the fitness of a
/// generation, the re-tests of champion candidates, validation trials. Because results come
/// back in the order of the items and no random stream lives inside an evaluator, results
/// never depend on how the work was spread (threads today; processes over MPI next).
///
/// The results must be serialisable so that an evaluator may compute them in another process
/// and send them back; the items are not sent: every process of a distributed run builds the
/// same items from the same inputs (SPMD), so only indices and results cross.
pub trait Evaluator: Sync {
    /// `f(i, &items[i])` for every item, in order.
    fn map<T, R>(&self, items: &[T], f: &(dyn Fn(usize, &T) -> R + Sync)) -> Vec<R>
    where
        T: Sync,
        R: Send + Serialize + DeserializeOwned;

    /// How many units of work can run at once (threads, or ranks times threads).
    fn workers(&self) -> usize;

    /// The fitness of each genome with its context, in order. NaN and infinities are passed
    /// through; the executor decides what they count as.
    fn evaluate<F>(&self, fitness: &F, genomes: &[Vec<f64>], contexts: &[EvalContext]) -> Vec<f64>
    where
        F: FitnessFunction + ?Sized,
        Self: Sized,
    {
        debug_assert_eq!(genomes.len(), contexts.len());
        self.map(contexts, &|i, ctx| fitness.evaluate(&genomes[i], ctx))
    }
}

/// An evaluator on a pool of rayon threads owned by it (so no rayon type leaks into the
/// public APIs above this crate). Work is stolen item by item, which balances evaluations
/// of uneven length (trials that end early at a collision).
#[derive(Debug)]
pub struct ParallelEvaluator {
    pool: rayon::ThreadPool,
}

impl ParallelEvaluator {
    /// An evaluator on `threads` threads (0: one per CPU).
    pub fn new(threads: usize) -> Result<Self, EvoError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("ares-eval-{i}"))
            .build()
            .map_err(|e| EvoError::ThreadPool(e.to_string()))?;
        Ok(Self { pool })
    }
}

impl Evaluator for ParallelEvaluator {
    fn map<T, R>(&self, items: &[T], f: &(dyn Fn(usize, &T) -> R + Sync)) -> Vec<R>
    where
        T: Sync,
        R: Send + Serialize + DeserializeOwned,
    {
        use rayon::prelude::*;
        if self.pool.current_num_threads() == 1 {
            return items.iter().enumerate().map(|(i, t)| f(i, t)).collect();
        }
        self.pool.install(|| {
            items
                .par_iter()
                .with_max_len(1)
                .enumerate()
                .map(|(i, t)| f(i, t))
                .collect()
        })
    }

    fn workers(&self) -> usize {
        self.pool.current_num_threads()
    }
}

/// Runs everything on the calling thread, one item after another.
#[derive(Clone, Copy, Debug, Default)]
pub struct SerialEvaluator;

impl Evaluator for SerialEvaluator {
    fn map<T, R>(&self, items: &[T], f: &(dyn Fn(usize, &T) -> R + Sync)) -> Vec<R>
    where
        T: Sync,
        R: Send + Serialize + DeserializeOwned,
    {
        items.iter().enumerate().map(|(i, t)| f(i, t)).collect()
    }

    fn workers(&self) -> usize {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_back_in_order_for_any_thread_count() {
        let items: Vec<u64> = (0..257).collect();
        let square = |i: usize, x: &u64| (i as u64, x * x);
        let serial = SerialEvaluator.map(&items, &square);
        for threads in [1, 2, 3] {
            let parallel = ParallelEvaluator::new(threads).unwrap();
            assert_eq!(parallel.workers(), threads);
            assert_eq!(parallel.map(&items, &square), serial);
        }
        assert_eq!(serial[256], (256, 65_536));
    }
}
