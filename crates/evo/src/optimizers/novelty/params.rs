//! The `[optimizer]` keys of `novelty-search` ([`NoveltyParams`]) and their checks.

use serde::{Deserialize, Serialize};

use crate::optimizers::map_elites::{MAX_BATCH, check_count, check_offset, invalid};
use crate::{Crossover, DescriptorSpace, EvoError, GaParams, MutationKind, Selection};

/// How behaviours enter the novelty archive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArchivePolicy {
    /// Lehman and Stanley (2011): an individual whose novelty exceeds the threshold enters;
    /// the threshold adapts (see [`NoveltyParams`]).
    #[default]
    Threshold,
    /// Each individual enters with probability `archive_probability`, whatever its novelty
    /// (Gomes et al. 2015's random archive).
    Probability,
}

/// `[optimizer]` with `kind = "novelty-search"`: novelty search (Lehman and Stanley 2011)
/// through the GA's selection, crossover and mutation, selecting on novelty instead of
/// fitness. The GA keys mean what they mean for `kind = "ga"` (with novelty in place of
/// fitness); every key has a default; unknown keys are refused.
///
/// Novelty is the mean Euclidean distance to the `k` nearest behaviours among the rest of the
/// generation and the archive, in the descriptor space normalised to \[0, 1\] per dimension.
/// With `archive = "threshold"`, after each generation the individuals whose novelty exceeds
/// the threshold (initially `threshold`) enter the archive, in order; then, as in Lehman and
/// Stanley's code (per generation where theirs counts per 2 500 evaluations), the threshold is
/// multiplied by `threshold_raise` (1.2) if more than `threshold_crowd` (4) entered, and by
/// `threshold_lower` (0.95) once `threshold_stale` (10) generations in a row added none (the
/// count then starts again); it never falls below `threshold_min`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NoveltyParams {
    /// Individuals per generation. Default 100; from 2 to 1 000 000.
    pub population: usize,
    /// Generations of a full run (the executor's budget). Default 100; at least 1.
    pub generations: u64,
    /// Evaluations of a full run (the executor's budget; 0: no limit). Default 0.
    pub evaluations: u64,
    /// Robot-steps of a full run, re-tests and measurements included (the executor's
    /// budget of equal compute; 0: no limit). Default 0.
    #[serde(skip_serializing_if = "crate::any::is_zero")]
    pub robot_steps: u64,
    /// Nearest behaviours novelty averages over. Default 15; from 1 to 1 000.
    pub k: usize,
    /// How behaviours enter the archive. Default `threshold`.
    pub archive: ArchivePolicy,
    /// The initial novelty threshold (normalised units). Default 0.03; finite, above 0.
    pub threshold: f64,
    /// The threshold's floor. Default 1e-6; finite, above 0, at most `threshold`.
    pub threshold_min: f64,
    /// Factor raising the threshold after a crowded generation. Default 1.2; finite, >= 1.
    pub threshold_raise: f64,
    /// Factor lowering it after stale generations. Default 0.95; in (0, 1].
    pub threshold_lower: f64,
    /// More entries than this in a generation raise the threshold. Default 4.
    pub threshold_crowd: usize,
    /// This many generations in a row without entries lower it. Default 10; at least 1.
    pub threshold_stale: u64,
    /// The probability of entering with `archive = "probability"`. Default 0.01; in \[0, 1\].
    pub archive_probability: f64,
    /// As `ga`'s `selection`. Default `tournament`.
    pub selection: Selection,
    /// As `ga`'s `tournament_size`. Default 3.
    pub tournament_size: usize,
    /// As `ga`'s `tournament_probability`. Default 1.
    pub tournament_probability: f64,
    /// As `ga`'s `crossover`. Default `uniform`.
    pub crossover: Crossover,
    /// As `ga`'s `crossover_probability`. Default 0.8.
    pub crossover_probability: f64,
    /// As `ga`'s `mutation`. Default `creep` (not `ga`'s `multi-scale`).
    pub mutation: MutationKind,
    /// As `ga`'s `mutation_probability`. Default 1 / genome length.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mutation_probability: Option<f64>,
    /// As `ga`'s `creep_width`. Default 0.05 (not `ga`'s 0.1).
    pub creep_width: f64,
    /// The most novel individuals copied unchanged into the next generation. Default 1.
    pub elites: usize,
    /// The offset of the QD-score of the archive (`qd_score` in the fitness log). Default 0.
    pub qd_offset: f64,
}

