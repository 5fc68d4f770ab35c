//! [`CmaesParams`]: the parameters of CMA-ES as written in an experiment file's `[optimizer]`
//! table, and their one [`check`](CmaesParams::check).

use serde::{Deserialize, Serialize};

use crate::EvoError;

/// The largest population any restart may reach; beyond it one generation alone would hold
/// more genomes than a run can sensibly evaluate.
pub const MAX_POPULATION: usize = 1_000_000;

/// The largest initial step size, in ranges of a gene.
pub const MAX_SIGMA: f64 = 100.0;

/// CMA-ES parameters as written in an experiment file's `[optimizer]` table (next to
/// `kind = "cmaes"` or `kind = "sep-cmaes"`, which the experiment crate reads).
///
/// Every field has a default, so an empty table is valid; unknown keys are refused. Values are
/// unchecked until [`CmaesParams::check`] (which [`CmaEs::new`](super::CmaEs::new) calls).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaesParams {
    /// Number of generations of a full run (the executor's budget; the optimiser ignores it).
    /// Default 100; at least 1.
    pub generations: u64,
    /// Number of evaluations of a full run (the executor's budget; the optimiser ignores it).
    /// Default 0, meaning no evaluation budget.
    pub evaluations: u64,
    /// Robot-steps of a full run, re-tests and measurements included (the executor's
    /// budget of equal compute; 0: no limit). Default 0.
    #[serde(skip_serializing_if = "crate::any::is_zero")]
    pub robot_steps: u64,
    /// Population size lambda of the first run. Default `None`, meaning `4 + floor(3 ln n)` for
    /// `n` genes; otherwise at least 2.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub population: Option<usize>,
    /// Initial step size, as a fraction of each gene's width `hi - lo`. Default 0.25; finite
    /// and above 0.
    pub sigma: f64,
    /// What to do when the search has converged or stalled. Default [`Restarts::Ipop`].
    pub restarts: Restarts,
    /// Number of restarts at most (with [`Restarts::Ipop`]). Default 9.
    pub max_restarts: u32,
    /// Factor by which each IPOP restart multiplies the population. Default 2; finite and at
    /// least 1.
    pub population_factor: f64,
    /// Restart when the best fitness of each of the last `10 + ceil(30 n / lambda)`
    /// generations and all fitnesses of the current one lie within this range. Default
    /// 1e-12; finite and at least 0.
    pub tol_fun: f64,
    /// Restart when every coordinate's standard deviation falls below this fraction of the
    /// initial one. Default 1e-12; finite and at least 0.
    pub tol_x: f64,
}

/// What CMA-ES does when a restart criterion is met.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Restarts {
    /// Never restart: the run goes on with the converged distribution (see
    /// [`CmaEs`](super::CmaEs) for what that means).
    None,
    /// IPOP-CMA-ES (Auger and Hansen 2005): start again from a new random mean with the
    /// population multiplied by `population_factor`, at most `max_restarts` times (fewer if
    /// the population would pass [`MAX_POPULATION`]: see [`CmaesParams::restart_limit`]).
    #[default]
    Ipop,
}

impl Default for CmaesParams {
    fn default() -> Self {
        Self {
            generations: 100,
            evaluations: 0,
            robot_steps: 0,
            population: None,
            sigma: 0.25,
            restarts: Restarts::Ipop,
            max_restarts: 9,
            population_factor: 2.0,
            tol_fun: 1e-12,
            tol_x: 1e-12,
        }
    }
}

