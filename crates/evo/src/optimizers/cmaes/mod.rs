//! [`CmaEs`]: the covariance matrix adaptation evolution strategy, full (`cmaes`) or separable
//! (`sep-cmaes`), with IPOP restarts, behind the [`Optimizer`] seam.

mod bounds;
mod eigen;
mod params;
mod state;
mod strategy;
mod termination;

pub use params::{CmaesParams, MAX_POPULATION, MAX_SIGMA, Restarts};
pub use state::CmaesState;
pub use termination::Termination;

use ares_rng::{Purpose, RngKey};
use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};

use crate::{Champion, EvoError, Optimizer};
use strategy::Strategy;
use termination::Snapshot;

/// CMA-ES as in Hansen's tutorial "The CMA Evolution Strategy: A Tutorial" (arXiv
/// 1604.00772): weighted recombination of the `floor(lambda / 2)` best, cumulative step-size
/// adaptation, rank-one and rank-mu covariance updates, with the tutorial's default constants
/// (positive weights only, `alpha_cov = 2`). **Maximises** fitness: samples are ranked by
/// fitness, highest first, ties broken by the lower index.
///
/// - **Full** ([`CmaEs::new`], kind `cmaes`): sampling through the eigendecomposition
///   `C = B D^2 B^T` (nalgebra's `SymmetricEigen`), recomputed every
///   `max(1, floor(1 / (10 n (c_1 + c_mu))))` generations (every generation for small `n`;
///   between two, samples use the last `B` and `D`, as in the tutorial).
/// - **Separable** ([`CmaEs::separable`], kind `sep-cmaes`, Ros and Hansen 2008): `C` is
///   diagonal, `c_1` and `c_mu` are multiplied by `(n + 2) / 3`; O(n) per sample and no
///   eigendecomposition, for long genomes.
///
/// # Coordinates and bounds
///
/// The search runs in normalised coordinates: the genotype `v` is unbounded, and gene `j` of
/// the genome is `lo_j + (hi_j - lo_j) t(v_j)` with `t` pycma's periodic linear-quadratic map
/// of the real line into \[0, 1\] (identity on \[0.05, 0.95\]; see `bounds.rs`). So the
/// search does not depend on the genes' scales, and every genome [`ask`](Optimizer::ask)
/// returns is within the bounds (clamped against rounding). The initial mean is uniform in
/// \[0, 1\]^n and the initial step size is [`CmaesParams::sigma`] (a fraction of each width).
///
/// # Determinism
///
/// - the initial mean is drawn from `(seed, Initialisation, generation 0, individual 0)`;
/// - sample `k` of generation `g` is `v_k = m + sigma B D z_k`, where `z_k` are the first `n`
///   standard normal deviates of `(seed, Sampling, generation g, individual k, trial 0)`;
/// - a restart told in generation `g` draws its new mean uniformly in \[0, 1\]^n from
///   `(seed, Restart, generation g, individual 0)`.
///
/// `ask` does not change the state; `tell` redraws the same `z_k` to recover the unbounded
/// genotypes behind the genomes it is told about (the genomes must be exactly those `ask`
/// returned for that state and generation) and updates the distribution with them, as pycma
/// does with its `BoundTransform`.
///
/// # Restarts and convergence
///
/// After each update the criteria of [`Termination`] are checked. With
/// [`Restarts::Ipop`] the first one met starts a new run: population
/// `round(lambda_0 * population_factor^k)` for the `k`-th restart, a new random mean, the
/// initial step size, `C = I`, paths and history reset; at most `max_restarts` times.
/// Without restarts (or once none is left) the run simply goes on: the criterion is recorded
/// in [`CmaesState::last_termination`], and the distribution keeps adapting. Nothing then
/// degenerates: `sigma` stays within \[1e-154, 1e3 * initial sigma\], the condition number of
/// `C` is held at 1e14 by loading its diagonal, and once steps are below the resolution of
/// `f64` all fitnesses tie, selection becomes neutral and the distribution random-walks in
/// place. A constant fitness is harmless in the same way: neutral selection gives no
/// systematic drift of `sigma`.
#[derive(Clone, Debug, PartialEq)]
pub struct CmaEs {
    /// The (checked) parameters.
    pub params: CmaesParams,
    /// `(lo, hi)` of each gene; the genome length is `bounds.len()`.
    pub bounds: Vec<(f64, f64)>,
    /// The run's master seed.
    pub seed: u64,
    /// Diagonal covariance (sep-CMA-ES) rather than a full one.
    pub separable: bool,
    /// Generations between eigendecompositions as pycma's lazy gap,
    /// `ceil(0.5 / (n (c_1 + c_mu)))`, instead of the tutorial's
    /// `floor(1 / (10 n (c_1 + c_mu)))`: set for CMA-ME's emitters, as pyribs runs them.
    pub(crate) lazy_gap: bool,
}