impl Default for NoveltyParams {
    fn default() -> Self {
        let ga = GaParams::default();
        Self {
            population: ga.population,
            generations: ga.generations,
            evaluations: ga.evaluations,
            robot_steps: ga.robot_steps,
            k: 15,
            archive: ArchivePolicy::Threshold,
            threshold: 0.03,
            threshold_min: 1e-6,
            threshold_raise: 1.2,
            threshold_lower: 0.95,
            threshold_crowd: 4,
            threshold_stale: 10,
            archive_probability: 0.01,
            selection: ga.selection,
            tournament_size: ga.tournament_size,
            tournament_probability: ga.tournament_probability,
            crossover: ga.crossover,
            crossover_probability: ga.crossover_probability,
            // Plain creep of width 0.05: the GA's defaults before they were re-chosen on test
            // functions by fitness (`bench/optimizers/README.md`), kept for novelty, which
            // that measurement did not cover.
            mutation: MutationKind::Creep,
            mutation_probability: ga.mutation_probability,
            creep_width: 0.05,
            elites: ga.elites,
            qd_offset: 0.0,
        }
    }
}

impl NoveltyParams {
    /// The GA that breeds on novelty.
    pub fn ga(&self) -> GaParams {
        GaParams {
            population: self.population,
            generations: self.generations,
            evaluations: self.evaluations,
            robot_steps: self.robot_steps,
            selection: self.selection,
            tournament_size: self.tournament_size,
            tournament_probability: self.tournament_probability,
            crossover: self.crossover,
            crossover_probability: self.crossover_probability,
            mutation: self.mutation,
            mutation_probability: self.mutation_probability,
            creep_width: self.creep_width,
            elites: self.elites,
        }
    }

    /// Checks every key; the error names the key, the value and what is allowed.
    pub fn check(&self) -> Result<(), EvoError> {
        check_count("optimizer.population", self.population, 2, MAX_BATCH)?;
        self.ga().check()?;
        check_count("optimizer.k", self.k, 1, 1000)?;
        let t = self.threshold;
        if !(t.is_finite() && t > 0.0) {
            return Err(invalid(
                "optimizer.threshold",
                t,
                "must be a finite number above 0",
            ));
        }
        let m = self.threshold_min;
        if !(m.is_finite() && m > 0.0 && m <= t) {
            return Err(invalid(
                "optimizer.threshold_min",
                m,
                format!("must be a finite number above 0, at most threshold ({t})"),
            ));
        }
        let r = self.threshold_raise;
        if !(r.is_finite() && r >= 1.0) {
            return Err(invalid(
                "optimizer.threshold_raise",
                r,
                "must be a finite number, at least 1",
            ));
        }
        let l = self.threshold_lower;
        if !(l > 0.0 && l <= 1.0) {
            return Err(invalid(
                "optimizer.threshold_lower",
                l,
                "must be above 0 and at most 1",
            ));
        }
        if self.threshold_stale < 1 {
            return Err(invalid(
                "optimizer.threshold_stale",
                0,
                "must be at least 1",
            ));
        }
        let p = self.archive_probability;
        if !(0.0..=1.0).contains(&p) {
            return Err(invalid(
                "optimizer.archive_probability",
                p,
                "must be a probability, a number from 0 to 1",
            ));
        }
        check_offset(self.qd_offset)
    }

    /// [`NoveltyParams::check`] and the descriptor space.
    pub fn check_described(&self, space: &DescriptorSpace) -> Result<(), EvoError> {
        self.check()?;
        space.check_for("novelty-search")
    }
}
