//! [`GaParams`]: the parameters of the genetic algorithm, as written in an experiment file's
//! `[optimizer]` table (`kind = "ga"`), and their one [`check`](GaParams::check).

use serde::{Deserialize, Serialize};

use crate::EvoError;

/// GA parameters as written in an experiment file's `[optimizer]` table with `kind = "ga"`.
///
/// Every field has a default, so an empty table is valid; unknown keys are refused. Values are
/// unchecked until [`GaParams::check`] (which [`GeneticAlgorithm::new`](crate::GeneticAlgorithm::new)
/// calls).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaParams {
    /// Number of individuals per generation. Default 100; at least 2.
    pub population: usize,
    /// Number of generations of a full run (the executor's budget). Default 100; at least 1.
    pub generations: u64,
    /// Evaluations of a full run (the executor's budget; 0: no limit). Default 0.
    pub evaluations: u64,
    /// Robot-steps of a full run, re-tests and measurements included (the executor's
    /// budget of equal compute; 0: no limit). Default 0.
    #[serde(skip_serializing_if = "crate::any::is_zero")]
    pub robot_steps: u64,
    /// How parents are selected. Default [`Selection::Tournament`].
    pub selection: Selection,
    /// Number of distinct individuals in a tournament. Default 3; from 1 to `population`.
    pub tournament_size: usize,
    /// Probability that the best individual of a tournament wins it; otherwise one of the
    /// other contestants, chosen uniformly, wins. Default 1; in \[0, 1\].
    pub tournament_probability: f64,
    /// How two parents are recombined. Default [`Crossover::Uniform`].
    pub crossover: Crossover,
    /// Probability that a child is a crossover of two parents rather than a copy of the first
    /// one. Default 0.8; in \[0, 1\].
    pub crossover_probability: f64,
    /// How a gene is mutated. Default [`MutationKind::MultiScale`] (chosen by measurement on
    /// test functions at 10, 20 and 40 genes, `bench/optimizers/README.md`).
    pub mutation: MutationKind,
    /// Probability that each gene of a child mutates. Default `None`, meaning
    /// 1 / genome length; otherwise in \[0, 1\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mutation_probability: Option<f64>,
    /// Standard deviation of a creep mutation, relative to the width `hi - lo` of the gene's
    /// bounds; with `multi-scale`, the largest of its widths. Default 0.1; finite and above 0.
    pub creep_width: f64,
    /// Number of best individuals copied unchanged into the next generation. Default 1; below
    /// `population`.
    pub elites: usize,
}

/// How parents are selected.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Selection {
    /// Tournament selection: `tournament_size` distinct individuals drawn uniformly; the best
    /// wins with `tournament_probability`, else a uniformly chosen other contestant.
    #[default]
    Tournament,
    /// Fitness-proportional (roulette-wheel) selection. Fitnesses are shifted by the
    /// generation's minimum, so negative fitnesses work and the worst individual has no chance
    /// unless all fitnesses are equal (then the choice is uniform). Individuals scored
    /// `f64::MIN` (non-finite fitness) are never picked while any other can be.
    RouletteWheel,
}

/// How two parents are recombined into one child.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Crossover {
    /// The child takes the first parent's genes before a uniformly drawn cut point and the
    /// second parent's after it.
    SinglePoint,
    /// Each gene comes from either parent with probability 1/2.
    #[default]
    Uniform,
}

/// How a gene mutates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MutationKind {
    /// Add a normal deviate of standard deviation `creep_width * (hi - lo)`, then clamp to the
    /// gene's bounds.
    #[default]
    Creep,
    /// Draw the gene anew, uniformly within its bounds.
    Redraw,
    /// Creep at a scale drawn anew for each mutation: add a normal deviate of standard
    /// deviation `creep_width * 10^(-3u) * (hi - lo)`, `u` uniform in \[0, 1), then clamp to
    /// the gene's bounds. The width is log-uniform over the three decades below `creep_width`
    /// (three: `MULTI_SCALE_DECADES`), so one setting both explores and refines, as the Breeder
    /// GA's mutation does with its sixteen binary scales (Mühlenbein and
    /// Schlierkamp-Voosen 1993).
    MultiScale,
}

/// The decades below `creep_width` that a [`MutationKind::MultiScale`] width spans.
pub const MULTI_SCALE_DECADES: f64 = 3.0;

