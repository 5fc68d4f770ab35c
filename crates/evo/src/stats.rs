//! [`GenerationStats`]: the summary of one evaluated generation, a point of the fitness curve.

use serde::{Deserialize, Serialize};

use crate::QdStats;

/// Statistics of one evaluated generation.
///
/// `best`, `mean`, `median`, `min` and `std` are taken over the individuals whose fitness came
/// out finite; when none did, they are all `f64::MIN` and `std` is 0. Every field is finite,
/// so the statistics always serialise to JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationStats {
    /// The generation's index.
    pub generation: u64,
    /// Highest fitness.
    pub best: f64,
    /// Mean fitness.
    pub mean: f64,
    /// Median fitness (the mean of the two middle values for an even count).
    pub median: f64,
    /// Lowest fitness.
    pub min: f64,
    /// Population standard deviation of the fitness.
    pub std: f64,
    /// Total fitness evaluations of the run up to and including this generation.
    pub evaluations: u64,
    /// Wall time of evaluating this generation and summarising it, in seconds.
    pub seconds: f64,
    /// Individuals of this generation whose fitness came out NaN or infinite.
    #[serde(default)]
    pub non_finite: u64,
    /// The archive's figures after the generation (`archive_size`, `coverage`, `qd_score`,
    /// `qd_offset`), for the optimisers that keep an archive; not written otherwise, so the
    /// logs of other runs are as they always were.
    #[serde(flatten, default, skip_serializing_if = "Option::is_none")]
    pub qd: Option<QdStats>,
}

impl GenerationStats {
    /// Summarises the finite fitnesses `finite` of generation `generation`. Overflow-safe:
    /// the result is finite for any finite input.
    pub fn from_fitness(
        generation: u64,
        finite: &[f64],
        non_finite: u64,
        evaluations: u64,
        seconds: f64,
    ) -> Self {
        let mut stats = Self {
            generation,
            best: f64::MIN,
            mean: f64::MIN,
            median: f64::MIN,
            min: f64::MIN,
            std: 0.0,
            evaluations,
            seconds: if seconds.is_finite() { seconds } else { 0.0 },
            non_finite,
            qd: None,
        };
        if finite.is_empty() {
            return stats;
        }
        let mut sorted = finite.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        stats.min = sorted[0];
        stats.best = sorted[n - 1];
        stats.median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            sorted[n / 2 - 1] / 2.0 + sorted[n / 2] / 2.0
        };
        // Sum in order, in a scale where neither the sum nor the squares can overflow.
        let scale = stats.best.abs().max(stats.min.abs());
        if scale == 0.0 {
            stats.mean = 0.0;
            return stats;
        }
        let count = n as f64;
        let mean_scaled = finite.iter().map(|x| x / scale).sum::<f64>() / count;
        let var_scaled = finite
            .iter()
            .map(|x| (x / scale - mean_scaled).powi(2))
            .sum::<f64>()
            / count;
        stats.mean = (mean_scaled * scale).clamp(stats.min, stats.best);
        stats.std = (var_scaled.sqrt() * scale).min(f64::MAX);
        stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_of_known_values() {
        let s = GenerationStats::from_fitness(3, &[4.0, -2.0, 1.0, 5.0], 1, 40, 0.5);
        assert_eq!(s.generation, 3);
        assert_eq!(s.best, 5.0);
        assert_eq!(s.min, -2.0);
        assert_eq!(s.median, 2.5);
        assert!((s.mean - 2.0).abs() < 1e-12);
        // population variance: (4 + 16 + 1 + 9) / 4 = 7.5
        assert!((s.std - 7.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(s.non_finite, 1);
        assert_eq!(s.evaluations, 40);
    }

    #[test]
    fn extreme_values_stay_finite() {
        let s = GenerationStats::from_fitness(0, &[f64::MAX, f64::MIN, f64::MAX], 0, 3, 0.0);
        for v in [s.best, s.mean, s.median, s.min, s.std] {
            assert!(v.is_finite(), "{s:?}");
        }
        let none = GenerationStats::from_fitness(0, &[], 5, 5, f64::NAN);
        assert_eq!(none.best, f64::MIN);
        assert_eq!(none.std, 0.0);
        assert_eq!(none.seconds, 0.0);
        let zeros = GenerationStats::from_fitness(0, &[0.0, 0.0], 0, 2, 0.0);
        assert_eq!((zeros.mean, zeros.std), (0.0, 0.0));
    }
}
