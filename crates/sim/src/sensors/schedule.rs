//! When a sensor is read (chapter section 1.5.1, "Timing of events").
//!
//! A real sensor may update less often than the simulation steps: the Khepera's IR sensors give
//! a new reading every 20 ms, so at dt = 10 ms each reading is held for two steps.

use serde::{Deserialize, Serialize};

/// The timing a sensor declares in a scenario file: `timing = { period = 0.02, read_time = ... }`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorTiming {
    /// Time between updates (s), a whole multiple of dt; omitted means every step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    /// Delay of the first update (s), a whole multiple of dt below the period. Default 0.
    pub phase: f64,
    /// How long one reading takes in hardware (s), counted in the step's timing budget.
    /// Default 0.
    pub read_time: f64,
}

/// A checked update schedule: the sensor updates at steps k with k mod period == phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UpdateSchedule {
    /// Steps between updates (>= 1).
    pub period_steps: u64,
    /// The step of the first update (< period_steps).
    pub phase_steps: u64,
}

impl Default for UpdateSchedule {
    fn default() -> Self {
        Self {
            period_steps: 1,
            phase_steps: 0,
        }
    }
}

impl UpdateSchedule {
    /// Whether the sensor takes a new reading in step `step` (0 for the first step).
    #[inline]
    pub fn is_due(&self, step: u64) -> bool {
        // Most sensors update every step: no division for them.
        self.period_steps == 1 || step % self.period_steps == self.phase_steps
    }
}

/// Converts a time that must be a whole number of steps into that number, if it is one.
pub fn whole_steps(time: f64, dt: f64) -> Option<u64> {
    let steps = time / dt;
    let rounded = steps.round();
    (steps.is_finite() && (0.0..1e12).contains(&rounded) && (steps - rounded).abs() < 1e-6)
        .then_some(rounded as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn khepera_ir_holds_for_two_steps() {
        let s = UpdateSchedule {
            period_steps: whole_steps(0.02, 0.01).unwrap(),
            phase_steps: 0,
        };
        let due: Vec<bool> = (0..5).map(|k| s.is_due(k)).collect();
        assert_eq!(due, [true, false, true, false, true]);
        assert_eq!(whole_steps(0.015, 0.01), None);
        assert_eq!(whole_steps(0.03, 0.01), Some(3));
    }
}
