//! The robot's brain: sensor readings in, two motor signals out.

use crate::rng::RngKey;

/// A robotic brain (ARSim's BrainStep). Implementations must not allocate in [`Brain::step`],
/// which runs once per world step.
pub trait Brain {
    /// Called when the world is reset for a new run; a stochastic brain derives its random
    /// stream from `key` here, and a brain with state clears it.
    fn reset(&mut self, key: &RngKey) {
        let _ = key;
    }

    /// Turns the readings (in the order of [`crate::World::input_names`]) into the left and
    /// right motor signals. Signals are scaled by the motors' maximum voltage; 1 means full
    /// voltage. A non-finite signal is treated as 0 by the world.
    fn step(&mut self, inputs: &[f64], dt: f64) -> [f64; 2];

    /// The brain's internal activations after the last step, for recording (none by default).
    fn activations(&self) -> &[f64] {
        &[]
    }
}

impl<B: Brain + ?Sized> Brain for Box<B> {
    fn reset(&mut self, key: &RngKey) {
        (**self).reset(key);
    }

    fn step(&mut self, inputs: &[f64], dt: f64) -> [f64; 2] {
        (**self).step(inputs, dt)
    }

    fn activations(&self) -> &[f64] {
        (**self).activations()
    }
}
