//! Obstacle avoidance after Floreano and Mondada (1994).
//!
//! Per step, `Phi = S (1 - sqrt(D)) (1 - i)`, with `S` and `D` the normalised speed and turning
//! terms of [`super`] and `i` the highest IR reading (0 without IR sensors). The trial's fitness is
//! the mean of `Phi` over the trial's full length; success is 1 for a trial that runs to its end
//! without a collision, else 0.

use super::speed_terms;
use crate::task::{Score, Task, TaskContext, TaskKindConfig, TrialScorer, own_keys};
use ares_sim::scenario::Problem;
use ares_sim::{Pose, World};
use serde::{Deserialize, Serialize};

/// `kind = "obstacle-avoidance"`: no keys of its own.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleAvoidanceConfig {}

impl TaskKindConfig for ObstacleAvoidanceConfig {
    const KIND: &'static str = "obstacle-avoidance";
    const KEYS: &'static [&'static str] = &[];

    fn check(self, context: &TaskContext<'_>) -> Result<Box<dyn Task>, Problem> {
        Ok(Box::new(ObstacleAvoidanceTask {
            max_speed: context.max_speed,
            ir_sensors: context.world.robot.ir_sensors.len(),
        }))
    }
}

/// The checked obstacle-avoidance task.
#[derive(Clone, Copy, Debug)]
pub struct ObstacleAvoidanceTask {
    /// The speed terms' full speed (m/s).
    pub max_speed: f64,
    /// The robot's IR sensors, its first inputs.
    pub ir_sensors: usize,
}

impl Task for ObstacleAvoidanceTask {
    fn kind(&self) -> &'static str {
        ObstacleAvoidanceConfig::KIND
    }

    fn keys(&self) -> toml::Table {
        own_keys(&ObstacleAvoidanceConfig {})
    }

    fn scorer(&self, _start: Pose) -> Box<dyn TrialScorer> {
        Box::new(ObstacleAvoidance::new(self.max_speed, self.ir_sensors))
    }
}

/// Accumulates Floreano and Mondada's fitness.
#[derive(Clone, Debug)]
pub struct ObstacleAvoidance {
    max_speed: f64,
    ir_sensors: usize,
    /// Sum of the per-step terms so far.
    pub total: f64,
}

impl ObstacleAvoidance {
    /// A scorer for a robot whose first `ir_sensors` inputs are IR readings.
    pub fn new(max_speed: f64, ir_sensors: usize) -> Self {
        Self {
            max_speed,
            ir_sensors,
            total: 0.0,
        }
    }

    /// Adds the term of the step just taken.
    pub fn observe(&mut self, world: &World) {
        let (speed, turning) = speed_terms(world, self.max_speed);
        let highest = world.readings()[..self.ir_sensors]
            .iter()
            .fold(0.0f64, |m, &r| m.max(r))
            .clamp(0.0, 1.0);
        self.total += speed * (1.0 - turning.sqrt()) * (1.0 - highest);
    }
}

impl TrialScorer for ObstacleAvoidance {
    fn observe(&mut self, world: &World) {
        ObstacleAvoidance::observe(self, world);
    }

    fn finish(&self, full_steps: u64, steps: u64, collided: bool) -> Score {
        let survived = !collided && steps >= full_steps;
        Score {
            total: self.total,
            success: if survived { 1.0 } else { 0.0 },
        }
    }
}
