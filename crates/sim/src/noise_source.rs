//! The robot's noise sources, each with the one key that experiment files, checks, validation
//! grids and reports know it by.
//!
//! A source's level is the standard deviation of every sensor of its kind (or of the motors'
//! torque noise); setting it writes that level into each such sensor. A new sensor with noise
//! adds its variant here and nowhere else in this crate.

use crate::rng::Purpose;
use crate::robot::RobotConfig;

/// A kind of noise a robot's model can carry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NoiseSource {
    /// IR proximity sensors (relative for ARSim's multiplicative noise).
    Ir,
    /// Odometer: per wheel per step (m).
    Odometer,
    /// Compass (rad).
    Compass,
    /// Motor torque (N m).
    Motor,
    /// Light sensors (reading units).
    Light,
    /// Laser range finder (m per ray).
    Laser,
    /// Range-and-bearing sensor (reading units per sector).
    RangeAndBearing,
}

impl NoiseSource {
    /// Every source, in the order files and reports list them.
    pub const ALL: [NoiseSource; 7] = [
        NoiseSource::Ir,
        NoiseSource::Odometer,
        NoiseSource::Compass,
        NoiseSource::Motor,
        NoiseSource::Light,
        NoiseSource::Laser,
        NoiseSource::RangeAndBearing,
    ];

    /// Its key in `[noise]` tables and `--noise` grids.
    pub const fn key(self) -> &'static str {
        match self {
            NoiseSource::Ir => "ir",
            NoiseSource::Odometer => "odometer",
            NoiseSource::Compass => "compass",
            NoiseSource::Motor => "motor",
            NoiseSource::Light => "light",
            NoiseSource::Laser => "laser",
            NoiseSource::RangeAndBearing => "range_and_bearing",
        }
    }

    /// Its position in [`NoiseSource::ALL`], to index per-source tables by.
    #[inline]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The purpose its random stream is drawn for: each source has its own stream.
    pub const fn purpose(self) -> Purpose {
        match self {
            NoiseSource::Ir => Purpose::IrNoise,
            NoiseSource::Odometer => Purpose::OdometerNoise,
            NoiseSource::Compass => Purpose::CompassNoise,
            NoiseSource::Motor => Purpose::MotorNoise,
            NoiseSource::Light => Purpose::LightNoise,
            NoiseSource::Laser => Purpose::LaserNoise,
            NoiseSource::RangeAndBearing => Purpose::RangeAndBearingNoise,
        }
    }

    /// The source called `key`.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.key() == key)
    }

    /// Whether `robot` has anything this source perturbs (the motors and odometer always).
    pub fn fitted(self, robot: &RobotConfig) -> bool {
        match self {
            NoiseSource::Ir => !robot.ir_sensors.is_empty(),
            NoiseSource::Odometer | NoiseSource::Motor => true,
            NoiseSource::Compass => robot.compass.is_some(),
            NoiseSource::Light => !robot.light_sensors.is_empty(),
            NoiseSource::Laser => robot.laser.is_some(),
            NoiseSource::RangeAndBearing => robot.range_and_bearing.is_some(),
        }
    }

    /// Gives every sensor of this kind on `robot` the standard deviation `level`.
    pub fn set(self, robot: &mut RobotConfig, level: f64) {
        match self {
            NoiseSource::Ir => robot.ir_sensors.iter_mut().for_each(|s| s.noise = level),
            NoiseSource::Odometer => robot.odometer.noise = level,
            NoiseSource::Compass => robot.compass.iter_mut().for_each(|c| c.noise = level),
            NoiseSource::Motor => robot.motors.torque_noise = level,
            NoiseSource::Light => robot.light_sensors.iter_mut().for_each(|s| s.noise = level),
            NoiseSource::Laser => robot.laser.iter_mut().for_each(|l| l.noise = level),
            NoiseSource::RangeAndBearing => {
                robot
                    .range_and_bearing
                    .iter_mut()
                    .for_each(|s| s.noise = level);
            }
        }
    }

    /// The level in effect on `robot`: its first sensor's of this kind, 0 when none is fitted.
    pub fn level(self, robot: &RobotConfig) -> f64 {
        match self {
            NoiseSource::Ir => robot.ir_sensors.first().map_or(0.0, |s| s.noise),
            NoiseSource::Odometer => robot.odometer.noise,
            NoiseSource::Compass => robot.compass.map_or(0.0, |c| c.noise),
            NoiseSource::Motor => robot.motors.torque_noise,
            NoiseSource::Light => robot.light_sensors.first().map_or(0.0, |s| s.noise),
            NoiseSource::Laser => robot.laser.map_or(0.0, |l| l.noise),
            NoiseSource::RangeAndBearing => robot.range_and_bearing.map_or(0.0, |s| s.noise),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensors::{CompassConfig, LaserConfig, LightSensorConfig, RangeAndBearingConfig};

    #[test]
    fn setting_a_level_is_what_the_robot_then_carries() {
        let mut robot = RobotConfig {
            light_sensors: vec![LightSensorConfig::default(); 2],
            laser: Some(LaserConfig::default()),
            compass: Some(CompassConfig::default()),
            range_and_bearing: Some(RangeAndBearingConfig::default()),
            ..RobotConfig::default()
        };
        for (i, source) in NoiseSource::ALL.into_iter().enumerate() {
            assert!(source.fitted(&robot), "{source:?}");
            assert_eq!(NoiseSource::from_key(source.key()), Some(source));
            assert_eq!(source.index(), i);
            let level = 0.01 * (i + 1) as f64;
            source.set(&mut robot, level);
            assert_eq!(source.level(&robot), level, "{source:?}");
        }
        assert!(robot.light_sensors.iter().all(|s| s.noise == 0.05));
        assert!(!NoiseSource::Compass.fitted(&RobotConfig::default()));
    }
}
