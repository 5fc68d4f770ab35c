//! Dispersion: a team spreads out until every robot keeps a target gap to its nearest
//! neighbour.
//!
//! With `g_i` the free space between robot `i`'s body and its nearest neighbour's (rim to rim,
//! 0 when they touch) and `G` the task's `target_gap`, the per-step term is
//!
//! `mean_i min(1, g_i / G)`,
//!
//! in [0, 1]: 1 once no robot has a neighbour nearer than `G`, and a robot touching another
//! adds nothing, so colliding never pays. The fitness is the term's mean over the trial's full
//! length. Success is the fraction of robots whose nearest neighbour is at least `G` away at
//! the end.

use super::ObstacleAvoidance;
use super::neighbours::Neighbours;
use crate::task::{
    Score, Task, TaskContext, TaskKindConfig, TeamStart, TeamTrialScorer, TrialScorer, own_keys,
};
use ares_sim::Pose;
use ares_sim::scenario::Problem;
use ares_sim::scenario::quote::number;
use ares_sim::{Vec2, World};
use serde::{Deserialize, Serialize};

/// `kind = "dispersion"`: the gap each robot should keep.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DispersionConfig {
    /// The free space (rim to rim, m) each robot should keep to its nearest neighbour.
    /// Default: the robots' sensing range (the longest IR range, or two body diameters
    /// without IR sensors); above 0, at most 1e6.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_gap: Option<f64>,
}

impl TaskKindConfig for DispersionConfig {
    const KIND: &'static str = "dispersion";
    const KEYS: &'static [&'static str] = &["target_gap"];
    const TEAM: bool = true;

    fn check(mut self, context: &TaskContext<'_>) -> Result<Box<dyn Task>, Problem> {
        if let Some(g) = self.target_gap
            && !(g.is_finite() && g > 0.0 && g <= 1e6)
        {
            return Err(Problem::new(
                "task.target_gap",
                format!(
                    "{} is out of range: allowed are finite numbers above 0 and at most 1e6 (m)",
                    number(g)
                ),
            ));
        }
        let robot = &context.world.robot;
        let diameter = 2.0 * robot.body.radius;
        let ir = robot.ir_sensors.iter().map(|s| s.range).fold(0.0, f64::max);
        self.target_gap
            .get_or_insert(if ir > 0.0 { ir } else { 2.0 * diameter });
        Ok(Box::new(DispersionTask {
            config: self,
            lone: ObstacleAvoidance::new(context.max_speed, robot.ir_sensors.len()),
        }))
    }
}

/// The checked dispersion task.
#[derive(Clone, Debug)]
pub struct DispersionTask {
    config: DispersionConfig,
    lone: ObstacleAvoidance,
}

impl Task for DispersionTask {
    fn kind(&self) -> &'static str {
        DispersionConfig::KIND
    }

    fn keys(&self) -> toml::Table {
        own_keys(&self.config)
    }

    /// Never used: the check refuses a team task for a lone robot.
    fn scorer(&self, _start: Pose) -> Box<dyn TrialScorer> {
        Box::new(self.lone.clone())
    }

    fn team_scorer(&self, team: TeamStart<'_>) -> Option<Box<dyn TeamTrialScorer>> {
        let (low, high) = team.bounds;
        let radius = team.robots.first().map_or(0.0, |w| w.robot().body.radius);
        let gap = self.config.target_gap.unwrap_or(1.0);
        let scorer = Dispersion::new(team.robots.len(), radius, low, high, gap);
        Some(Box::new(scorer))
    }
}

impl TeamTrialScorer for Dispersion {
    fn observe(&mut self, robots: &[World]) {
        Dispersion::observe(self, robots);
    }

    fn finish(&mut self, robots: &[World]) -> Score {
        Score {
            total: self.total,
            success: self.dispersed(robots),
        }
    }
}

/// Accumulates the dispersion fitness of a team.
#[derive(Clone, Debug)]
pub struct Dispersion {
    target_gap: f64,
    neighbours: Neighbours,
    /// Sum of the per-step terms so far.
    pub total: f64,
}

