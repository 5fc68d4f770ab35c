//! Summaries of a set of trials.

use ares_experiment::TrialOutcome;
use serde::{Deserialize, Serialize};

/// The fitness, collision and success statistics of a set of trials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Trials.
    pub trials: u64,
    /// Mean fitness.
    pub mean: f64,
    /// Sample standard deviation of the fitness (0 for one trial).
    pub std: f64,
    /// 95% confidence interval of the mean fitness (Student's t).
    pub ci95: [f64; 2],
    /// Lowest fitness.
    pub min: f64,
    /// Highest fitness.
    pub max: f64,
    /// Share of trials with a collision.
    pub collision_rate: f64,
    /// Mean of the task's own success measure.
    pub success: f64,
    /// Share of trials whose success measure is 1: a complete success (for aggregation, the
    /// whole team in one cluster; for obstacle avoidance, a trial without a collision).
    /// Files written before it existed read as 0.
    #[serde(default)]
    pub complete: f64,
}

/// The two-sided 97.5% quantile of Student's t with `df` degrees of freedom.
fn t975(df: u64) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::INFINITY,
        1..=30 => TABLE[df as usize - 1],
        31..=60 => 2.000 + (60 - df) as f64 * (0.042 / 30.0),
        61..=120 => 1.980 + (120 - df) as f64 * (0.020 / 60.0),
        _ => 1.960,
    }
}

impl Summary {
    /// Summarises `outcomes` (in order; sums are taken sequentially, so the result does not
    /// depend on how the trials were scheduled).
    pub fn of(outcomes: &[TrialOutcome]) -> Self {
        let n = outcomes.len() as u64;
        let nf = n.max(1) as f64;
        let mean = outcomes.iter().map(|o| o.fitness).sum::<f64>() / nf;
        let var = if n > 1 {
            outcomes
                .iter()
                .map(|o| (o.fitness - mean).powi(2))
                .sum::<f64>()
                / (nf - 1.0)
        } else {
            0.0
        };
        let std = var.sqrt();
        let half = if n > 1 {
            t975(n - 1) * std / nf.sqrt()
        } else {
            0.0
        };
        Self {
            trials: n,
            mean,
            std,
            ci95: [mean - half, mean + half],
            min: outcomes
                .iter()
                .map(|o| o.fitness)
                .fold(f64::INFINITY, f64::min),
            max: outcomes
                .iter()
                .map(|o| o.fitness)
                .fold(f64::NEG_INFINITY, f64::max),
            collision_rate: outcomes.iter().filter(|o| o.collided).count() as f64 / nf,
            success: outcomes.iter().map(|o| o.success).sum::<f64>() / nf,
            complete: outcomes.iter().filter(|o| o.success >= 1.0).count() as f64 / nf,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(fitness: f64, collided: bool) -> TrialOutcome {
        TrialOutcome {
            fitness,
            success: if collided { 0.0 } else { 1.0 },
            collided,
            steps: 10,
        }
    }

    #[test]
    fn summary_of_known_values() {
        let s = Summary::of(&[trial(1.0, false), trial(2.0, true), trial(3.0, false)]);
        assert_eq!(s.mean, 2.0);
        assert_eq!(s.std, 1.0);
        let half = 4.303 / 3f64.sqrt();
        assert!((s.ci95[0] - (2.0 - half)).abs() < 1e-12);
        assert_eq!((s.min, s.max), (1.0, 3.0));
        assert!((s.collision_rate - 1.0 / 3.0).abs() < 1e-15);
        assert!((s.success - 2.0 / 3.0).abs() < 1e-15);
        assert!((s.complete - 2.0 / 3.0).abs() < 1e-15);
        let partial = TrialOutcome {
            success: 0.9,
            ..trial(1.0, false)
        };
        assert_eq!(Summary::of(&[partial, trial(1.0, false)]).complete, 0.5);
    }
}