fn invalid(key: &'static str, value: impl ToString, allowed: impl Into<String>) -> EvoError {
    EvoError::InvalidParameter {
        key,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

fn non_negative(key: &'static str, value: f64) -> Result<(), EvoError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(key, value, "must be a finite number, at least 0"))
    }
}

impl CmaesParams {
    /// Checks every parameter for genomes of `genome_len` genes; the error names the first bad
    /// key (`optimizer.population`, ...), its value and what is allowed.
    pub fn check(&self, genome_len: usize) -> Result<(), EvoError> {
        if self.generations < 1 {
            return Err(invalid(
                "optimizer.generations",
                self.generations,
                "must be at least 1",
            ));
        }
        if let Some(p) = self.population
            && !(2..=MAX_POPULATION).contains(&p)
        {
            return Err(invalid(
                "optimizer.population",
                p,
                format!("must be from 2 to {MAX_POPULATION}"),
            ));
        }
        // Beyond a hundred ranges every sample lands on a bound, and far beyond, the samples
        // overflow: no search is left to do.
        if !(self.sigma > 0.0 && self.sigma <= MAX_SIGMA) {
            return Err(invalid(
                "optimizer.sigma",
                self.sigma,
                format!(
                    "must be above 0 and at most {MAX_SIGMA} (a fraction of each gene's range)"
                ),
            ));
        }
        if !(self.population_factor.is_finite() && self.population_factor >= 1.0) {
            return Err(invalid(
                "optimizer.population_factor",
                self.population_factor,
                "must be a finite number, at least 1",
            ));
        }
        non_negative("optimizer.tol_fun", self.tol_fun)?;
        non_negative("optimizer.tol_x", self.tol_x)?;
        if self.population_for(genome_len) > MAX_POPULATION {
            return Err(invalid(
                "optimizer.population",
                self.population_for(genome_len),
                format!("must be from 2 to {MAX_POPULATION}"),
            ));
        }
        Ok(())
    }

    /// The restarts a run may make for genomes of `genome_len` genes: none without IPOP,
    /// otherwise `max_restarts` capped where the next restart's population would pass
    /// [`MAX_POPULATION`] (so that the defaults hold at any genome size).
    pub fn restart_limit(&self, genome_len: usize) -> u32 {
        if self.restarts == Restarts::None {
            return 0;
        }
        let fits = |r: u32| self.restart_population_f64(genome_len, r) <= MAX_POPULATION as f64;
        if fits(self.max_restarts) {
            return self.max_restarts;
        }
        // The population grows with the restarts (population_factor >= 1): the last that fits.
        let (mut fit, mut over) = (0, self.max_restarts);
        while over - fit > 1 {
            let mid = fit + (over - fit) / 2;
            if fits(mid) {
                fit = mid;
            } else {
                over = mid;
            }
        }
        fit
    }

    /// The population lambda of the first run for genomes of `genome_len` genes: the
    /// configured one, or `4 + floor(3 ln n)`.
    pub fn population_for(&self, genome_len: usize) -> usize {
        self.population
            .unwrap_or_else(|| 4 + (3.0 * (genome_len.max(1) as f64).ln()).floor() as usize)
    }

    /// The population after `restart` restarts: `round(lambda_0 * population_factor^restart)`,
    /// computed from the first one so that no rounding accumulates.
    pub fn restart_population(&self, genome_len: usize, restart: u32) -> usize {
        self.restart_population_f64(genome_len, restart) as usize
    }

    fn restart_population_f64(&self, genome_len: usize, restart: u32) -> f64 {
        let first = self.population_for(genome_len) as f64;
        (first
            * self
                .population_factor
                .powi(restart.min(i32::MAX as u32) as i32))
        .round()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(params: CmaesParams, key: &str) -> String {
        let message = params.check(10).expect_err("should be refused").to_string();
        assert!(message.starts_with(key), "{message:?} should name {key}");
        message
    }

    #[test]
    fn defaults_are_valid_and_as_documented() {
        let p = CmaesParams::default();
        p.check(10).unwrap();
        p.check(1).unwrap();
        assert_eq!(p.generations, 100);
        assert_eq!(p.evaluations, 0);
        assert_eq!(p.population, None);
        assert_eq!(p.sigma, 0.25);
        assert_eq!(p.restarts, Restarts::Ipop);
        assert_eq!(p.max_restarts, 9);
        assert_eq!(p.population_factor, 2.0);
        assert_eq!(p.tol_fun, 1e-12);
        assert_eq!(p.tol_x, 1e-12);
        // 4 + floor(3 ln n): 1 -> 4, 2 -> 6 (3 ln 2 = 2.08), 10 -> 10 (6.91), 100 -> 17 (13.8).
        assert_eq!(p.population_for(1), 4);
        assert_eq!(p.population_for(2), 6);
        assert_eq!(p.population_for(10), 10);
        assert_eq!(p.population_for(100), 17);
        let lambdas: Vec<usize> = (0..4).map(|k| p.restart_population(10, k)).collect();
        assert_eq!(lambdas, [10, 20, 40, 80]);
        let odd = CmaesParams {
            population: Some(7),
            population_factor: 1.5,
            ..p
        };
        let lambdas: Vec<usize> = (0..4).map(|k| odd.restart_population(10, k)).collect();
        assert_eq!(lambdas, [7, 11, 16, 24]); // 7, 10.5, 15.75, 23.625 rounded
    }

    #[test]
    fn each_bad_parameter_is_refused_with_its_key() {
        let d = CmaesParams::default;
        refused(
            CmaesParams {
                generations: 0,
                ..d()
            },
            "optimizer.generations",
        );
        for bad in [0, 1, MAX_POPULATION + 1] {
            let m = refused(
                CmaesParams {
                    population: Some(bad),
                    ..d()
                },
                "optimizer.population",
            );
            assert!(m.contains("from 2 to 1000000"), "{m}");
        }
        for bad in [0.0, -0.1, f64::NAN, f64::INFINITY, 100.5, 1e300] {
            refused(CmaesParams { sigma: bad, ..d() }, "optimizer.sigma");
        }
        for bad in [0.99, -2.0, f64::NAN, f64::INFINITY] {
            refused(
                CmaesParams {
                    population_factor: bad,
                    ..d()
                },
                "optimizer.population_factor",
            );
        }
        for bad in [-1e-12, f64::NAN, f64::INFINITY] {
            refused(
                CmaesParams {
                    tol_fun: bad,
                    ..d()
                },
                "optimizer.tol_fun",
            );
            refused(CmaesParams { tol_x: bad, ..d() }, "optimizer.tol_x");
        }
    }

    #[test]
    fn restarts_stop_where_the_population_would_pass_its_limit() {
        // 10 genes: lambda 10, doubled per restart; 10 * 2^16 = 655,360 fits, 2^17 does not.
        let many = CmaesParams {
            max_restarts: 30,
            ..CmaesParams::default()
        };
        many.check(10).unwrap();
        assert_eq!(many.restart_limit(10), 16);
        assert!(many.restart_population(10, 16) <= MAX_POPULATION);
        assert!(many.restart_population(10, 17) > MAX_POPULATION);
        // Below the limit max_restarts holds; without IPOP there are none.
        assert_eq!(CmaesParams::default().restart_limit(10), 9);
        let none = CmaesParams {
            restarts: Restarts::None,
            ..many
        };
        assert_eq!(none.restart_limit(10), 0);
        // Every genome size: 100 genes (lambda 17), 1000 (24), a million (45).
        for (n, limit) in [(100, 15), (1000, 15), (1_000_000, 14)] {
            many.check(n).unwrap();
            assert_eq!(many.restart_limit(n), limit, "{n} genes");
        }
        let slow = CmaesParams {
            max_restarts: u32::MAX,
            population_factor: 1.000_001,
            ..CmaesParams::default()
        };
        let r = slow.restart_limit(10);
        assert!(slow.restart_population(10, r) <= MAX_POPULATION);
        assert!(slow.restart_population(10, r + 1) > MAX_POPULATION);
    }

    #[test]
    fn serde_defaults_kebab_case_and_unknown_keys() {
        let p: CmaesParams =
            serde_json::from_str(r#"{"population": 20, "restarts": "none", "sigma": 0.1}"#)
                .unwrap();
        assert_eq!(p.population, Some(20));
        assert_eq!(p.restarts, Restarts::None);
        assert_eq!(p.sigma, 0.1);
        assert_eq!(p.max_restarts, 9);
        let e = serde_json::from_str::<CmaesParams>(r#"{"popsize": 20}"#).unwrap_err();
        assert!(e.to_string().contains("popsize"), "{e}");
        let e = serde_json::from_str::<CmaesParams>(r#"{"restarts": "bipop"}"#).unwrap_err();
        assert!(e.to_string().contains("bipop"), "{e}");
        let back: CmaesParams = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
    }
}
