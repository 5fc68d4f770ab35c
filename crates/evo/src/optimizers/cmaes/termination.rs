//! [`Termination`]: the criteria of IPOP-CMA-ES (Auger and Hansen 2005) that end one run of
//! CMA-ES and start the next.

use serde::{Deserialize, Serialize};

use super::eigen::MAX_CONDITION;

/// Why a run of CMA-ES has converged or stalled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Termination {
    /// The best fitness of each of the last `10 + ceil(30 n / lambda)` generations and every
    /// fitness of the current one lie within `tol_fun` of each other.
    TolFun,
    /// `sigma * max_i sqrt(C_ii)` is below `tol_x` times the initial sigma.
    TolX,
    /// The condition number of the covariance exceeds 1e14.
    ConditionCov,
    /// Adding 0.1 standard deviations along some principal axis leaves the mean unchanged.
    NoEffectAxis,
    /// Adding 0.2 standard deviations to some coordinate leaves it unchanged.
    NoEffectCoord,
}

/// What the criteria look at, after a generation's update.
pub(crate) struct Snapshot<'a> {
    pub mean: &'a [f64],
    pub sigma: f64,
    pub initial_sigma: f64,
    /// `C_ii` of each coordinate.
    pub variances: &'a [f64],
    /// `B` row-major, or empty when `B = I` (separable).
    pub basis: &'a [f64],
    pub scales: &'a [f64],
    /// Best fitness of each recent generation, this one included.
    pub best_history: &'a [f64],
    /// Number of entries `best_history` must reach before [`Termination::TolFun`] applies.
    pub history_len: usize,
    /// This generation's fitnesses.
    pub fitness: &'a [f64],
    /// The raw condition number, when `C` was decomposed in this generation.
    pub condition: Option<f64>,
    pub tol_fun: f64,
    pub tol_x: f64,
}

/// The first criterion met, in the order of [`Termination`]'s variants.
pub(crate) fn first_met(s: &Snapshot) -> Option<Termination> {
    let n = s.mean.len();
    if s.best_history.len() >= s.history_len {
        let all = s.best_history.iter().chain(s.fitness);
        let max = all.clone().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = all.copied().fold(f64::INFINITY, f64::min);
        if max - min < s.tol_fun {
            return Some(Termination::TolFun);
        }
    }
    let max_deviation = s.variances.iter().copied().fold(0.0, f64::max).sqrt();
    if s.sigma * max_deviation < s.tol_x * s.initial_sigma {
        return Some(Termination::TolX);
    }
    if s.condition.is_some_and(|c| c > MAX_CONDITION) {
        return Some(Termination::ConditionCov);
    }
    let axis_without_effect = (0..n).any(|k| {
        let step = 0.1 * s.sigma * s.scales[k];
        (0..n).all(|i| {
            let b = if s.basis.is_empty() {
                if i == k { 1.0 } else { 0.0 }
            } else {
                s.basis[i * n + k]
            };
            s.mean[i] + step * b == s.mean[i]
        })
    });
    if axis_without_effect {
        return Some(Termination::NoEffectAxis);
    }
    if (0..n).any(|i| s.mean[i] + 0.2 * s.sigma * s.variances[i].sqrt() == s.mean[i]) {
        return Some(Termination::NoEffectCoord);
    }
    None
}
