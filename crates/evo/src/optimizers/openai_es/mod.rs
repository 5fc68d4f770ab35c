//! [`OpenAiEs`]: the evolution strategy of Salimans, Ho, Chen, Sidor and Sutskever (2017),
//! "Evolution Strategies as a Scalable Alternative to Reinforcement Learning", as
//! evorobotpy2 (Nolfi's group, `bin/openaies.py`) runs it.
//!
//! Each generation samples `population / 2` standard normal vectors `eps_k` and evaluates the
//! mirrored pair `centre + sigma eps_k`, `centre - sigma eps_k`. The fitnesses of all
//! `population` genomes become centred ranks in \[-0.5, 0.5\] (the worst -0.5, the best 0.5);
//! the gradient estimate is `g = sum_k (u_k+ - u_k-) eps_k / population`, from the rank
//! difference of each pair. Adam then minimises the loss whose gradient is
//! `-g + weight_decay * centre`. Sigma stays fixed.
//!
//! # Where this departs from evorobotpy2, and why
//!
//! - **Bounds.** evorobotpy2 has none. Here every genome `ask` returns is clamped gene by gene
//!   into the bounds (the optimiser's contract), and so is the centre after each update. The
//!   gradient still uses the unclamped `eps_k`, as if the clamped genome were the sampled one:
//!   exact inside the bounds, a bias towards the interior at a bound, where it matters little
//!   because the clamped centre cannot move further out anyway.
//! - **Random numbers.** evorobotpy2 draws all the `eps` of a generation from
//!   `numpy.random.RandomState(seed + generation * pairs)`; here `eps_k` comes from its own
//!   stream `(seed, Sampling, generation, individual k)`, so `tell` can redraw it and nothing
//!   depends on the order of draws. Same distribution, other numbers.
//! - **Weight decay** is a coefficient (default 0.005, 0 for none) rather than evorobotpy2's
//!   switch that adds a fixed `0.005 * centre`. evorobotpy2's code defaults to off, but most
//!   of its robot experiments (ant, hopper, walker, half-cheetah, swing-up, predator-prey)
//!   switch it on, and small weights suit ares's bounded networks too.
//! - **Start.** evorobotpy2 starts from its network's Xavier or normalised-column weights;
//!   the optimiser does not know the layer shapes, so [`Init::Zero`] uses one small normal
//!   for every gene (or [`Init::Uniform`] within the bounds).
//! - **Ties** in fitness rank in genome order (a stable sort), as evorobotpy2's selection
//!   sort does.
//! - **Left to the executor:** evaluating both genomes of a pair with the same environment
//!   seed (evorobotpy2's `symseed`), observation normalisation, and re-evaluating the best
//!   sample of each generation.
//!
//! Like evorobotpy2 and OpenAI's starter code, the gradient is not divided by sigma: Adam's
//! steps do not depend on the gradient's scale, only weight decay's relative size does, and
//! that is the size both use.

mod adam;
mod params;

#[cfg(test)]
mod tests;

use ares_rng::{Purpose, RngKey};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

pub use params::{Init, OpenAiEsParams, ZERO_INIT_STD};

use crate::optimizers::check_bounds;
use crate::optimizers::ga::uniform_gene;
use crate::{EvoError, Optimizer};
use adam::Adam;

/// OpenAI-ES over real-valued genomes with per-gene bounds, maximising fitness.
///
/// # Determinism
///
/// - The initial centre draws gene by gene, in order, from `(seed, Initialisation,
///   generation 0, individual 0)`: one uniform ([`Init::Uniform`]) or one standard normal
///   ([`Init::Zero`]) per gene.
/// - The perturbation `eps_k` of pair `k` in generation `g` is the first `genome_len` standard
///   normals of `(seed, Sampling, generation g, individual k, trial 0)`; genome `2k` is
///   `centre + sigma eps_k`, genome `2k + 1` is `centre - sigma eps_k`, each clamped into the
///   bounds. `tell` redraws the same streams; neither call keeps a generator.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenAiEs {
    /// The (checked) parameters.
    pub params: OpenAiEsParams,
    bounds: Vec<(f64, f64)>,
    seed: u64,
}

/// Everything OpenAI-ES changes during a run: the centre and Adam's memory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpenAiEsState {
    /// The centre of the search distribution, within the bounds.
    pub centre: Vec<f64>,
    /// Adam's running mean of the loss gradient (its `m`).
    pub mean_gradient: Vec<f64>,
    /// Adam's running mean of the squared loss gradient (its `v`), at least 0.
    pub mean_squared_gradient: Vec<f64>,
    /// The number of updates so far (Adam's `t`), one per `tell`.
    pub steps: u64,
}

impl OpenAiEs {
    /// OpenAI-ES with checked `params` (see [`OpenAiEsParams::check`]) and `bounds`: at least
    /// one gene, each bound finite with `lo <= hi` and a finite width.
    pub fn new(
        params: OpenAiEsParams,
        bounds: Vec<(f64, f64)>,
        seed: u64,
    ) -> Result<Self, EvoError> {
        params.check(bounds.len())?;
        check_bounds(&bounds)?;
        Ok(Self {
            params,
            bounds,
            seed,
        })
    }

    /// The run's master seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The perturbation of pair `pair` in generation `generation` (unscaled, unclamped).
    fn perturbation(&self, generation: u64, pair: usize) -> Vec<f64> {
        let key = RngKey::individual(self.seed, generation, pair as u64);
        let mut rng = key.stream(Purpose::Sampling);
        (0..self.bounds.len())
            .map(|_| StandardNormal.sample(&mut rng))
            .collect()
    }