/// Smallest step size: its square is still a normal `f64`.
const MIN_SIGMA: f64 = 1.5e-154;
/// Largest step size, relative to the initial one.
const MAX_SIGMA_FACTOR: f64 = 1e3;

impl CmaEs {
    /// Full CMA-ES with checked `params` and `bounds`: at least one gene, and each bound
    /// finite with `lo <= hi` and a finite width `hi - lo`.
    pub fn new(params: CmaesParams, bounds: Vec<(f64, f64)>, seed: u64) -> Result<Self, EvoError> {
        Self::build(params, bounds, seed, false)
    }

    /// Separable CMA-ES (diagonal covariance), with the same checks as [`CmaEs::new`].
    pub fn separable(
        params: CmaesParams,
        bounds: Vec<(f64, f64)>,
        seed: u64,
    ) -> Result<Self, EvoError> {
        Self::build(params, bounds, seed, true)
    }

    fn build(
        params: CmaesParams,
        bounds: Vec<(f64, f64)>,
        seed: u64,
        separable: bool,
    ) -> Result<Self, EvoError> {
        crate::bounds::check_bounds(&bounds)?;
        params.check(bounds.len())?;
        Ok(Self {
            params,
            bounds,
            seed,
            separable,
            lazy_gap: false,
        })
    }

    /// The genome length.
    pub fn genome_len(&self) -> usize {
        self.bounds.len()
    }

    /// The genome of the normalised genotype `v`: the bounded phenotype `ask` would return.
    pub fn genome_of(&self, genotype: &[f64]) -> Vec<f64> {
        bounds::genome(genotype, &self.bounds)
    }

    /// Length of the best-fitness history the [`Termination::TolFun`] test looks at.
    fn history_len(&self, lambda: usize) -> usize {
        10 + (30 * self.genome_len()).div_ceil(lambda)
    }

    /// A fresh run with population `lambda` and its mean drawn from `rng`.
    fn fresh(&self, lambda: usize, rng: &mut impl RngExt) -> CmaesState {
        let n = self.genome_len();
        let mean = (0..n).map(|_| rng.random::<f64>()).collect();
        let identity: Vec<f64> = (0..n * n)
            .map(|k| if k / n == k % n { 1.0 } else { 0.0 })
            .collect();
        CmaesState {
            mean,
            sigma: self.params.sigma,
            covariance: if self.separable {
                vec![1.0; n]
            } else {
                identity.clone()
            },
            basis: if self.separable { Vec::new() } else { identity },
            scales: vec![1.0; n],
            decomposed_at: 0,
            path_sigma: vec![0.0; n],
            path_c: vec![0.0; n],
            population: lambda,
            restart: 0,
            generations_since_restart: 0,
            best_history: Vec::new(),
            generations: 0,
            evaluations: 0,
            best: None,
            last_termination: None,
        }
    }

