//! Aggregation: a team gathers in one cluster.
//!
//! With `p_i` the robots' centres, `c` their centroid and `r` the body radius, the team's
//! spread is `d = mean_i |p_i - c|`. However they crowd, `N` bodies cannot come closer than
//! packed together, so the spread is measured down to a floor: about that of the bodies packed
//! hexagonally into one disc, `d* = r max(1, (2/3) sqrt(N / eta))`, `eta = pi / (2 sqrt 3)`
//! (the mean distance to the centre of a uniform disc of area `N pi r^2 / eta`, and at least
//! `r`, the spread of two touching robots; for three touching robots `d*` is 1.21 r against
//! their 1.15 r, for seven 1.85 r against 1.71 r, so a packed team reaches it). Per step the
//! term is
//!
//! `1 - max(0, d - d*) / max(d0 - d*, r)`, clamped to [0, 1],
//!
//! with `d0` the spread at the start: 0 for a team as spread as it started, 1 for one packed
//! together. A tight cluster already scores 1, so pushing into one another gains nothing (and
//! a robot that pushes is sent back, or halted, by the collision rule). The fitness is the
//! term's mean over the trial's full length.
//!
//! Success is the fraction of the robots in the largest cluster at the end, clusters by single
//! linkage: two robots whose bodies are at most `cluster_gap` apart (rim to rim) are in one.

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

/// `kind = "aggregation"`: how near counts as one cluster.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AggregationConfig {
    /// Two robots whose bodies are at most this far apart (rim to rim, m) are in one
    /// cluster. Default: one body diameter; 0 to 1e6.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cluster_gap: Option<f64>,
}

impl TaskKindConfig for AggregationConfig {
    const KIND: &'static str = "aggregation";
    const KEYS: &'static [&'static str] = &["cluster_gap"];
    const TEAM: bool = true;

    fn check(mut self, context: &TaskContext<'_>) -> Result<Box<dyn Task>, Problem> {
        if let Some(g) = self.cluster_gap
            && !(g.is_finite() && (0.0..=1e6).contains(&g))
        {
            return Err(Problem::new(
                "task.cluster_gap",
                format!(
                    "{} is out of range: allowed are finite numbers from 0 to 1e6 (m)",
                    number(g)
                ),
            ));
        }
        let diameter = 2.0 * context.world.robot.body.radius;
        self.cluster_gap.get_or_insert(diameter);
        Ok(Box::new(AggregationTask {
            config: self,
            lone: ObstacleAvoidance::new(context.max_speed, context.world.robot.ir_sensors.len()),
        }))
    }
}

/// The checked aggregation task.
#[derive(Clone, Debug)]
pub struct AggregationTask {
    config: AggregationConfig,
    lone: ObstacleAvoidance,
}

impl Task for AggregationTask {
    fn kind(&self) -> &'static str {
        AggregationConfig::KIND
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
        let gap = self.config.cluster_gap.unwrap_or(0.0);
        Some(Box::new(Aggregation::new(team.robots, low, high, gap)))
    }
}

impl TeamTrialScorer for Aggregation {
    fn observe(&mut self, robots: &[World]) {
        Aggregation::observe(self, robots);
    }

    fn finish(&mut self, robots: &[World]) -> Score {
        Score {
            total: self.total,
            success: self.largest_cluster(robots),
        }
    }
}

/// Accumulates the aggregation fitness of a team.
#[derive(Clone, Debug)]
pub struct Aggregation {
    radius: f64,
    /// The spread of bodies packed together (m).
    floor: f64,
    /// The spread counted as no aggregation at all, less the floor (m).
    span: f64,
    neighbours: Neighbours,
    /// Sum of the per-step terms so far.
    pub total: f64,
}

/// The spread `d` of the robots: their mean distance to their centroid (m).
pub fn spread(centres: impl ExactSizeIterator<Item = Vec2> + Clone) -> f64 {
    let n = centres.len().max(1) as f64;
    let sum = centres.clone().fold(Vec2::new(0.0, 0.0), |s, p| s + p);
    let centroid = sum * (1.0 / n);
    centres
        .map(|p| (p - centroid).norm_sq().sqrt())
        .sum::<f64>()
        / n
}

/// The floor `d*`: about the spread of `robots` bodies of radius `radius` packed hexagonally,
/// and at least `radius` (m).
pub fn packed_spread(robots: usize, radius: f64) -> f64 {
    let eta = std::f64::consts::PI / (2.0 * 3f64.sqrt());
    radius * (2.0 / 3.0 * (robots as f64 / eta).sqrt()).max(1.0)
}

impl Aggregation {
    /// A scorer for the team as it stands at the start (`robots`, reset to their start
    /// poses), in the box from `low` to `high`, with clusters linked across gaps of at most
    /// `cluster_gap` (m).
    pub fn new(robots: &[World], low: Vec2, high: Vec2, cluster_gap: f64) -> Self {
        let radius = robots.first().map_or(0.0, |w| w.robot().body.radius);
        let floor = packed_spread(robots.len(), radius);
        let start = spread(robots.iter().map(centre));
        Self {
            radius,
            floor,
            span: (start - floor).max(radius).max(f64::MIN_POSITIVE),
            neighbours: Neighbours::new(low, high, 2.0 * radius + cluster_gap, robots.len()),
            total: 0.0,
        }
    }

