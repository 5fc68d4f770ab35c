//! [`Population`]: the owned state passed through the generations (argmin's pattern), and the
//! best-ever [`Champion`].

use serde::{Deserialize, Serialize};

use crate::GenerationStats;

/// The best individual found so far.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Champion {
    /// Its genome.
    pub genome: Vec<f64>,
    /// Its fitness (always finite).
    pub fitness: f64,
    /// The generation it was evaluated in.
    pub generation: u64,
    /// Its index in that generation.
    pub individual: u64,
}

/// The state of a run between generations; serialisable for checkpoints.
///
/// A population is *evaluated* when `fitness` holds one value per genome, and *unevaluated*
/// when `fitness` is empty (freshly initialised or bred). An evaluated population has had its
/// statistics appended to `history` and been shown to the observers; the next step of a run
/// is to breed from it. Nothing non-finite is ever stored, so the state always round-trips
/// through JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Population {
    /// Index of the generation held in `genomes` (0 for the initial population).
    pub generation: u64,
    /// One genome per individual, all of the same length.
    pub genomes: Vec<Vec<f64>>,
    /// The fitness of each genome, in order; empty until the generation is evaluated.
    /// Non-finite fitnesses are stored as the worst finite value, `f64::MIN`.
    pub fitness: Vec<f64>,
    /// The best individual ever evaluated with a finite fitness (ties keep the earlier one).
    pub best: Option<Champion>,
    /// Total fitness evaluations so far.
    pub evaluations: u64,
    /// Total evaluations whose fitness came out NaN or infinite (scored as `f64::MIN`).
    pub non_finite: u64,
    /// Statistics of every evaluated generation, in order.
    pub history: Vec<GenerationStats>,
}

impl Population {
    /// A fresh, unevaluated population of generation `generation` holding `genomes`.
    pub fn new(generation: u64, genomes: Vec<Vec<f64>>) -> Self {
        Self {
            generation,
            genomes,
            fitness: Vec::new(),
            best: None,
            evaluations: 0,
            non_finite: 0,
            history: Vec::new(),
        }
    }

    /// Whether the held generation has been evaluated (`fitness` is non-empty).
    pub fn is_evaluated(&self) -> bool {
        !self.fitness.is_empty()
    }

    /// Number of individuals.
    pub fn len(&self) -> usize {
        self.genomes.len()
    }

    /// Whether there are no individuals.
    pub fn is_empty(&self) -> bool {
        self.genomes.is_empty()
    }

    /// Indices of the individuals from best to worst fitness, ties by lower index. Empty if
    /// the population is not evaluated.
    pub fn ranking(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.fitness.len()).collect();
        order.sort_by(|&a, &b| self.fitness[b].total_cmp(&self.fitness[a]).then(a.cmp(&b)));
        order
    }

    /// Checks the internal consistency of the state (used on loading a checkpoint and at the
    /// start of a run): the reason it is inconsistent, if it is.
    pub fn consistency(&self) -> Result<(), String> {
        let Some(first) = self.genomes.first() else {
            return Err("it holds no genomes".into());
        };
        let len = first.len();
        for (i, g) in self.genomes.iter().enumerate() {
            if g.len() != len {
                return Err(format!(
                    "genome {i} has {} genes, genome 0 has {len}",
                    g.len()
                ));
            }
            if let Some(j) = g.iter().position(|x| !x.is_finite()) {
                return Err(format!("gene {j} of genome {i} is not a finite number"));
            }
        }
        if !self.fitness.is_empty() && self.fitness.len() != self.genomes.len() {
            return Err(format!(
                "{} fitness values for {} genomes (must be none or one per genome)",
                self.fitness.len(),
                self.genomes.len()
            ));
        }
        if let Some(i) = self.fitness.iter().position(|f| !f.is_finite()) {
            return Err(format!("fitness {i} is not a finite number"));
        }
        if let Some(best) = &self.best {
            if best.genome.len() != len {
                return Err(format!(
                    "the champion has {} genes, the genomes {len}",
                    best.genome.len()
                ));
            }
            if !(best.fitness.is_finite() && best.genome.iter().all(|x| x.is_finite())) {
                return Err("the champion holds a non-finite number".into());
            }
        }
        Ok(())
    }
}
