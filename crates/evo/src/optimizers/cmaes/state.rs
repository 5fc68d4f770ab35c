//! [`CmaesState`]: everything CMA-ES changes during a run, and its consistency check.

use serde::{Deserialize, Serialize};

use super::Termination;
use crate::Champion;

/// The state of a CMA-ES run between generations; serialisable for checkpoints (a JSON round
/// trip continues bit for bit).
///
/// Vectors live in normalised genotype coordinates (gene `j` scaled by its width
/// `hi_j - lo_j`; see [`CmaEs`](super::CmaEs)). Matrices are `n x n` row-major for full
/// CMA-ES; for separable CMA-ES the covariance is its diagonal and the basis is empty.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CmaesState {
    /// Mean `m` of the search distribution (a genotype, not bounded).
    pub mean: Vec<f64>,
    /// Step size `sigma`.
    pub sigma: f64,
    /// Covariance `C`: `n * n` row-major (full) or its `n` diagonal entries (separable).
    pub covariance: Vec<f64>,
    /// Eigenbasis `B` of the last decomposition of `C`, `n * n` row-major with the
    /// eigenvectors as columns (full); empty (separable, where `B = I`).
    pub basis: Vec<f64>,
    /// Scales `D`: square roots of the eigenvalues of the last decomposition of `C`.
    pub scales: Vec<f64>,
    /// `generations_since_restart` when `B` and `D` were last computed.
    pub decomposed_at: u64,
    /// Evolution path `p_sigma` of the step size.
    pub path_sigma: Vec<f64>,
    /// Evolution path `p_c` of the covariance.
    pub path_c: Vec<f64>,
    /// Population `lambda` of the current run.
    pub population: usize,
    /// Number of restarts so far (0 in the first run).
    pub restart: u32,
    /// Generations told since the last restart (or the start).
    pub generations_since_restart: u64,
    /// Best fitness of each recent generation of this run, oldest first; at most
    /// `10 + ceil(30 n / lambda)` entries (the [`Termination::TolFun`] window).
    pub best_history: Vec<f64>,
    /// Generations told in total.
    pub generations: u64,
    /// Genomes evaluated in total.
    pub evaluations: u64,
    /// Best genome of the current run (since the last restart), if any was told.
    pub best: Option<Champion>,
    /// The criterion met most recently: the cause of the last restart, or, once no restart
    /// is left (or with `restarts = "none"`), the one that holds while the run goes on.
    pub last_termination: Option<Termination>,
}

impl CmaesState {
    /// Why this state cannot belong to a CMA-ES with `n` genes (full covariance unless
    /// `separable`), if it cannot.
    pub(crate) fn check(&self, n: usize, separable: bool) -> Result<(), String> {
        let length = |name: &str, v: &[f64], expected: usize| {
            if v.len() != expected {
                Err(format!(
                    "{name} has {} entries, expected {expected}",
                    v.len()
                ))
            } else if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                Err(format!("{name}[{i}] = {} is not finite", v[i]))
            } else {
                Ok(())
            }
        };
        let matrix = if separable { n } else { n * n };
        length("mean", &self.mean, n)?;
        length("covariance", &self.covariance, matrix)?;
        length("basis", &self.basis, if separable { 0 } else { n * n })?;
        length("scales", &self.scales, n)?;
        length("path_sigma", &self.path_sigma, n)?;
        length("path_c", &self.path_c, n)?;
        if !(self.sigma.is_finite() && self.sigma > 0.0) {
            return Err(format!(
                "sigma = {} must be a finite number above 0",
                self.sigma
            ));
        }
        if let Some(i) = self.scales.iter().position(|&d| d <= 0.0) {
            return Err(format!("scales[{i}] = {} must be above 0", self.scales[i]));
        }
        if self.population < 2 {
            return Err(format!(
                "population = {} must be at least 2",
                self.population
            ));
        }
        // The counters only grow one generation at a time from 0, far below overflowing.
        let counts_fit = self.generations_since_restart <= self.generations
            && self.generations <= self.evaluations
            && self.evaluations <= 1 << 53;
        if !counts_fit {
            return Err(format!(
                "generations_since_restart = {}, generations = {} and evaluations = {} must                  grow in that order and stay at most 2^53",
                self.generations_since_restart, self.generations, self.evaluations
            ));
        }
        if self.decomposed_at > self.generations_since_restart {
            return Err(format!(
                "decomposed_at = {} is after generations_since_restart = {}",
                self.decomposed_at, self.generations_since_restart
            ));
        }
        if let Some(i) = self.best_history.iter().position(|x| !x.is_finite()) {
            return Err(format!("best_history[{i}] is not finite"));
        }
        if let Some(best) = &self.best {
            length("best genome", &best.genome, n)?;
            if !best.fitness.is_finite() {
                return Err("best fitness is not finite".into());
            }
        }
        Ok(())
    }
}