    /// The standard normal vector `z_k` and the step `y_k = B D z_k` of sample `k` of
    /// `generation`.
    fn draw(&self, state: &CmaesState, generation: u64, k: usize) -> (Vec<f64>, Vec<f64>) {
        let n = self.genome_len();
        let key = RngKey::individual(self.seed, generation, k as u64);
        let mut rng = key.stream(Purpose::Sampling);
        let z: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
        let dz: Vec<f64> = z.iter().zip(&state.scales).map(|(z, d)| z * d).collect();
        let y = if self.separable {
            dz
        } else {
            state
                .basis
                .chunks_exact(n)
                .map(|row| row.iter().zip(&dz).map(|(b, d)| b * d).sum())
                .collect()
        };
        (z, y)
    }

    /// The normalised genotype inside the identity region of the bounds' map whose genome is
    /// `genome` (the inverse of [`CmaEs::genome_of`] on genomes within the bounds).
    pub(crate) fn genotype_of(&self, genome: &[f64]) -> Vec<f64> {
        genome
            .iter()
            .zip(&self.bounds)
            .map(|(&g, &(lo, hi))| {
                if hi > lo {
                    bounds::from_unit(((g - lo) / (hi - lo)).clamp(0.0, 1.0))
                } else {
                    0.5
                }
            })
            .collect()
    }

    /// A fresh run (initial step size, `C = I`, paths reset) with its mean at `genotype`, as
    /// the `restart`-th restart after `generations` generations and `evaluations` evaluations.
    pub(crate) fn fresh_at(
        &self,
        genotype: Vec<f64>,
        restart: u32,
        generations: u64,
        evaluations: u64,
    ) -> CmaesState {
        let lambda = self.params.population_for(self.genome_len());
        // The drawn mean is replaced: any stream will do.
        let mut s = self.fresh(lambda, &mut RngKey::default().stream(Purpose::Restart));
        s.mean = genotype;
        s.restart = restart;
        s.generations = generations;
        s.evaluations = evaluations;
        s
    }

    /// Generations between two eigendecompositions of the full covariance.
    fn eigen_interval(&self, st: &Strategy, n: usize) -> u64 {
        if self.lazy_gap {
            (0.5 / (n as f64 * (st.c_1 + st.c_mu))).ceil().max(1.0) as u64
        } else {
            st.eigen_interval
        }
    }

    /// The genotype `m + sigma y` of a step `y`.
    fn genotype(state: &CmaesState, y: &[f64]) -> Vec<f64> {
        state
            .mean
            .iter()
            .zip(y)
            .map(|(m, y)| m + state.sigma * y)
            .collect()
    }

    /// `B x` (the identity for separable CMA-ES).
    fn rotate(&self, state: &CmaesState, x: &[f64]) -> Vec<f64> {
        let n = self.genome_len();
        if self.separable {
            return x.to_vec();
        }
        state
            .basis
            .chunks_exact(n)
            .map(|row| row.iter().zip(x).map(|(b, v)| b * v).sum())
            .collect()
    }
}

impl Optimizer for CmaEs {
    type State = CmaesState;

