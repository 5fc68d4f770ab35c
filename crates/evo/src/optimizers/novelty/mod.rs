//! [`NoveltySearch`]: novelty search (Lehman and Stanley 2011) through the GA's operators.

mod params;

pub use params::{ArchivePolicy, NoveltyParams};

use ares_rng::{Purpose, RngKey};
use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::kdtree::KdTree;
use crate::{ArchiveView, DescriptorSpace, Elite, EvoError, GeneticAlgorithm, Optimizer, QdStats};

/// The state of a novelty search between generations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoveltyState {
    /// The genomes of the next generation to evaluate.
    pub genomes: Vec<Vec<f64>>,
    /// The archive of novel behaviours, in the order they entered (`cell` is the index), each
    /// with the fitness and genome it was measured with.
    pub archive: Vec<Elite>,
    /// The current novelty threshold (normalised units).
    pub threshold: f64,
    /// Generations in a row that added nothing to the archive (since the last lowering).
    pub stale: u64,
}

/// Novelty search: a generational GA ([`GeneticAlgorithm::breed`], so the same selection,
/// crossover, mutation and elitism as `kind = "ga"`) that selects on novelty instead of
/// fitness; the fitness is still recorded (the executor's statistics and champion are by
/// fitness), and the archive keeps each entry's fitness and genome.
///
/// See [`NoveltyParams`] for novelty and the archive policies. An individual whose descriptor
/// does not fit the space has novelty 0 and is no one's neighbour; one whose fitness came out
/// non-finite is a neighbour but never enters the archive.
///
/// # Determinism
///
/// The genomes are the GA's (initialisation and breeding streams as documented there, with
/// novelty as the fitness). With `archive = "probability"`, individual `i` of generation `g`
/// enters if one uniform of `(seed, Breeding, g, i, trial 1)` is below the probability.
/// Nearest neighbours are exact, ties by lower index, so novelty is a pure function of the
/// behaviours.
#[derive(Clone, Debug, PartialEq)]
pub struct NoveltySearch {
    params: NoveltyParams,
    ga: GeneticAlgorithm,
    space: DescriptorSpace,
}

/// The novelty of each of `population`'s behaviours: the mean distance to its `k` nearest
/// among the other behaviours of `population` and those of `archive` (fewer if there are
/// fewer; 0 if none), nearest first. Behaviours are points of one dimension, compared by
/// Euclidean distance.
pub fn novelty_scores(population: &[Vec<f64>], archive: &[Vec<f64>], k: usize) -> Vec<f64> {
    let dim = population.first().or(archive.first()).map_or(1, Vec::len);
    let points: Vec<Vec<f64>> = population.iter().chain(archive).cloned().collect();
    let tree = KdTree::new(dim, &points);
    population
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let mut near = tree.nearest(b, k + 1);
            match near.iter().position(|&(_, j)| j == i) {
                Some(at) => {
                    near.remove(at);
                }
                None => {
                    near.truncate(k);
                }
            }
            if near.is_empty() {
                0.0
            } else {
                near.iter().map(|&(d2, _)| d2.sqrt()).sum::<f64>() / near.len() as f64
            }
        })
        .collect()
}

impl NoveltySearch {
    /// Novelty search with checked `params`, gene `bounds` and descriptor `space`.
    pub fn new(
        params: NoveltyParams,
        bounds: Vec<(f64, f64)>,
        space: DescriptorSpace,
        seed: u64,
    ) -> Result<Self, EvoError> {
        params.check_described(&space)?;
        let ga = GeneticAlgorithm::new(params.ga(), bounds, seed)?;
        Ok(Self { params, ga, space })
    }

    /// The parameters.
    pub fn params(&self) -> &NoveltyParams {
        &self.params
    }

    /// The descriptor space.
    pub fn space(&self) -> &DescriptorSpace {
        &self.space
    }

    /// The novelty of each genome of a generation with `descriptors` against `state`'s
    /// archive (0 for a descriptor that does not fit).
    pub fn novelty(&self, state: &NoveltyState, descriptors: &[Vec<f64>]) -> Vec<f64> {
        let valid: Vec<usize> = (0..descriptors.len())
            .filter(|&i| self.space.fits(&descriptors[i]))
            .collect();
        let population: Vec<Vec<f64>> = valid
            .iter()
            .map(|&i| self.space.normalise(&descriptors[i]))
            .collect();
        let archive: Vec<Vec<f64>> = state
            .archive
            .iter()
            .map(|e| self.space.normalise(&e.descriptor))
            .collect();
        let scores = novelty_scores(&population, &archive, self.params.k);
        let mut novelty = vec![0.0; descriptors.len()];
        for (&i, s) in valid.iter().zip(scores) {
            novelty[i] = s;
        }
        novelty
    }
}

impl Optimizer for NoveltySearch {
    type State = NoveltyState;

