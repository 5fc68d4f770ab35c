//! Wall following: move while one IR sensor keeps a target reading.
//!
//! Per step the term is `S * max(0, 1 - |s - target| / min(target, 1 - target))`, with `S` the
//! speed term of [`super`] and `s` the watched sensor's reading (so a robot far from any wall,
//! reading 0, scores nothing); the fitness is its mean over the
//! trial's full length (a collision ends the trial). Success is the fraction of the trial's steps
//! in which the reading was within 0.1 of the target.

use super::speed_terms;
use crate::task::{Score, Task, TaskContext, TaskKindConfig, TrialScorer, own_keys};
use ares_sim::scenario::Problem;
use ares_sim::scenario::quote::number;
use ares_sim::{Pose, World};
use serde::{Deserialize, Serialize};

/// `kind = "wall-following"`: which IR sensor watches the wall, and the reading to keep.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WallFollowingConfig {
    /// The IR sensor (1-based, in declared order) that watches the wall. Default 2 (ARSim's
    /// right-hand sensor).
    pub sensor: usize,
    /// The reading to keep on that sensor. Default 0.3; 0 to 1.
    pub target: f64,
}

impl Default for WallFollowingConfig {
    fn default() -> Self {
        Self {
            sensor: 2,
            target: 0.3,
        }
    }
}

impl TaskKindConfig for WallFollowingConfig {
    const KIND: &'static str = "wall-following";
    const KEYS: &'static [&'static str] = &["sensor", "target"];

    fn check(self, context: &TaskContext<'_>) -> Result<Box<dyn Task>, Problem> {
        let ir_count = context.world.robot.ir_sensors.len();
        if !(1..=ir_count).contains(&self.sensor) {
            return Err(Problem::new(
                "task.sensor",
                format!(
                    "{} is out of range: allowed are IR sensor numbers from 1 to {ir_count}",
                    self.sensor
                ),
            ));
        }
        if !(0.0..=1.0).contains(&self.target) {
            return Err(Problem::new(
                "task.target",
                format!(
                    "{} is out of range: allowed are readings from 0 to 1",
                    number(self.target)
                ),
            ));
        }
        Ok(Box::new(WallFollowingTask {
            config: self,
            max_speed: context.max_speed,
        }))
    }
}

/// The checked wall-following task.
#[derive(Clone, Copy, Debug)]
pub struct WallFollowingTask {
    config: WallFollowingConfig,
    max_speed: f64,
}

impl Task for WallFollowingTask {
    fn kind(&self) -> &'static str {
        WallFollowingConfig::KIND
    }

    fn keys(&self) -> toml::Table {
        own_keys(&self.config)
    }

    fn scorer(&self, _start: Pose) -> Box<dyn TrialScorer> {
        let c = self.config;
        Box::new(WallFollowing::new(self.max_speed, c.sensor - 1, c.target))
    }
}

/// Accumulates the wall-following fitness.
#[derive(Clone, Debug)]
pub struct WallFollowing {
    max_speed: f64,
    sensor: usize,
    target: f64,
    /// Sum of the per-step terms so far.
    pub total: f64,
    /// Steps with the reading within 0.1 of the target.
    pub on_target: u64,
}

impl WallFollowing {
    /// A scorer watching input `sensor` (0-based) for the reading `target`.
    pub fn new(max_speed: f64, sensor: usize, target: f64) -> Self {
        Self {
            max_speed,
            sensor,
            target,
            total: 0.0,
            on_target: 0,
        }
    }

    /// Adds the term of the step just taken.
    pub fn observe(&mut self, world: &World) {
        let (speed, _) = speed_terms(world, self.max_speed);
        let s = world.readings().get(self.sensor).copied().unwrap_or(0.0);
        let error = (s - self.target).abs();
        let scale = self.target.min(1.0 - self.target).max(1e-9);
        self.total += speed * (1.0 - error / scale).max(0.0);
        if error <= 0.1 {
            self.on_target += 1;
        }
    }
}

impl TrialScorer for WallFollowing {
    fn observe(&mut self, world: &World) {
        WallFollowing::observe(self, world);
    }

    fn finish(&self, full_steps: u64, _steps: u64, _collided: bool) -> Score {
        Score {
            total: self.total,
            success: self.on_target as f64 / full_steps.max(1) as f64,
        }
    }
}
