//! Exploration: visit as many distinct cells of a square grid over the arena as possible.
//!
//! The fitness is the number of distinct cells the robot's centre has visited divided by the
//! number of reachable cells (those whose centre lies in free space at least a body radius from
//! every edge). Success is the same coverage fraction.

use super::exploration_grid::{Grid, MAX_GRID_TESTS, exploration_grid};
use crate::task::{Score, Task, TaskContext, TaskKindConfig, TrialScorer, own_keys};
use ares_sim::scenario::Problem;
use ares_sim::scenario::quote::number;
use ares_sim::{Pose, World};
use serde::{Deserialize, Serialize};

/// `kind = "exploration"`: the side of the grid's cells.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExplorationConfig {
    /// Side of the grid cells (m). Default 0.2; > 0, giving at most 10 000 000 cells.
    pub cell_size: f64,
}

impl Default for ExplorationConfig {
    fn default() -> Self {
        Self { cell_size: 0.2 }
    }
}

impl TaskKindConfig for ExplorationConfig {
    const KIND: &'static str = "exploration";
    const KEYS: &'static [&'static str] = &["cell_size"];

    fn check(self, context: &TaskContext<'_>) -> Result<Box<dyn Task>, Problem> {
        let arena = &context.world.arena;
        let cell = self.cell_size;
        let (lo, hi) = arena.bounds().unwrap_or_default();
        let cells = ((hi.x - lo.x) / cell).ceil() * ((hi.y - lo.y) / cell).ceil();
        if !(cell.is_finite() && cell > 0.0 && cells.is_finite() && cells <= 1e7) {
            return Err(Problem::new(
                "task.cell_size",
                format!(
                    "{} is out of range: allowed are sizes > 0 giving at most 10 000 000 cells over the arena",
                    number(cell)
                ),
            ));
        }
        let radius = context.world.robot.body.radius;
        let grid = exploration_grid(arena, cell, radius).ok_or_else(|| {
            Problem::new(
                "task.cell_size",
                format!(
                    "{} m is too fine for this arena: finding the reachable cells among its {} edges \
                     would take more than {MAX_GRID_TESTS} cell-edge tests; give a larger cell_size \
                     or an arena of fewer vertices",
                    number(cell),
                    arena.edges().len()
                ),
            )
        })?;
        Ok(Box::new(ExplorationTask { config: self, grid }))
    }
}

/// The checked exploration task, with its grid of reachable cells (found once).
#[derive(Clone, Copy, Debug)]
pub struct ExplorationTask {
    config: ExplorationConfig,
    /// The grid over the arena.
    pub grid: Grid,
}

impl Task for ExplorationTask {
    fn kind(&self) -> &'static str {
        ExplorationConfig::KIND
    }

    fn keys(&self) -> toml::Table {
        own_keys(&self.config)
    }

    fn scorer(&self, _start: Pose) -> Box<dyn TrialScorer> {
        let g = self.grid;
        let cell = self.config.cell_size;
        Box::new(Exploration::new(
            g.origin,
            cell,
            g.columns,
            g.rows,
            g.reachable,
        ))
    }
}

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

impl TrialScorer for Exploration {
    fn observe(&mut self, world: &World) {
        Exploration::observe(self, world);
    }

    fn finish(&self, full_steps: u64, _steps: u64, _collided: bool) -> Score {
        let coverage = self.coverage();
        Score {
            total: coverage * full_steps.max(1) as f64,
            success: coverage,
        }
    }
}
