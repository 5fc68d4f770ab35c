//! A compass: the heading with additive normal noise.

use super::kind::{SensorKind, Surroundings, Tables};
use super::schedule::SensorTiming;
use crate::angle::wrap_once;
use crate::noise_source::Noise;
use crate::noise_streams::NoiseDraws;
use crate::robot::RobotConfig;
use crate::scenario::values::{Check, non_negative};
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

/// The compass's noise source, `[noise] compass` (rad).
pub const COMPASS_NOISE: Noise = Noise {
    key: "compass",
    about: "Compass noise (rad).",
    stream: 3,
    unit_level: 0.0,
    quiet_at_zero: false,
    fitted: |robot| robot.compass.is_some(),
    set: |robot, level| robot.compass.iter_mut().for_each(|c| c.noise = level),
    level: |robot| robot.compass.map_or(0.0, |c| c.noise),
};

impl SensorKind for CompassConfig {
    const NOISE: Option<&'static Noise> = Some(&COMPASS_NOISE);

    fn fitted(robot: &RobotConfig) -> impl Iterator<Item = Self> {
        robot.compass.into_iter()
    }

    fn timing(&self) -> &SensorTiming {
        &self.timing
    }

    fn input_names(&self, _nth: usize, names: &mut Vec<String>) {
        names.push("compass".into());
    }

    #[inline]
    fn read(&self, at: &Surroundings<'_>, noise: &mut NoiseDraws<'_>, out: &mut [f64]) {
        let n = if self.noise > 0.0 {
            noise.normal()
        } else {
            0.0
        };
        out[0] = CompassConfig::read(self, at.heading, n);
    }
}

impl Tables for CompassConfig {
    const EVENT: &'static str = "compass";

    fn check_table(&self, key: &str) -> Check {
        self.check(key)
    }

    fn timing(&mut self) -> &mut SensorTiming {
        &mut self.timing
    }
}
impl CompassConfig {
    /// Checks its values; `key` is its key path in the scenario file (its timing is checked
    /// with the others', against dt).
    pub(crate) fn check(&self, key: &str) -> Check {
        non_negative(&format!("{key}.noise"), self.noise)
    }
}