impl Dispersion {
    /// A scorer for a team of `robots` robots of body radius `radius` in the box from `low` to
    /// `high`, aiming at gaps of `target_gap` (m, > 0).
    pub fn new(robots: usize, radius: f64, low: Vec2, high: Vec2, target_gap: f64) -> Self {
        Self {
            target_gap,
            neighbours: Neighbours::new(low, high, 2.0 * radius + target_gap, robots),
            total: 0.0,
        }
    }

    /// Each robot's gap to its nearest neighbour as a fraction of the target, at most 1, for
    /// the team standing as `robots` do; `each` gets them in robot order.
    fn fractions(&mut self, robots: &[World], mut each: impl FnMut(f64)) {
        self.neighbours.update(robots);
        let discs = self.neighbours.discs();
        for (i, me) in discs.iter().enumerate() {
            let nearest = self
                .neighbours
                .near(i)
                .map(|(j, d)| (d - me.radius - discs[j].radius).max(0.0))
                .fold(f64::INFINITY, f64::min);
            let f = (nearest / self.target_gap).min(1.0);
            each(if f.is_nan() { 0.0 } else { f });
        }
    }

    /// The term of the team standing as `robots` do.
    pub fn term(&mut self, robots: &[World]) -> f64 {
        let mut sum = 0.0;
        self.fractions(robots, |f| sum += f);
        sum / robots.len().max(1) as f64
    }

    /// Adds the term of the step just taken.
    pub fn observe(&mut self, robots: &[World]) {
        self.total += self.term(robots);
    }

    /// The fraction of the robots whose nearest neighbour is at least the target gap away.
    pub fn dispersed(&mut self, robots: &[World]) -> f64 {
        let mut count = 0usize;
        self.fractions(robots, |f| count += usize::from(f >= 1.0));
        count as f64 / robots.len().max(1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tasks::neighbours::worlds_at;

    fn scorer(robots: usize, gap: f64) -> Dispersion {
        Dispersion::new(robots, 0.1, Vec2::new(-2.0, -2.0), Vec2::new(2.0, 2.0), gap)
    }

    #[test]
    fn each_robot_scores_its_nearest_gap_over_the_target_up_to_one() {
        // Radius 0.1: A and B 0.3 m apart (gap 0.1, half the target), C 0.7 m from B (gap 0.5).
        let worlds = worlds_at(&[(0.0, 0.0), (0.3, 0.0), (1.0, 0.0)], 0.1);
        let mut s = scorer(3, 0.2);
        let t = s.term(&worlds);
        assert!((t - 2.0 / 3.0).abs() < 1e-12, "{t}");
        assert!((s.dispersed(&worlds) - 1.0 / 3.0).abs() < 1e-12);
        // A target of 0.05 m: everyone is far enough.
        let mut s = scorer(3, 0.05);
        assert_eq!(s.term(&worlds), 1.0);
        assert_eq!(s.dispersed(&worlds), 1.0);
    }

    #[test]
    fn touching_or_overlapping_robots_score_nothing() {
        let mut s = scorer(2, 0.2);
        assert_eq!(s.term(&worlds_at(&[(0.0, 0.0), (0.2, 0.0)], 0.1)), 0.0);
        assert_eq!(s.term(&worlds_at(&[(0.0, 0.0), (0.1, 0.0)], 0.1)), 0.0);
        assert_eq!(s.dispersed(&worlds_at(&[(0.0, 0.0), (0.1, 0.0)], 0.1)), 0.0);
    }

    #[test]
    fn the_term_accumulates_per_step() {
        let mut s = scorer(2, 0.2);
        s.observe(&worlds_at(&[(0.0, 0.0), (0.25, 0.0)], 0.1)); // gap 0.05: 0.25
        s.observe(&worlds_at(&[(0.0, 0.0), (1.0, 0.0)], 0.1)); // 1
        assert!((s.total - 1.25).abs() < 1e-12, "{}", s.total);
    }
}
