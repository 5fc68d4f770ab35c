//! A compass: the heading with additive normal noise.

use super::schedule::SensorTiming;
use crate::angle::wrap_once;
use serde::{Deserialize, Serialize};

/// The compass as declared in a scenario file (not fitted unless declared).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CompassConfig {
    /// Standard deviation of the additive normal noise (rad). Default 0 (ARSim copies use 0.05).
    pub noise: f64,
    /// Update period and hardware read time.
    pub timing: SensorTiming,
}

impl CompassConfig {
    /// The reading for a true `heading` and a standard normal draw.
    #[inline]
    pub fn read(&self, heading: f64, normal: f64) -> f64 {
        wrap_once(heading + self.noise * normal)
    }
}
