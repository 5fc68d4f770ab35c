//! [`GeneticAlgorithm`]: a generational GA over real-valued genomes with per-gene bounds.

mod crossover;
mod mutation;
mod params;
mod selection;

use ares_rng::{Purpose, RngKey};
use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::bounds::check_bounds;
use crate::executor::ranking;
use crate::{EvoError, Optimizer};
use crossover::crossover;
use mutation::mutate;
pub(crate) use mutation::uniform_gene;
pub use params::{Crossover, GaParams, MutationKind, Selection};
use selection::Selector;

/// The GA's state between generations: the genomes of the next generation to evaluate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaState {
    /// One genome per individual.
    pub genomes: Vec<Vec<f64>>,
}

/// A generational genetic algorithm: elitism, then children of two selected parents, crossed
/// and mutated.
///
/// # Determinism
///
/// Every random draw comes from an [`ares_rng`] stream that is a pure function of the master
/// seed, a purpose, the generation and the individual:
///
/// - gene `j` of initial genome `i` is the `j`-th uniform of `(seed, Initialisation,
///   generation 0, individual i)`;
/// - child `i` of generation `g + 1` draws everything from `(seed, Breeding, generation g + 1,
///   individual i)`, in this fixed order: first parent, second parent (see the selection's
///   docs), one uniform for "crossover or copy", the crossover's draws (if crossing), then the
///   mutation's draws gene by gene.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneticAlgorithm {
    /// The (checked) parameters.
    pub params: GaParams,
    /// `(lo, hi)` of each gene; the genome length is `bounds.len()`.
    pub bounds: Vec<(f64, f64)>,
    /// The run's master seed.
    pub seed: u64,
}

impl GeneticAlgorithm {
    /// A genetic algorithm with checked `params` and `bounds`: at least one gene, and each
    /// bound finite with `lo <= hi` and a finite width `hi - lo`.
    pub fn new(params: GaParams, bounds: Vec<(f64, f64)>, seed: u64) -> Result<Self, EvoError> {
        params.check()?;
        check_bounds(&bounds)?;
        Ok(Self {
            params,
            bounds,
            seed,
        })
    }

    /// The genome length.
    pub fn genome_len(&self) -> usize {
        self.bounds.len()
    }

    /// The genomes of the generation after `genomes` with fitness `fitness` (one per genome,
    /// finite): first the `elites` best genomes unchanged (best first, ties by lower index),
    /// then children `elites..population`, child `i` drawing from the stream `(seed, Breeding,
    /// generation + 1, individual i)`: two parents selected, crossed with
    /// `crossover_probability` (else a copy of the first), then mutated.
    pub fn breed(&self, generation: u64, genomes: &[Vec<f64>], fitness: &[f64]) -> Vec<Vec<f64>> {
        let p = &self.params;
        let mut next: Vec<Vec<f64>> = Vec::with_capacity(p.population);
        let elites = p.elites.min(p.population).min(genomes.len());
        next.extend(
            ranking(fitness)[..elites]
                .iter()
                .map(|&i| genomes[i].clone()),
        );
        let selector = Selector::new(p, fitness);
        let mutation_probability = p.mutation_probability_for(self.genome_len());
        for child in next.len()..p.population {
            let mut rng = self.key(generation + 1, child).stream(Purpose::Breeding);
            let a = selector.select(fitness, &mut rng);
            let b = selector.select(fitness, &mut rng);
            let mut genome = if rng.random::<f64>() < p.crossover_probability {
                crossover(p.crossover, &genomes[a], &genomes[b], &mut rng)
            } else {
                genomes[a].clone()
            };
            mutate(
                p.mutation,
                &mut genome,
                &self.bounds,
                mutation_probability,
                p.creep_width,
                &mut rng,
            );
            next.push(genome);
        }
        next
    }

    fn key(&self, generation: u64, individual: usize) -> RngKey {
        RngKey::individual(self.seed, generation, individual as u64)
    }
}

impl Optimizer for GeneticAlgorithm {
    type State = GaState;

    fn kind(&self) -> &'static str {
        "ga"
    }

    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    /// Generation 0: each genome uniform within the bounds, genome `i` drawn from the stream
    /// `(seed, Initialisation, generation 0, individual i)`.
    fn init(&self) -> GaState {
        let genomes = (0..self.params.population)
            .map(|i| {
                let mut rng = self.key(0, i).stream(Purpose::Initialisation);
                self.bounds
                    .iter()
                    .map(|&b| uniform_gene(b, &mut rng))
                    .collect()
            })
            .collect();
        GaState { genomes }
    }

    fn ask(&self, state: &GaState, _generation: u64) -> Vec<Vec<f64>> {
        state.genomes.clone()
    }

    fn tell(
        &self,
        _state: GaState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
    ) -> GaState {
        GaState {
            genomes: self.breed(generation, genomes, fitness),
        }
    }

    fn check_state(&self, state: &GaState) -> Result<(), String> {
        if state.genomes.len() != self.params.population {
            return Err(format!(
                "{} genomes, optimizer.population is {}",
                state.genomes.len(),
                self.params.population
            ));
        }
        crate::bounds::check_genomes(&state.genomes, &self.bounds)
    }
}

#[cfg(test)]
mod tests;
