//! Wall following: move while one IR sensor keeps a target reading.
//!
//! Per step the term is `S * max(0, 1 - |s - target| / min(target, 1 - target))`, with `S` the
//! speed term of [`super`] and `s` the watched sensor's reading (so a robot far from any wall,
//! reading 0, scores nothing); the fitness is its mean over the
//! trial's full length (a collision ends the trial). Success is the fraction of the trial's steps
//! in which the reading was within 0.1 of the target.

use super::speed_terms;
use ares_sim::World;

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
