//! [`GeneticAlgorithm`]: initialisation, the generation loop, and breeding.

use std::time::Instant;

use ares_rng::{Purpose, RngKey};
use rand::RngExt;
use rayon::prelude::*;

use crate::operators::{Selector, crossover, mutate, uniform_gene};
use crate::{
    Champion, EvalContext, EvoError, FitnessFunction, GaParams, GenerationStats, Observer,
    Population,
};

/// A generational genetic algorithm over real-valued genomes with per-gene bounds.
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
///   mutation's draws gene by gene;
/// - evaluation uses no stream of its own: the fitness function derives its own from the
///   [`EvalContext`].
///
/// Evaluation is the one parallel step; it collects in order and everything after it is
/// sequential, so a run gives the same bits on any number of threads, and a resumed run the
/// same bits as an uninterrupted one.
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
        if bounds.is_empty() {
            return Err(EvoError::InvalidBounds(
                "genome bounds: a genome needs at least one gene".into(),
            ));
        }
        for (i, &(lo, hi)) in bounds.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi && (hi - lo).is_finite()) {
                return Err(EvoError::InvalidBounds(format!(
                    "bounds of gene {i} = ({lo}, {hi}): must be finite numbers with lo <= hi \
                     and a finite width hi - lo"
                )));
            }
        }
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

    /// Generation 0, unevaluated: each genome uniform within the bounds, genome `i` drawn from
    /// the stream `(seed, Initialisation, generation 0, individual i)`.
    pub fn initial_population(&self) -> Population {
        let genomes = (0..self.params.population)
            .map(|i| {
                let mut rng = self.key(0, i).stream(Purpose::Initialisation);
                self.bounds
                    .iter()
                    .map(|&b| uniform_gene(b, &mut rng))
                    .collect()
            })
            .collect();
        Population::new(0, genomes)
    }

    /// Runs generations until generation `until_generation - 1` is evaluated, and returns the
    /// evaluated state (its `generation` is the last evaluated one).
    ///
    /// Each step: an unevaluated generation is evaluated on `pool` (in parallel, collected in
    /// order), summarised into [`GenerationStats`] (appended to `history`), the champion is
    /// updated, and each observer's [`Observer::observe`] is called; an evaluated generation
    /// is bred into the next one if `generation + 1 < until_generation`, else the run stops.
    /// Observers get [`Observer::start`] before the first step and [`Observer::finish`] after
    /// the last; the first observer error stops the run and is returned.
    ///
    /// # Resume contract
    ///
    /// `state` may be any state a run produced: the initial population, a state returned by
    /// `run`, or one checkpointed during `observe` (evaluated, not yet bred). Passing it back
    /// with a larger `until_generation` continues exactly as the uninterrupted run would have,
    /// because an evaluated state is always bred before anything is evaluated again and
    /// breeding depends only on the state and the seed. A state that is already at or past
    /// `until_generation` is returned unchanged.
    ///
    /// # Errors
    ///
    /// [`EvoError::InvalidPopulation`] if `state` does not fit this algorithm (population
    /// size, genome length, genes outside the bounds, fitness count), and any observer's error.
    pub fn run<F: FitnessFunction>(
        &self,
        fitness: &F,
        state: Population,
        until_generation: u64,
        pool: &rayon::ThreadPool,
        observers: &mut [&mut dyn Observer],
    ) -> Result<Population, EvoError> {
        let mut state = state;
        self.check_population(&state)?;
        for observer in observers.iter_mut() {
            observer.start(self, &state, until_generation)?;
        }
        while state.generation < until_generation {
            if state.is_evaluated() {
                if state.generation + 1 >= until_generation {
                    break;
                }
                state.genomes = self.breed(&state);
                state.fitness.clear();
                state.generation += 1;
                continue;
            }
            let stats = self.evaluate(fitness, &mut state, pool);
            for observer in observers.iter_mut() {
                observer.observe(&state, &stats)?;
            }
        }
        for observer in observers.iter_mut() {
            observer.finish(&state)?;
        }
        Ok(state)
    }

    /// Evaluates the held generation, stores its fitness, updates the counters, the champion
    /// and the history, and returns the generation's statistics.
    fn evaluate<F: FitnessFunction>(
        &self,
        fitness: &F,
        state: &mut Population,
        pool: &rayon::ThreadPool,
    ) -> GenerationStats {
        let started = Instant::now();
        let generation = state.generation;
        let seed = self.seed;
        // The one parallel step: no random stream inside, results collected in order.
        let raw: Vec<f64> = pool.install(|| {
            state
                .genomes
                .par_iter()
                .enumerate()
                .map(|(i, genome)| {
                    let ctx = EvalContext {
                        seed,
                        generation,
                        individual: i as u64,
                    };
                    fitness.evaluate(genome, &ctx)
                })
                .collect()
        });
        // Everything below is sequential.
        let mut finite = Vec::with_capacity(raw.len());
        let mut best: Option<(usize, f64)> = None;
        for (i, &f) in raw.iter().enumerate() {
            if f.is_finite() {
                finite.push(f);
                if best.is_none_or(|(_, b)| f > b) {
                    best = Some((i, f));
                }
            }
        }
        let non_finite = (raw.len() - finite.len()) as u64;
        state.fitness = raw
            .iter()
            .map(|&f| if f.is_finite() { f } else { f64::MIN })
            .collect();
        state.evaluations += raw.len() as u64;
        state.non_finite += non_finite;
        if let Some((i, f)) = best
            && state
                .best
                .as_ref()
                .is_none_or(|champion| f > champion.fitness)
        {
            state.best = Some(Champion {
                genome: state.genomes[i].clone(),
                fitness: f,
                generation,
                individual: i as u64,
            });
        }
        let stats = GenerationStats::from_fitness(
            generation,
            &finite,
            non_finite,
            state.evaluations,
            started.elapsed().as_secs_f64(),
        );
        state.history.push(stats.clone());
        stats
    }

    /// The genomes of the generation after the evaluated `state`: first the `elites` best
    /// genomes unchanged (best first, ties by lower index), then children `elites..population`,
    /// child `i` drawing from the stream `(seed, Breeding, state.generation + 1, individual
    /// i)`: two parents selected, crossed with `crossover_probability` (else a copy of the
    /// first), then mutated.
    ///
    /// # Panics
    ///
    /// If `state` is not evaluated ([`GeneticAlgorithm::run`] never breeds one that is not).
    pub fn breed(&self, state: &Population) -> Vec<Vec<f64>> {
        assert!(
            state.is_evaluated() && state.fitness.len() == state.genomes.len(),
            "breed needs an evaluated population"
        );
        let p = &self.params;
        let mut next: Vec<Vec<f64>> = Vec::with_capacity(p.population);
        let elites = p.elites.min(p.population);
        next.extend(
            state.ranking()[..elites.min(state.len())]
                .iter()
                .map(|&i| state.genomes[i].clone()),
        );
        let selector = Selector::new(p, &state.fitness);
        let mutation_probability = p.mutation_probability_for(self.genome_len());
        for child in next.len()..p.population {
            let mut rng = self
                .key(state.generation + 1, child)
                .stream(Purpose::Breeding);
            let a = selector.select(&state.fitness, &mut rng);
            let b = selector.select(&state.fitness, &mut rng);
            let mut genome = if rng.random::<f64>() < p.crossover_probability {
                crossover(p.crossover, &state.genomes[a], &state.genomes[b], &mut rng)
            } else {
                state.genomes[a].clone()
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
        RngKey {
            seed: self.seed,
            generation,
            individual: individual as u64,
            trial: 0,
        }
    }

    /// Whether `state` fits this algorithm.
    fn check_population(&self, state: &Population) -> Result<(), EvoError> {
        state.consistency().map_err(EvoError::InvalidPopulation)?;
        if state.len() != self.params.population {
            return Err(EvoError::InvalidPopulation(format!(
                "{} genomes, ga.population is {}",
                state.len(),
                self.params.population
            )));
        }
        for (i, genome) in state.genomes.iter().enumerate() {
            if genome.len() != self.genome_len() {
                return Err(EvoError::InvalidPopulation(format!(
                    "genome {i} has {} genes, the bounds give {}",
                    genome.len(),
                    self.genome_len()
                )));
            }
            for (j, (&x, &(lo, hi))) in genome.iter().zip(&self.bounds).enumerate() {
                if !(lo <= x && x <= hi) {
                    return Err(EvoError::InvalidPopulation(format!(
                        "gene {j} of genome {i} is {x}, outside its bounds [{lo}, {hi}]"
                    )));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pool() -> rayon::ThreadPool {
        crate::thread_pool(1).unwrap()
    }

    fn ga(params: GaParams) -> GeneticAlgorithm {
        GeneticAlgorithm::new(params, vec![(-1.0, 1.0), (0.0, 10.0), (5.0, 5.0)], 9).unwrap()
    }

    fn evaluated(ga: &GeneticAlgorithm) -> Population {
        let f = |g: &[f64], _: &EvalContext| g[0] + g[1];
        ga.run(&f, ga.initial_population(), 1, &pool(), &mut [])
            .unwrap()
    }

    #[test]
    fn initial_population_is_within_bounds_and_reproducible() {
        let ga = ga(GaParams::default());
        let p = ga.initial_population();
        assert_eq!(p, ga.initial_population());
        assert_eq!((p.generation, p.len(), p.is_evaluated()), (0, 100, false));
        for g in &p.genomes {
            assert!((-1.0..=1.0).contains(&g[0]) && (0.0..=10.0).contains(&g[1]));
            assert_eq!(g[2], 5.0);
        }
        assert_ne!(p.genomes[0], p.genomes[1]);
        let other = GeneticAlgorithm {
            seed: 10,
            ..ga.clone()
        }
        .initial_population();
        assert_ne!(p.genomes, other.genomes);
    }

    #[test]
    fn elites_are_the_best_unchanged_in_order() {
        let ga = ga(GaParams {
            population: 20,
            elites: 3,
            ..GaParams::default()
        });
        let state = evaluated(&ga);
        let next = ga.breed(&state);
        let ranking = state.ranking();
        assert!(state.fitness[ranking[0]] >= state.fitness[ranking[1]]);
        for k in 0..3 {
            assert_eq!(next[k], state.genomes[ranking[k]]);
        }
        assert_eq!(next.len(), 20);
    }

    #[test]
    fn elite_ties_go_to_the_lower_index() {
        let ga = ga(GaParams {
            population: 6,
            elites: 2,
            ..GaParams::default()
        });
        let mut state = ga.initial_population();
        state.fitness = vec![1.0, 3.0, 2.0, 3.0, 0.0, 3.0];
        let next = ga.breed(&state);
        assert_eq!(next[0], state.genomes[1]);
        assert_eq!(next[1], state.genomes[3]);
    }

    #[test]
    fn without_crossover_or_mutation_children_are_copies_of_parents() {
        for crossover in [crate::Crossover::SinglePoint, crate::Crossover::Uniform] {
            let ga = ga(GaParams {
                population: 30,
                crossover,
                crossover_probability: 0.0,
                mutation_probability: Some(0.0),
                ..GaParams::default()
            });
            let state = evaluated(&ga);
            let next = ga.breed(&state);
            assert!(next.iter().all(|child| state.genomes.contains(child)));
            // Selection still favours the fitter: the children's mean fitness is higher.
            let mean = |gs: &[Vec<f64>]| gs.iter().map(|g| g[0] + g[1]).sum::<f64>() / 30.0;
            assert!(mean(&next) > mean(&state.genomes));
        }
    }

    #[test]
    fn breeding_is_a_pure_function_of_the_state() {
        let ga = ga(GaParams::default());
        let state = evaluated(&ga);
        assert_eq!(ga.breed(&state), ga.breed(&state));
        let other = GeneticAlgorithm {
            seed: 1,
            ..ga.clone()
        };
        assert_ne!(ga.breed(&state), other.breed(&state));
    }

    #[test]
    fn bad_bounds_and_mismatched_populations_are_refused() {
        let p = GaParams::default;
        for bounds in [
            vec![],
            vec![(1.0, 0.0)],
            vec![(f64::NAN, 1.0)],
            vec![(-f64::MAX, f64::MAX)],
        ] {
            let e = GeneticAlgorithm::new(p(), bounds, 0).unwrap_err();
            assert!(e.to_string().contains("bounds"), "{e}");
        }
        let e = GeneticAlgorithm::new(
            GaParams {
                population: 0,
                ..p()
            },
            vec![(0.0, 1.0)],
            0,
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("ga.population"), "{e}");

        let ga = ga(p());
        let f = |_: &[f64], _: &EvalContext| 0.0;
        let mut state = ga.initial_population();
        state.genomes.pop();
        let e = ga.run(&f, state, 2, &pool(), &mut []).unwrap_err();
        assert!(
            e.to_string().contains("99 genomes, ga.population is 100"),
            "{e}"
        );
        let mut state = ga.initial_population();
        state.genomes[4][1] = 11.0;
        let e = ga.run(&f, state, 2, &pool(), &mut []).unwrap_err();
        assert!(e.to_string().contains("gene 1 of genome 4 is 11"), "{e}");
    }

    #[test]
    fn run_stops_at_until_generation_evaluated() {
        let ga = ga(GaParams {
            population: 10,
            ..GaParams::default()
        });
        let f = |g: &[f64], _: &EvalContext| g[1];
        let done = ga
            .run(&f, ga.initial_population(), 5, &pool(), &mut [])
            .unwrap();
        assert_eq!(done.generation, 4);
        assert!(done.is_evaluated());
        assert_eq!(done.history.len(), 5);
        assert_eq!(done.evaluations, 50);
        assert_eq!(
            done.history
                .iter()
                .map(|s| s.generation)
                .collect::<Vec<_>>(),
            vec![0, 1, 2, 3, 4]
        );
        // Already there: returned unchanged.
        let again = ga.run(&f, done.clone(), 5, &pool(), &mut []).unwrap();
        assert_eq!(again, done);
        // Elitism: the best never gets worse on a deterministic function.
        assert!(done.history.windows(2).all(|w| w[1].best >= w[0].best));
        assert_eq!(done.best.unwrap().fitness, done.history[4].best);
    }
}
