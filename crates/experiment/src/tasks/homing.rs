//! Homing (phototaxis): approach a light.
//!
//! Per step the term is `max(0, 1 - d / d0)`, with `d` the distance from the robot's centre to
//! the light and `d0` that distance at the start; the fitness is its mean over the trial's full
//! length. Success is 1 if the robot came within the success radius of the light, else 0.

use ares_sim::{Vec2, World};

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

fn distance(a: Vec2, b: Vec2) -> f64 {
    (a - b).norm_sq().sqrt()
}