    /// `centre + sign * sigma * eps`, clamped into the bounds.
    fn genome(&self, centre: &[f64], eps: &[f64], sign: f64) -> Vec<f64> {
        centre
            .iter()
            .zip(eps)
            .zip(&self.bounds)
            .map(|((&c, &e), &(lo, hi))| (c + sign * self.params.sigma * e).clamp(lo, hi))
            .collect()
    }
}

/// Centred ranks: fitness `i` becomes `rank_i / (n - 1) - 0.5`, where rank 0 is the lowest
/// fitness and ties rank in index order; so the worst is -0.5 and the best 0.5.
pub(crate) fn centred_ranks(fitness: &[f64]) -> Vec<f64> {
    let n = fitness.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| fitness[a].total_cmp(&fitness[b]));
    let mut ranks = vec![0.0; n];
    let scale = (n.max(2) - 1) as f64;
    for (rank, &i) in order.iter().enumerate() {
        ranks[i] = rank as f64 / scale - 0.5;
    }
    ranks
}

impl Optimizer for OpenAiEs {
    type State = OpenAiEsState;

    fn kind(&self) -> &'static str {
        "openai-es"
    }

    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    fn init(&self) -> OpenAiEsState {
        let key = RngKey {
            seed: self.seed,
            ..RngKey::default()
        };
        let mut rng = key.stream(Purpose::Initialisation);
        let centre = self
            .bounds
            .iter()
            .map(|&(lo, hi)| match self.params.init {
                Init::Uniform => uniform_gene((lo, hi), &mut rng),
                Init::Zero => {
                    let z: f64 = StandardNormal.sample(&mut rng);
                    (ZERO_INIT_STD * z).clamp(lo, hi)
                }
            })
            .collect();
        let n = self.bounds.len();
        OpenAiEsState {
            centre,
            mean_gradient: vec![0.0; n],
            mean_squared_gradient: vec![0.0; n],
            steps: 0,
        }
    }

    fn ask(&self, state: &OpenAiEsState, generation: u64) -> Vec<Vec<f64>> {
        (0..self.params.pairs())
            .flat_map(|k| {
                let eps = self.perturbation(generation, k);
                [1.0, -1.0].map(|sign| self.genome(&state.centre, &eps, sign))
            })
            .collect()
    }

    fn tell(
        &self,
        mut state: OpenAiEsState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
    ) -> OpenAiEsState {
        let population = self.params.population;
        assert_eq!(
            (genomes.len(), fitness.len()),
            (population, population),
            "openai-es: tell needs the {population} genomes ask returned and their fitness"
        );
        let ranks = centred_ranks(fitness);
        let mut gradient = vec![0.0; self.bounds.len()];
        for k in 0..self.params.pairs() {
            let weight = ranks[2 * k] - ranks[2 * k + 1];
            for (g, e) in gradient.iter_mut().zip(self.perturbation(generation, k)) {
                *g += weight * e;
            }
        }
        // Adam minimises: the loss gradient is minus the fitness gradient, plus weight decay.
        let loss_gradient: Vec<f64> = gradient
            .iter()
            .zip(&state.centre)
            .map(|(&g, &c)| -g / population as f64 + self.params.weight_decay * c)
            .collect();
        let adam = Adam {
            learning_rate: self.params.learning_rate,
            beta1: self.params.beta1,
            beta2: self.params.beta2,
            epsilon: self.params.epsilon,
        };
        state.steps += 1;
        adam.step(
            state.steps,
            &loss_gradient,
            &mut state.centre,
            &mut state.mean_gradient,
            &mut state.mean_squared_gradient,
        );
        for (c, &(lo, hi)) in state.centre.iter_mut().zip(&self.bounds) {
            *c = c.clamp(lo, hi);
        }
        state
    }

    fn check_state(&self, state: &OpenAiEsState) -> Result<(), String> {
        let n = self.bounds.len();
        for (name, values) in [
            ("centre", &state.centre),
            ("mean_gradient", &state.mean_gradient),
            ("mean_squared_gradient", &state.mean_squared_gradient),
        ] {
            if values.len() != n {
                return Err(format!(
                    "openai-es state: {name} has {} numbers, the genome {n} genes",
                    values.len()
                ));
            }
            if let Some(i) = values.iter().position(|x| !x.is_finite()) {
                return Err(format!(
                    "openai-es state: {name}[{i}] = {} is not a finite number",
                    values[i]
                ));
            }
        }
        // One step a generation from 0: far below overflowing.
        if state.steps > 1 << 53 {
            return Err(format!(
                "openai-es state: steps = {} is more than 2^53, beyond any run",
                state.steps
            ));
        }
        if let Some(i) = state.mean_squared_gradient.iter().position(|&v| v < 0.0) {
            return Err(format!(
                "openai-es state: mean_squared_gradient[{i}] = {} is negative",
                state.mean_squared_gradient[i]
            ));
        }
        if let Some(i) = (0..n).find(|&i| {
            let (lo, hi) = self.bounds[i];
            !(lo..=hi).contains(&state.centre[i])
        }) {
            return Err(format!(
                "openai-es state: centre[{i}] = {} is outside the bounds ({}, {})",
                state.centre[i], self.bounds[i].0, self.bounds[i].1
            ));
        }
        Ok(())
    }
}
