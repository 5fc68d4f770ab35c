//! Wheel odometry and dead reckoning: eqs. 1.44 to 1.47 with ARSim's noise, eqs. 1.53, 1.54.

use super::schedule::SensorTiming;
use crate::angle::wrap_once;
use crate::geometry::Pose;
use crate::noise_source::Noise;
use crate::scenario::values::{Check, non_negative};
use serde::{Deserialize, Serialize};

/// The odometer's noise source, `[noise] odometer` (m per wheel per step).
pub const ODOMETER_NOISE: Noise = Noise {
    key: "odometer",
    about: "Odometer noise per wheel per step (m).",
    stream: 2,
    unit_level: 0.0001,
    quiet_at_zero: false,
    fitted: |_| true,
    set: |robot, level| robot.odometer.noise = level,
    level: |robot| robot.odometer.noise,
};

/// The odometer as declared in a scenario file. Every robot has one, as in ARSim.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OdometerConfig {
    /// Standard deviation of the additive normal noise on each wheel's displacement per step
    /// (m). Default 0.
    pub noise: f64,
    /// Whether the estimate (x, y, heading) is given to the brain, after the other sensors.
    /// Default false.
    pub brain_input: bool,
    /// Update period and hardware read time.
    pub timing: SensorTiming,
}

/// Integrates the wheel displacements of each step into a pose estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Odometer {
    config: OdometerConfig,
    estimate: Pose,
}

impl Odometer {
    /// An odometer that starts from the robot's true initial pose (`start`).
    pub fn new(config: OdometerConfig, start: Pose) -> Self {
        Self {
            config,
            estimate: start,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &OdometerConfig {
        &self.config
    }

    /// The current estimate.
    pub fn estimate(&self) -> Pose {
        self.estimate
    }

    /// Restarts the estimate from a known pose.
    pub fn reset(&mut self, start: Pose) {
        self.estimate = start;
    }

    /// Advances the estimate by one step of length `dt` during which the robot moved at speed
    /// `v` and turn rate `phidot`, on a body of radius `radius`. `noise` holds the two standard
    /// normal draws (left, right), already known to be needed when the noise is non-zero.
    #[inline]
    pub fn integrate(&mut self, v: f64, phidot: f64, radius: f64, dt: f64, noise: [f64; 2]) {
        let sigma = self.config.noise;
        let v_left = v - radius * phidot;
        let v_right = v + radius * phidot;
        let d_left = v_left * dt + sigma * noise[0];
        let d_right = v_right * dt + sigma * noise[1];
        let ds = (d_left + d_right) / 2.0;
        let dphi = -(d_left - d_right) / (2.0 * radius);
        let e = &mut self.estimate;
        e.heading = wrap_once(e.heading + dphi);
        let (sin_h, cos_h) = crate::math::sin_cos(e.heading);
        e.x += ds * cos_h;
        e.y += ds * sin_h;
    }
}

impl OdometerConfig {
    /// Checks its values; `key` is its key path in the scenario file (its timing is checked
    /// with the others', against dt).
    pub(crate) fn check(&self, key: &str) -> Check {
        non_negative(&format!("{key}.noise"), self.noise)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_free_straight_line_is_exact() {
        let mut o = Odometer::new(OdometerConfig::default(), Pose::default());
        for _ in 0..100 {
            o.integrate(0.5, 0.0, 0.2, 0.01, [0.0, 0.0]);
        }
        assert!((o.estimate().x - 0.5).abs() < 1e-12);
        assert_eq!(o.estimate().y, 0.0);
    }

    #[test]
    fn wheel_noise_makes_the_estimate_drift() {
        // Equal and opposite errors on the wheels turn the estimate: dphi = 2 sigma / (2 R).
        let config = OdometerConfig {
            noise: 0.001,
            ..OdometerConfig::default()
        };
        let mut o = Odometer::new(config, Pose::default());
        for _ in 0..10 {
            o.integrate(0.0, 0.0, 0.2, 0.01, [-1.0, 1.0]);
        }
        assert!((o.estimate().heading - 10.0 * 0.002 / 0.4).abs() < 1e-12);
        assert_eq!(o.estimate().x, 0.0);
    }
}
