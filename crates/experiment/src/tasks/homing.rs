//! Homing (phototaxis): approach a light.
//!
//! Per step the term is `max(0, 1 - d / d0)`, with `d` the distance from the robot's centre to
//! the light and `d0` that distance at the start; the fitness is its mean over the trial's full
//! length. Success is 1 if the robot came within the success radius of the light, else 0.

use crate::task::{Score, Task, TaskContext, TaskKindConfig, TrialScorer, own_keys};
use ares_sim::scenario::Problem;
use ares_sim::scenario::quote::number;
use ares_sim::{Pose, Vec2, World};
use serde::{Deserialize, Serialize};

/// `kind = "homing"`: which light, and how near counts as reaching it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HomingConfig {
    /// Index of the light to approach (0-based, in `arena.lights`). Default 0.
    pub light: usize,
    /// A trial succeeds if the robot comes this close to the light (m). Default 0.2; > 0.
    pub success_radius: f64,
}

impl Default for HomingConfig {
    fn default() -> Self {
        Self {
            light: 0,
            success_radius: 0.2,
        }
    }
}

impl TaskKindConfig for HomingConfig {
    const KIND: &'static str = "homing";
    const KEYS: &'static [&'static str] = &["light", "success_radius"];

    fn check(self, context: &TaskContext<'_>) -> Result<Box<dyn Task>, Problem> {
        let lights = context.world.arena.lights();
        let Some(light) = lights.get(self.light) else {
            return Err(Problem::new(
                "task.light",
                format!(
                    "light {} does not exist: the arena has {} light(s) (arena.lights); homing needs one",
                    self.light,
                    lights.len()
                ),
            ));
        };
        if !(self.success_radius.is_finite() && self.success_radius > 0.0) {
            return Err(Problem::new(
                "task.success_radius",
                format!(
                    "{} is out of range: allowed are finite numbers > 0",
                    number(self.success_radius)
                ),
            ));
        }
        Ok(Box::new(HomingTask {
            config: self,
            light: Vec2::new(light.x, light.y),
        }))
    }
}

/// The checked homing task.
#[derive(Clone, Copy, Debug)]
pub struct HomingTask {
    config: HomingConfig,
    light: Vec2,
}

impl Task for HomingTask {
    fn kind(&self) -> &'static str {
        HomingConfig::KIND
    }

    fn keys(&self) -> toml::Table {
        own_keys(&self.config)
    }

    fn scorer(&self, start: Pose) -> Box<dyn TrialScorer> {
        let start = Vec2::new(start.x, start.y);
        Box::new(Homing::new(self.light, start, self.config.success_radius))
    }
}

/// Accumulates the homing fitness.
#[derive(Clone, Debug)]
pub struct Homing {
    light: Vec2,
    start_distance: f64,
    success_radius: f64,
    closest: f64,
    /// Sum of the per-step terms so far.
    pub total: f64,
}

impl Homing {
    /// A scorer for a robot starting at `start`, homing on `light`.
    pub fn new(light: Vec2, start: Vec2, success_radius: f64) -> Self {
        let d0 = distance(light, start);
        Self {
            light,
            start_distance: d0.max(1e-9),
            success_radius,
            closest: d0,
            total: 0.0,
        }
    }

    /// Adds the term of the step just taken.
    pub fn observe(&mut self, world: &World) {
        let p = world.state().pose;
        let d = distance(self.light, Vec2::new(p.x, p.y));
        self.closest = self.closest.min(d);
        self.total += (1.0 - d / self.start_distance).max(0.0);
    }

    /// 1 if the robot reached the light, else 0.
    pub fn success(&self) -> f64 {
        if self.closest <= self.success_radius {
            1.0
        } else {
            0.0
        }
    }
}

impl TrialScorer for Homing {
    fn observe(&mut self, world: &World) {
        Homing::observe(self, world);
    }

    fn finish(&self, _full_steps: u64, _steps: u64, _collided: bool) -> Score {
        Score {
            total: self.total,
            success: self.success(),
        }
    }
}

fn distance(a: Vec2, b: Vec2) -> f64 {
    (a - b).norm_sq().sqrt()
}