    /// The term of the team standing as `robots` do.
    pub fn term(&self, robots: &[World]) -> f64 {
        let d = spread(robots.iter().map(centre));
        let term = 1.0 - (d - self.floor).max(0.0) / self.span;
        if term.is_finite() {
            term.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Adds the term of the step just taken.
    pub fn observe(&mut self, robots: &[World]) {
        self.total += self.term(robots);
    }

    /// The fraction of the robots in the largest cluster, standing as `robots` do.
    pub fn largest_cluster(&mut self, robots: &[World]) -> f64 {
        self.neighbours.update(robots);
        let n = robots.len();
        let mut parent: Vec<usize> = (0..n).collect();
        for i in 0..n {
            for (j, _) in self.neighbours.near(i) {
                if j > i {
                    let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                    parent[a.max(b)] = a.min(b);
                }
            }
        }
        let mut size = vec![0usize; n];
        for i in 0..n {
            size[root(&mut parent, i)] += 1;
        }
        let largest = size.into_iter().max().unwrap_or(0);
        largest as f64 / n.max(1) as f64
    }

    /// The body radius the scorer measures with (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

/// The root of `i`'s cluster, halving the path on the way.
fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

fn centre(w: &World) -> Vec2 {
    w.body_disc().centre
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tasks::neighbours::worlds_at;

    fn scorer(start: &[(f64, f64)], gap: f64) -> Aggregation {
        let worlds = worlds_at(start, 0.2);
        Aggregation::new(&worlds, Vec2::new(-5.0, -5.0), Vec2::new(5.0, 5.0), gap)
    }

    #[test]
    fn spread_is_the_mean_distance_to_the_centroid() {
        let square = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];
        let d = spread(square.iter().map(|&(x, y)| Vec2::new(x, y)));
        assert!((d - 2f64.sqrt()).abs() < 1e-12, "{d}");
        // Two robots 3 m apart: 1.5 m each from their midpoint, however unevenly it lies.
        let d = spread([Vec2::new(4.0, 0.0), Vec2::new(4.0, 3.0)].into_iter());
        assert!((d - 1.5).abs() < 1e-12, "{d}");
    }

    #[test]
    fn the_floor_is_a_radius_for_two_and_the_hexagonal_packing_beyond() {
        assert_eq!(packed_spread(2, 0.2), 0.2);
        // (2/3) sqrt(7 / 0.9069) = 1.8522 radii.
        assert!((packed_spread(7, 1.0) - 1.852_158).abs() < 1e-6);
        assert!((packed_spread(100, 1.0) - 7.000_501).abs() < 1e-6);
    }

    #[test]
    fn two_robots_score_by_how_much_of_the_way_to_touching_they_closed() {
        // Start 2 m apart: d0 = 1, floor 0.2, span 0.8.
        let s = scorer(&[(0.0, 0.0), (2.0, 0.0)], 0.4);
        assert_eq!(s.term(&worlds_at(&[(0.0, 0.0), (2.0, 0.0)], 0.2)), 0.0);
        // 1 m apart: d = 0.5, term 1 - 0.3 / 0.8.
        let t = s.term(&worlds_at(&[(0.5, 0.0), (1.5, 0.0)], 0.2));
        assert!((t - 0.625).abs() < 1e-12, "{t}");
        // Touching (0.4 m between centres) scores 1, and so does overlapping: no gain.
        assert_eq!(s.term(&worlds_at(&[(0.8, 0.0), (1.2, 0.0)], 0.2)), 1.0);
        assert_eq!(s.term(&worlds_at(&[(0.9, 0.0), (1.1, 0.0)], 0.2)), 1.0);
        // Farther apart than at the start: 0, not negative.
        assert_eq!(s.term(&worlds_at(&[(-1.0, 0.0), (3.0, 0.0)], 0.2)), 0.0);
    }

    #[test]
    fn a_team_that_starts_packed_scores_by_a_radius_of_spread() {
        // d0 = 0.25 is within a radius of the floor 0.2: the span is the radius.
        let s = scorer(&[(0.0, 0.0), (0.5, 0.0)], 0.4);
        let t = s.term(&worlds_at(&[(0.0, 0.0), (0.5, 0.0)], 0.2));
        assert!((t - 0.75).abs() < 1e-12, "{t}");
    }

    #[test]
    fn the_largest_cluster_links_robots_through_gaps_up_to_cluster_gap() {
        // Three in a chain with 0.15 m gaps (rim to rim: 0.55 m between centres, radius 0.2),
        // the first and last 0.7 m apart, and one far away.
        let team = [(0.0, 0.0), (0.55, 0.0), (1.1, 0.0), (4.0, 4.0)];
        let worlds = worlds_at(&team, 0.2);
        assert_eq!(scorer(&team, 0.15).largest_cluster(&worlds), 0.75);
        assert_eq!(scorer(&team, 0.1).largest_cluster(&worlds), 0.25);
        assert_eq!(scorer(&team, 5.0).largest_cluster(&worlds), 1.0);
    }
}
