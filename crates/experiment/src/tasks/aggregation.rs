//! Aggregation: a team gathers in one cluster.
//!
//! With `p_i` the robots' centres, `c` their centroid and `r` the body radius, the team's
//! spread is `d = mean_i |p_i - c|`. However they crowd, `N` bodies cannot come closer than
//! packed together, so the spread is measured down to a floor: that of the bodies packed
//! hexagonally into one disc, `d* = (2/3) r sqrt(N / eta)`, `eta = pi / (2 sqrt 3)` (the mean
//! distance to the centre of a uniform disc of area `N pi r^2 / eta`; for two touching robots
//! `d*` is 0.99 r against their true 1 r, for seven 1.85 r against 1.71 r). Per step the term is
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

use super::neighbours::Neighbours;
use ares_sim::{Vec2, World};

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

/// The floor `d*`: the spread of `robots` bodies of radius `radius` packed hexagonally (m).
pub fn packed_spread(robots: usize, radius: f64) -> f64 {
    let eta = std::f64::consts::PI / (2.0 * 3f64.sqrt());
    2.0 / 3.0 * radius * (robots as f64 / eta).sqrt()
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
