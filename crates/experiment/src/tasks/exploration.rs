//! Exploration: visit as many distinct cells of a square grid over the arena as possible.
//!
//! The fitness is the number of distinct cells the robot's centre has visited divided by the
//! number of reachable cells (those whose centre lies in free space at least a body radius from
//! every edge). Success is the same coverage fraction.

use ares_sim::World;

/// The grid over the arena and the cells visited in this trial.
#[derive(Clone, Debug)]
pub struct Exploration {
    origin: (f64, f64),
    cell: f64,
    columns: usize,
    rows: usize,
    reachable: usize,
    visited: Vec<bool>,
    count: usize,
}

impl Exploration {
    /// A grid of `cell`-sized squares from `origin` over `columns` x `rows` cells, of which
    /// `reachable` can be reached.
    pub fn new(
        origin: (f64, f64),
        cell: f64,
        columns: usize,
        rows: usize,
        reachable: usize,
    ) -> Self {
        Self {
            origin,
            cell,
            columns,
            rows,
            reachable: reachable.max(1),
            visited: vec![false; columns * rows],
            count: 0,
        }
    }

    /// Marks the robot's current cell.
    pub fn observe(&mut self, world: &World) {
        let p = world.state().pose;
        let cx = ((p.x - self.origin.0) / self.cell).floor();
        let cy = ((p.y - self.origin.1) / self.cell).floor();
        if cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.columns && (cy as usize) < self.rows {
            let i = cy as usize * self.columns + cx as usize;
            if !self.visited[i] {
                self.visited[i] = true;
                self.count += 1;
            }
        }
    }

    /// Fraction of the reachable cells visited, in [0, 1].
    pub fn coverage(&self) -> f64 {
        (self.count as f64 / self.reachable as f64).min(1.0)
    }
}
