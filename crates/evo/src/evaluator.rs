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

    /// The sum of `local` over every process of the run (a counter each process keeps of its
    /// own work, such as [`FitnessFunction::cost`]): `local` itself for one process.
    /// Collective in a distributed run: every process calls it at the same point. Required, so
    /// that an evaluator wrapping another cannot forget to pass it on.
    fn total(&self, local: u64) -> u64;

    /// The fitness of each genome with its context, in order. NaN and infinities are passed
    /// through; the executor decides what they count as.
    ///
    /// An evaluation that splits into parts ([`FitnessFunction::parts`], a robot task's
    /// trials) is spread part by part, so that even one evaluation (a champion's re-test) keeps
    /// every worker busy and uneven trials balance; the parts are combined in order, so the
    /// result is that of evaluating whole.
    fn evaluate<F>(&self, fitness: &F, genomes: &[Vec<f64>], contexts: &[EvalContext]) -> Vec<f64>
    where
        F: FitnessFunction + ?Sized,
        Self: Sized,
    {
        debug_assert_eq!(genomes.len(), contexts.len());
        let parts: Vec<u64> = contexts.iter().map(|c| fitness.parts(c).max(1)).collect();
        if parts.iter().all(|&p| p == 1) {
            return self.map(contexts, &|i, ctx| fitness.evaluate(&genomes[i], ctx));
        }
        let units: Vec<(usize, u64)> = parts
            .iter()
            .enumerate()
            .flat_map(|(i, &n)| (0..n).map(move |part| (i, part)))
            .collect();
        let values = self.map(&units, &|_, &(i, part)| {
            fitness.evaluate_part(&genomes[i], &contexts[i], part)
        });
        let mut start = 0;
        parts
            .iter()
            .zip(contexts)
            .map(|(&n, ctx)| {
                let end = start + n as usize;
                let f = fitness.combine_parts(ctx, &values[start..end]);
                start = end;
                f
            })
            .collect()
    }

    /// Fitness and behaviour descriptor of each genome with its context, in order: the
    /// evaluation is spread part by part exactly as [`Evaluator::evaluate`] spreads it (always
    /// through [`FitnessFunction::evaluate_part_described`], one unit per part), and the parts
    /// are combined in order by [`FitnessFunction::combine_parts`] (unless there is one part,
    /// whose value is the fitness, as `evaluate` takes it whole) and
    /// [`FitnessFunction::combine_descriptors`]. The fitness is the one `evaluate` gives when
    /// the function keeps its contract (`evaluate_part_described` scores as `evaluate_part`).
    fn evaluate_described<F>(
        &self,
        fitness: &F,
        genomes: &[Vec<f64>],
        contexts: &[EvalContext],
    ) -> (Vec<f64>, Vec<Vec<f64>>)
    where
        F: FitnessFunction + ?Sized,
        Self: Sized,
    {
        debug_assert_eq!(genomes.len(), contexts.len());
        let parts: Vec<u64> = contexts.iter().map(|c| fitness.parts(c).max(1)).collect();
        let units: Vec<(usize, u64)> = parts
            .iter()
            .enumerate()
            .flat_map(|(i, &n)| (0..n).map(move |part| (i, part)))
            .collect();
        let results: Vec<(f64, Vec<f64>)> = self.map(&units, &|_, &(i, part)| {
            fitness.evaluate_part_described(&genomes[i], &contexts[i], part)
        });
        let mut start = 0;
        let mut values = Vec::with_capacity(genomes.len());
        let mut descriptors = Vec::with_capacity(genomes.len());
        for (&n, ctx) in parts.iter().zip(contexts) {
            let end = start + n as usize;
            let chunk = &results[start..end];
            let f: Vec<f64> = chunk.iter().map(|r| r.0).collect();
            let d: Vec<Vec<f64>> = chunk.iter().map(|r| r.1.clone()).collect();
            // One part is the whole evaluation, as `evaluate` takes it.
            values.push(if n == 1 {
                f[0]
            } else {
                fitness.combine_parts(ctx, &f)
            });
            descriptors.push(fitness.combine_descriptors(ctx, &d));
            start = end;
        }
        (values, descriptors)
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

    fn total(&self, local: u64) -> u64 {
        local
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

    fn total(&self, local: u64) -> u64 {
        local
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

    /// A fitness of three parts: part k of genome g is g[0] * (k + 1); combined, their sum.
    struct ThreeParts;

    impl FitnessFunction for ThreeParts {
        fn evaluate(&self, genome: &[f64], ctx: &EvalContext) -> f64 {
            let values: Vec<f64> = (0..3).map(|k| self.evaluate_part(genome, ctx, k)).collect();
            self.combine_parts(ctx, &values)
        }
        fn parts(&self, _: &EvalContext) -> u64 {
            3
        }
        fn evaluate_part(&self, genome: &[f64], _: &EvalContext, part: u64) -> f64 {
            genome[0] * (part + 1) as f64
        }
        fn combine_parts(&self, _: &EvalContext, values: &[f64]) -> f64 {
            values.iter().sum()
        }
    }

    #[test]
    fn evaluations_split_into_parts_combine_to_the_whole() {
        let genomes: Vec<Vec<f64>> = (0..5).map(|i| vec![i as f64 + 0.5]).collect();
        let contexts: Vec<EvalContext> = (0..5).map(|i| EvalContext::evaluation(1, 0, i)).collect();
        let whole: Vec<f64> = genomes
            .iter()
            .zip(&contexts)
            .map(|(g, c)| ThreeParts.evaluate(g, c))
            .collect();
        for evaluator in [
            ParallelEvaluator::new(1).unwrap(),
            ParallelEvaluator::new(3).unwrap(),
        ] {
            assert_eq!(evaluator.evaluate(&ThreeParts, &genomes, &contexts), whole);
        }
        assert_eq!(whole[2], 2.5 * 6.0);
    }
}
