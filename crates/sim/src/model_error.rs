//! Model errors: the ways a real robot differs from its model beyond noise, drawn once per
//! trial (the robot's hardware does not change during a run). Each is a standard deviation;
//! a trial's errors come from its key's own stream, so they are the same on every thread.

use crate::world::WorldConfig;
use ares_rng::{Purpose, RngKey};
use rand_distr::{Distribution, StandardNormal};
use std::borrow::Cow;

/// How much a trial's robot may differ from the model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ModelError {
    /// Miscalibrated IR sensors: each trial, each IR sensor's constants `a` and `b` (its
    /// reading) are scaled by `max(0, 1 + e)`, `e` normal with this standard deviation.
    pub ir_gain: f64,
    /// Unequal motors: each trial, the motors' torque constant is scaled by `max(0.05, 1 +
    /// e)`, `e` normal with this standard deviation.
    pub motor_gain: f64,
}

impl ModelError {
    /// Whether any error is drawn.
    pub fn is_none(&self) -> bool {
        self.ir_gain <= 0.0 && self.motor_gain <= 0.0
    }

    /// The world of the trial with this key: `world` itself without errors, else a copy with
    /// the trial's errors drawn (one normal per IR sensor, in order, then one for the motors).
    pub fn apply<'a>(&self, world: &'a WorldConfig, key: &RngKey) -> Cow<'a, WorldConfig> {
        if self.is_none() {
            return Cow::Borrowed(world);
        }
        let mut config = world.clone();
        let mut rng = key.stream(Purpose::Perturbation);
        let mut draw = |sd: f64| -> f64 {
            let e: f64 = StandardNormal.sample(&mut rng);
            e * sd
        };
        for sensor in &mut config.robot.ir_sensors {
            let g = (1.0 + draw(self.ir_gain)).max(0.0);
            sensor.a *= g;
            sensor.b *= g;
        }
        config.robot.motors.torque_constant *= (1.0 + draw(self.motor_gain)).max(0.05);
        Cow::Owned(config)
    }
}