    fn kind(&self) -> &'static str {
        if self.separable { "sep-cmaes" } else { "cmaes" }
    }

    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    fn init(&self) -> CmaesState {
        let key = RngKey {
            seed: self.seed,
            ..RngKey::default()
        };
        let lambda = self.params.population_for(self.genome_len());
        self.fresh(lambda, &mut key.stream(Purpose::Initialisation))
    }

    fn ask(&self, state: &CmaesState, generation: u64) -> Vec<Vec<f64>> {
        (0..state.population)
            .map(|k| {
                let (_, y) = self.draw(state, generation, k);
                self.genome_of(&Self::genotype(state, &y))
            })
            .collect()
    }

    /// # Panics
    ///
    /// If `genomes` or `fitness` do not hold one entry per sample of the state's population
    /// (and, in debug builds, if a selected genome is not the one `ask` returned).
    fn tell(
        &self,
        state: CmaesState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
    ) -> CmaesState {
        // Rank, best (highest fitness) first, ties by lower index: the executor's ranking.
        let order = crate::executor::ranking(fitness);
        self.tell_ordered(state, generation, genomes, fitness, &order)
            .0
    }

    fn check_state(&self, state: &CmaesState) -> Result<(), String> {
        let n = self.genome_len();
        state.check(n, self.separable)?;
        let max_restarts = self.params.restart_limit(n);
        if state.restart > max_restarts {
            return Err(format!(
                "restart = {} but at most {max_restarts} restarts are allowed",
                state.restart
            ));
        }
        let lambda = self.params.restart_population(n, state.restart);
        if state.population != lambda {
            return Err(format!(
                "population = {} but restart {} has population {lambda}",
                state.population, state.restart
            ));
        }
        let window = self.history_len(lambda);
        if state.best_history.len() > window {
            return Err(format!(
                "best_history has {} entries, at most {window} expected",
                state.best_history.len()
            ));
        }
        if let Some(best) = &state.best
            && let Some(j) = best
                .genome
                .iter()
                .zip(&self.bounds)
                .position(|(x, (lo, hi))| !(lo..=hi).contains(&x))
        {
            return Err(format!(
                "best genome's gene {j} = {} is outside its bounds {:?}",
                best.genome[j], self.bounds[j]
            ));
        }
        Ok(())
    }
}

impl CmaEs {
    /// [`Optimizer::tell`] with the samples ranked by `order` (best first, a permutation of
    /// the sample indices) rather than by fitness: the distribution moves towards the first
    /// `mu` of `order`. `fitness` still feeds the best genome, the best-fitness history and
    /// the termination criteria. Also returns the criterion met by this update, if any (CMA-ME
    /// restarts its emitters on it).
    pub(crate) fn tell_ordered(
        &self,
        state: CmaesState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
        order: &[usize],
    ) -> (CmaesState, Option<Termination>) {
        let mut s = state;
        let n = self.genome_len();
        let lambda = s.population;
        assert_eq!(
            genomes.len(),
            lambda,
            "cmaes: told {} genomes",
            genomes.len()
        );
        assert_eq!(
            fitness.len(),
            lambda,
            "cmaes: told {} fitnesses",
            fitness.len()
        );
        let st = Strategy::new(n, lambda, self.separable);
        let samples = self.selected_samples(&s, generation, genomes, order, st.weights.len());
        let best = Self::record_best(&mut s, generation, genomes, fitness);
        s.generations += 1;
        s.evaluations += lambda as u64;

        let (y_w, z_w) = recombine(&st, order, &samples, n);
        for (m, y) in s.mean.iter_mut().zip(&y_w) {
            *m += s.sigma * y;
        }
        let (norm_sigma, h_sigma) = self.update_paths(&mut s, &st, &y_w, &z_w);
        self.update_covariance(&mut s, &st, order, &samples, h_sigma);
        adapt_sigma(&mut s, &st, norm_sigma, self.params.sigma);

        s.generations_since_restart += 1;
        let window = self.history_len(lambda);
        s.best_history.push(fitness[best]);
        if s.best_history.len() > window {
            s.best_history.remove(0);
        }
        let condition = self.decompose(&mut s, &st);
        let met = self.termination(&s, fitness, condition, window);
        if met.is_some() {
            s.last_termination = met;
        }
        self.restart_on(s, met, generation)
    }

