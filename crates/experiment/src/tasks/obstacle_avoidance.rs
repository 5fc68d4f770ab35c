//! Obstacle avoidance after Floreano and Mondada (1994).
//!
//! Per step, `Phi = S (1 - sqrt(D)) (1 - i)`, with `S` and `D` the normalised speed and turning
//! terms of [`super`] and `i` the highest IR reading (0 without IR sensors). The trial's fitness is
//! the mean of `Phi` over the trial's full length; success is 1 for a trial that runs to its end
//! without a collision, else 0.

use super::speed_terms;
use ares_sim::World;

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
