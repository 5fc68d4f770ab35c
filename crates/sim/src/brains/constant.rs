//! A brain that sends fixed signals, whatever it senses.

use crate::brain::Brain;

/// Always the same (left, right) signals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantBrain(pub [f64; 2]);

impl Brain for ConstantBrain {
    fn step(&mut self, _inputs: &[f64], _dt: f64) -> [f64; 2] {
        self.0
    }
}
