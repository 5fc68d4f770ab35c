//! [`Optimizer`]: the ask/tell seam every search algorithm of ares sits behind.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::{ArchiveView, QdStats};

/// A search algorithm over real-valued genomes with per-gene bounds, **maximising** fitness,
/// in the ask/tell style (argmin's solver, pycma's `ask`/`tell`).
///
/// The algorithm itself holds only its checked parameters, the bounds and the run's master
/// seed; everything that changes during a run lives in an owned [`Optimizer::State`], which is
/// serialisable so that a checkpoint of it resumes the run bit for bit.
///
/// # Determinism contract
///
/// - `ask` is a pure function of `(self, state, generation)`: every random draw comes from an
///   [`ares_rng::RngKey`] stream keyed by the seed, the generation and the individual (never
///   from a generator kept across calls), so the genomes do not depend on threads, processes
///   or whether the run was resumed.
/// - `tell` is a pure function of `(self, state, generation, genomes, fitness)` where `genomes`
///   are exactly what `ask` returned for that state and generation; it may redraw the same
///   streams `ask` drew from (for instance to recover the unbounded samples behind bounded
///   genomes).
/// - `fitness` holds one finite value per genome, higher is better; the executor has already
///   replaced NaN and infinities by `f64::MIN`.
pub trait Optimizer: Sync {
    /// Everything that changes during a run; the checkpoint stores it.
    type State: Clone + std::fmt::Debug + PartialEq + Serialize + DeserializeOwned + Send + Sync;

    /// The kind's name as written in experiment files (`ga`, `cmaes`, ...).
    fn kind(&self) -> &'static str;

    /// `(lo, hi)` of each gene; every genome `ask` returns lies within them.
    fn bounds(&self) -> &[(f64, f64)];

    /// The state before generation 0.
    fn init(&self) -> Self::State;

    /// The genomes to evaluate in generation `generation` (at least one; the count may change
    /// between generations, e.g. when a restart grows the population).
    fn ask(&self, state: &Self::State, generation: u64) -> Vec<Vec<f64>>;

    /// The state after learning the `fitness` of the `genomes` asked for in `generation`.
    fn tell(
        &self,
        state: Self::State,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
    ) -> Self::State;

    /// Why `state` cannot belong to this optimiser (wrong dimension, non-finite numbers, ...),
    /// if it cannot: checked on every checkpoint loaded, so a corrupt one is refused rather
    /// than run.
    fn check_state(&self, state: &Self::State) -> Result<(), String>;

    /// Whether `tell` needs the genomes' behaviour descriptors (quality-diversity optimisers
    /// and novelty search). Default `false`: the executor then evaluates fitness only, exactly
    /// as before descriptors existed, and calls [`Optimizer::tell`].
    fn needs_descriptors(&self) -> bool {
        false
    }

    /// [`Optimizer::tell`] with the genomes' behaviour descriptors too (one per genome, as the
    /// fitness function combined them; a descriptor that is empty, of the wrong dimension or
    /// not finite cannot be placed and is ignored by archives). The executor calls it instead
    /// of `tell` when [`Optimizer::needs_descriptors`]. Default: `tell`, ignoring them.
    fn tell_described(
        &self,
        state: Self::State,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
        _descriptors: &[Vec<f64>],
    ) -> Self::State {
        self.tell(state, generation, genomes, fitness)
    }

    /// The archive of `state`, for the optimisers that keep one. Default: none.
    fn archive(&self, _state: &Self::State) -> Option<ArchiveView> {
        None
    }

    /// The archive's figures after a generation, for the fitness log. Default: none.
    fn qd_stats(&self, _state: &Self::State) -> Option<QdStats> {
        None
    }
}