    /// The samples (z, y) behind the `mu` first genomes of `order` (only they enter the
    /// update); the others are left empty.
    fn selected_samples(
        &self,
        s: &CmaesState,
        generation: u64,
        genomes: &[Vec<f64>],
        order: &[usize],
        mu: usize,
    ) -> Vec<(Vec<f64>, Vec<f64>)> {
        let mut samples: Vec<(Vec<f64>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); genomes.len()];
        for &k in &order[..mu] {
            samples[k] = self.draw(s, generation, k);
            debug_assert!(
                bits(&self.genome_of(&Self::genotype(s, &samples[k].1))) == bits(&genomes[k]),
                "cmaes: genome {k} of generation {generation} is not the one asked for"
            );
        }
        samples
    }

    /// Keeps the best genome by fitness (ties by lower index) if it beats the best so far;
    /// returns its index.
    fn record_best(
        s: &mut CmaesState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
    ) -> usize {
        let best = (0..fitness.len()).fold(0, |b, k| if fitness[k] > fitness[b] { k } else { b });
        if s.best.as_ref().is_none_or(|b| fitness[best] > b.fitness) {
            s.best = Some(Champion {
                genome: genomes[best].clone(),
                fitness: fitness[best],
                generation,
                individual: best as u64,
                selection_fitness: None,
                measured_fitness: None,
            });
        }
        best
    }

    /// The step-size path (with C^(-1/2) y_w = B D^-1 B^T B D z_w = B z_w) and the covariance
    /// path, stalled (h_sigma false) while ||p_sigma|| is large; returns ||p_sigma|| and
    /// h_sigma.
    fn update_paths(
        &self,
        s: &mut CmaesState,
        st: &Strategy,
        y_w: &[f64],
        z_w: &[f64],
    ) -> (f64, bool) {
        let n = self.genome_len();
        let whitened = self.rotate(s, z_w);
        let cs = st.c_sigma;
        let path_sigma_gain = (cs * (2.0 - cs) * st.mu_eff).sqrt();
        for (p, w) in s.path_sigma.iter_mut().zip(&whitened) {
            *p = (1.0 - cs) * *p + path_sigma_gain * w;
        }
        let norm_sigma = s.path_sigma.iter().map(|p| p * p).sum::<f64>().sqrt();

        let g = s.generations_since_restart as f64;
        let h_sigma = norm_sigma / (1.0 - (1.0 - cs).powf(2.0 * (g + 1.0))).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * st.chi_n;
        let cc = st.c_c;
        let path_c_gain = if h_sigma {
            (cc * (2.0 - cc) * st.mu_eff).sqrt()
        } else {
            0.0
        };
        for (p, y) in s.path_c.iter_mut().zip(y_w) {
            *p = (1.0 - cc) * *p + path_c_gain * y;
        }
        (norm_sigma, h_sigma)
    }

    /// The rank-one and rank-mu updates of the covariance (the weights sum to 1).
    fn update_covariance(
        &self,
        s: &mut CmaesState,
        st: &Strategy,
        order: &[usize],
        samples: &[(Vec<f64>, Vec<f64>)],
        h_sigma: bool,
    ) {
        let n = self.genome_len();
        let cc = st.c_c;
        let delta_h = if h_sigma { 0.0 } else { cc * (2.0 - cc) };
        let keep = 1.0 + st.c_1 * delta_h - st.c_1 - st.c_mu;
        let selected: Vec<(f64, &[f64])> = st
            .weights
            .iter()
            .zip(order)
            .map(|(&w, &k)| (w, samples[k].1.as_slice()))
            .collect();
        let rank_mu =
            |i: usize, j: usize| -> f64 { selected.iter().map(|(w, y)| w * y[i] * y[j]).sum() };
        if self.separable {
            for i in 0..n {
                s.covariance[i] = keep * s.covariance[i]
                    + st.c_1 * s.path_c[i] * s.path_c[i]
                    + st.c_mu * rank_mu(i, i);
            }
        } else {
            // The matrix is symmetric: compute the upper triangle and mirror it.
            for i in 0..n {
                for j in i..n {
                    let e = i * n + j;
                    let v = keep * s.covariance[e]
                        + st.c_1 * s.path_c[i] * s.path_c[j]
                        + st.c_mu * rank_mu(i, j);
                    s.covariance[e] = v;
                    s.covariance[j * n + i] = v;
                }
            }
        }
    }

    /// Decomposes the covariance when it is due (every generation for the diagonal one);
    /// returns the condition number of a fresh decomposition.
    fn decompose(&self, s: &mut CmaesState, st: &Strategy) -> Option<f64> {
        let n = self.genome_len();
        if !(self.separable
            || s.generations_since_restart - s.decomposed_at >= self.eigen_interval(st, n))
        {
            return None;
        }
        let d = if self.separable {
            eigen::decompose_diagonal(&mut s.covariance)
        } else {
            eigen::decompose_full(&mut s.covariance, n)
        };
        s.basis = d.basis;
        s.scales = d.scales;
        s.decomposed_at = s.generations_since_restart;
        Some(d.condition)
    }

    /// The first termination criterion the state meets, if any.
    fn termination(
        &self,
        s: &CmaesState,
        fitness: &[f64],
        condition: Option<f64>,
        window: usize,
    ) -> Option<Termination> {
        let n = self.genome_len();
        let variances: Vec<f64> = (0..n)
            .map(|i| s.covariance[if self.separable { i } else { i * n + i }])
            .collect();
        termination::first_met(&Snapshot {
            mean: &s.mean,
            sigma: s.sigma,
            initial_sigma: self.params.sigma,
            variances: &variances,
            basis: &s.basis,
            scales: &s.scales,
            best_history: &s.best_history,
            history_len: window,
            fitness,
            condition,
            tol_fun: self.params.tol_fun,
            tol_x: self.params.tol_x,
        })
    }

    /// The state after `met`: an IPOP restart with a larger population when a criterion is
    /// met and restarts remain, else `s` unchanged; with `met` passed on.
    fn restart_on(
        &self,
        s: CmaesState,
        met: Option<Termination>,
        generation: u64,
    ) -> (CmaesState, Option<Termination>) {
        let n = self.genome_len();
        let may_restart =
            self.params.restarts == Restarts::Ipop && s.restart < self.params.restart_limit(n);
        if met.is_none() || !may_restart {
            return (s, met);
        }
        let restart = s.restart + 1;
        let key = RngKey {
            seed: self.seed,
            generation,
            ..RngKey::default()
        };
        let lambda = self.params.restart_population(n, restart);
        let mut fresh = self.fresh(lambda, &mut key.stream(Purpose::Restart));
        fresh.restart = restart;
        fresh.generations = s.generations;
        fresh.evaluations = s.evaluations;
        fresh.last_termination = s.last_termination;
        (fresh, met)
    }
}