    fn kind(&self) -> &'static str {
        "novelty-search"
    }

    fn bounds(&self) -> &[(f64, f64)] {
        &self.ga.bounds
    }

    fn init(&self) -> NoveltyState {
        NoveltyState {
            genomes: self.ga.init().genomes,
            archive: Vec::new(),
            threshold: self.params.threshold,
            stale: 0,
        }
    }

    fn ask(&self, state: &NoveltyState, _generation: u64) -> Vec<Vec<f64>> {
        state.genomes.clone()
    }

    /// # Panics
    ///
    /// Always: novelty search needs descriptors ([`Optimizer::tell_described`]).
    fn tell(&self, _: NoveltyState, _: u64, _: &[Vec<f64>], _: &[f64]) -> NoveltyState {
        panic!("novelty-search: tell without descriptors; the executor calls tell_described")
    }

    fn needs_descriptors(&self) -> bool {
        true
    }

    fn tell_described(
        &self,
        state: NoveltyState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
        descriptors: &[Vec<f64>],
    ) -> NoveltyState {
        let mut s = state;
        let novelty = self.novelty(&s, descriptors);
        let p = &self.params;
        let mut added = 0usize;
        for (i, genome) in genomes.iter().enumerate() {
            let f = fitness.get(i).copied().unwrap_or(f64::MIN);
            let Some(d) = descriptors.get(i) else {
                continue;
            };
            if f == f64::MIN || !f.is_finite() || !self.space.fits(d) {
                continue;
            }
            let enters = match p.archive {
                ArchivePolicy::Threshold => novelty[i] > s.threshold,
                ArchivePolicy::Probability => {
                    let key = RngKey {
                        seed: self.ga.seed,
                        generation,
                        individual: i as u64,
                        trial: 1,
                        robot: 0,
                    };
                    key.stream(Purpose::Breeding).random::<f64>() < p.archive_probability
                }
            };
            if enters {
                s.archive.push(Elite {
                    cell: s.archive.len(),
                    descriptor: d.clone(),
                    fitness: f,
                    genome: genome.clone(),
                    generation,
                    individual: i as u64,
                });
                added += 1;
            }
        }
        if p.archive == ArchivePolicy::Threshold {
            if added > p.threshold_crowd {
                s.threshold *= p.threshold_raise;
            }
            if added == 0 {
                s.stale += 1;
                if s.stale >= p.threshold_stale {
                    s.threshold = (s.threshold * p.threshold_lower).max(p.threshold_min);
                    s.stale = 0;
                }
            } else {
                s.stale = 0;
            }
            s.threshold = s.threshold.min(f64::MAX);
        }
        s.genomes = self.ga.breed(generation, genomes, &novelty);
        s
    }

    fn check_state(&self, state: &NoveltyState) -> Result<(), String> {
        if state.genomes.len() != self.params.population {
            return Err(format!(
                "{} genomes, optimizer.population is {}",
                state.genomes.len(),
                self.params.population
            ));
        }
        crate::bounds::check_genomes(&state.genomes, &self.ga.bounds)?;
        if !(state.threshold.is_finite() && state.threshold >= self.params.threshold_min) {
            return Err(format!(
                "threshold {} is not a finite number at least threshold_min ({})",
                state.threshold, self.params.threshold_min
            ));
        }
        if state.stale >= self.params.threshold_stale {
            return Err(format!(
                "stale = {}, below threshold_stale ({}) expected",
                state.stale, self.params.threshold_stale
            ));
        }
        for (i, e) in state.archive.iter().enumerate() {
            if e.cell != i {
                return Err(format!("archive entry {i} has index {}", e.cell));
            }
            if !self.space.fits(&e.descriptor) || !e.fitness.is_finite() || e.fitness == f64::MIN {
                return Err(format!(
                    "archive entry {i} has a non-finite or misshapen value"
                ));
            }
            crate::bounds::check_genomes(std::slice::from_ref(&e.genome), &self.ga.bounds)
                .map_err(|m| format!("archive entry {i}: {m}"))?;
        }
        Ok(())
    }

    fn archive(&self, state: &NoveltyState) -> Option<ArchiveView> {
        Some(ArchiveView {
            kind: self.kind().into(),
            space: self.space.clone(),
            cells: 0,
            grid: Vec::new(),
            centroids: Vec::new(),
            elites: state.archive.clone(),
        })
    }

    fn qd_stats(&self, state: &NoveltyState) -> Option<QdStats> {
        Some(QdStats {
            archive_size: state.archive.len() as u64,
            coverage: None,
            qd_score: state
                .archive
                .iter()
                .map(|e| e.fitness - self.params.qd_offset)
                .sum(),
            qd_offset: self.params.qd_offset,
        })
    }
}

#[cfg(test)]
mod tests;