impl Default for GaParams {
    fn default() -> Self {
        Self {
            population: 100,
            generations: 100,
            evaluations: 0,
            robot_steps: 0,
            selection: Selection::Tournament,
            tournament_size: 3,
            tournament_probability: 1.0,
            crossover: Crossover::Uniform,
            crossover_probability: 0.8,
            mutation: MutationKind::MultiScale,
            mutation_probability: None,
            creep_width: 0.1,
            elites: 1,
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

fn probability(key: &'static str, p: f64) -> Result<(), EvoError> {
    if (0.0..=1.0).contains(&p) {
        Ok(())
    } else {
        Err(invalid(
            key,
            p,
            "must be a probability, a number from 0 to 1",
        ))
    }
}

impl GaParams {
    /// Checks every parameter; the error names the first bad key (`ga.population`, ...), its
    /// value and what is allowed.
    pub fn check(&self) -> Result<(), EvoError> {
        if self.population < 2 {
            return Err(invalid(
                "optimizer.population",
                self.population,
                "must be at least 2",
            ));
        }
        if self.generations < 1 {
            return Err(invalid(
                "optimizer.generations",
                self.generations,
                "must be at least 1",
            ));
        }
        if !(1..=self.population).contains(&self.tournament_size) {
            return Err(invalid(
                "optimizer.tournament_size",
                self.tournament_size,
                format!(
                    "must be from 1 to the population size ({})",
                    self.population
                ),
            ));
        }
        probability(
            "optimizer.tournament_probability",
            self.tournament_probability,
        )?;
        probability(
            "optimizer.crossover_probability",
            self.crossover_probability,
        )?;
        if let Some(p) = self.mutation_probability {
            probability("optimizer.mutation_probability", p)?;
        }
        if !(self.creep_width.is_finite() && self.creep_width > 0.0) {
            return Err(invalid(
                "optimizer.creep_width",
                self.creep_width,
                "must be a finite number above 0 (a fraction of each gene's range)",
            ));
        }
        if self.elites >= self.population {
            return Err(invalid(
                "optimizer.elites",
                self.elites,
                format!("must be below the population size ({})", self.population),
            ));
        }
        Ok(())
    }

    /// The per-gene mutation probability for genomes of `genome_len` genes: the configured one,
    /// or 1 / `genome_len` when none is set.
    pub fn mutation_probability_for(&self, genome_len: usize) -> f64 {
        self.mutation_probability
            .unwrap_or(1.0 / genome_len.max(1) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(params: GaParams, key: &str) -> String {
        let message = params.check().expect_err("should be refused").to_string();
        assert!(message.starts_with(key), "{message:?} should name {key}");
        message
    }

    #[test]
    fn defaults_are_valid_and_as_documented() {
        let p = GaParams::default();
        p.check().unwrap();
        assert_eq!(p.population, 100);
        assert_eq!(p.generations, 100);
        assert_eq!(p.tournament_size, 3);
        assert_eq!(p.tournament_probability, 1.0);
        assert_eq!(p.crossover, Crossover::Uniform);
        assert_eq!(p.crossover_probability, 0.8);
        assert_eq!(p.mutation_probability, None);
        assert_eq!(p.mutation_probability_for(8), 0.125);
        assert_eq!(p.mutation, MutationKind::MultiScale);
        assert_eq!(p.creep_width, 0.1);
        assert_eq!(p.elites, 1);
    }

    #[test]
    fn each_bad_parameter_is_refused_with_its_key() {
        let d = GaParams::default;
        let m = refused(
            GaParams {
                population: 1,
                ..d()
            },
            "optimizer.population",
        );
        assert!(m.contains("at least 2"), "{m}");
        refused(
            GaParams {
                generations: 0,
                ..d()
            },
            "optimizer.generations",
        );
        let m = refused(
            GaParams {
                population: 10,
                tournament_size: 11,
                ..d()
            },
            "optimizer.tournament_size",
        );
        assert!(m.contains("(10)"), "{m}");
        refused(
            GaParams {
                tournament_size: 0,
                ..d()
            },
            "optimizer.tournament_size",
        );
        for bad in [-0.1, 1.5, f64::NAN, f64::INFINITY] {
            let m = refused(
                GaParams {
                    tournament_probability: bad,
                    ..d()
                },
                "optimizer.tournament_probability",
            );
            assert!(m.contains("from 0 to 1"), "{m}");
            refused(
                GaParams {
                    crossover_probability: bad,
                    ..d()
                },
                "optimizer.crossover_probability",
            );
            refused(
                GaParams {
                    mutation_probability: Some(bad),
                    ..d()
                },
                "optimizer.mutation_probability",
            );
        }
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            refused(
                GaParams {
                    creep_width: bad,
                    ..d()
                },
                "optimizer.creep_width",
            );
        }
        let m = refused(
            GaParams {
                population: 5,
                elites: 5,
                ..d()
            },
            "optimizer.elites",
        );
        assert!(m.contains("below the population size (5)"), "{m}");
    }

    #[test]
    fn serde_defaults_kebab_case_and_unknown_keys() {
        let p: GaParams = serde_json::from_str(
            r#"{"population": 20, "selection": "roulette-wheel", "crossover": "uniform",
                "mutation": "redraw", "mutation_probability": 0.3}"#,
        )
        .unwrap();
        assert_eq!(p.population, 20);
        assert_eq!(p.selection, Selection::RouletteWheel);
        assert_eq!(p.crossover, Crossover::Uniform);
        assert_eq!(p.mutation, MutationKind::Redraw);
        assert_eq!(p.mutation_probability, Some(0.3));
        let m: GaParams = serde_json::from_str(r#"{"mutation": "multi-scale"}"#).unwrap();
        assert_eq!(m.mutation, MutationKind::MultiScale);
        assert_eq!(p.elites, 1);
        let e = serde_json::from_str::<GaParams>(r#"{"populaton": 20}"#).unwrap_err();
        assert!(e.to_string().contains("populaton"), "{e}");
        let back: GaParams = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
        assert_eq!(back, p);
    }
}