/// Weighted recombination of the `mu` best steps y and their z, in the order of `order`.
fn recombine(
    st: &Strategy,
    order: &[usize],
    samples: &[(Vec<f64>, Vec<f64>)],
    n: usize,
) -> (Vec<f64>, Vec<f64>) {
    let mut y_w = vec![0.0; n];
    let mut z_w = vec![0.0; n];
    for (w, &k) in st.weights.iter().zip(order) {
        let (z, y) = &samples[k];
        for i in 0..n {
            y_w[i] += w * y[i];
            z_w[i] += w * z[i];
        }
    }
    (y_w, z_w)
}

/// Cumulative step-size adaptation, sigma kept within [MIN_SIGMA, the cap]; the cap never
/// falls below the floor, however small the starting `sigma0`.
fn adapt_sigma(s: &mut CmaesState, st: &Strategy, norm_sigma: f64, sigma0: f64) {
    s.sigma *= ((st.c_sigma / st.d_sigma) * (norm_sigma / st.chi_n - 1.0)).exp();
    let cap = (MAX_SIGMA_FACTOR * sigma0).max(MIN_SIGMA);
    s.sigma = s.sigma.clamp(MIN_SIGMA, cap);
}

#[cfg(test)]
mod tests;

/// A genome's genes as bits, so that a genome holding NaN still equals itself.
fn bits(genome: &[f64]) -> Vec<u64> {
    genome.iter().map(|g| g.to_bits()).collect()
}
