//! Light (homing) sensors: photocells whose reading follows eq. 1.1, V = V0 cos(theta) / d^2.

use super::kind::{SensorKind, Surroundings, Tables};
use super::ray::rotate;
use super::schedule::SensorTiming;
use crate::arena::Arena;
use crate::arena::Light;
use crate::edge_grid::EdgeGrid;
use crate::geometry::{Edge, Vec2};
use crate::noise_source::Noise;
use crate::noise_streams::NoiseDraws;
use crate::robot::RobotConfig;
use crate::scenario::values::{Check, finite, non_negative, positive};
use serde::{Deserialize, Serialize};

/// A light sensor as declared in a scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LightSensorConfig {
    /// Direction relative to the heading (rad); the photocell sits on the body's rim there.
    pub angle: f64,
    /// Standard deviation of the additive normal noise. Default 0.
    pub noise: f64,
    /// Whether arena walls between the photocell and a light hide it. Default true.
    pub occlusion: bool,
    /// The photocell saturates at this reading (> 0); readings lie in [0, max_reading].
    /// Default 1.
    pub max_reading: f64,
    /// Update period and hardware read time.
    pub timing: SensorTiming,
}

impl Default for LightSensorConfig {
    fn default() -> Self {
        Self {
            angle: 0.0,
            noise: 0.0,
            occlusion: true,
            max_reading: 1.0,
            timing: SensorTiming::default(),
        }
    }
}

/// A checked light sensor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSensor {
    config: LightSensorConfig,
    mount: Vec2,
    facing: Vec2,
}

impl LightSensor {
    /// Builds the sensor for a body of radius `body_radius`.
    pub fn new(config: LightSensorConfig, body_radius: f64) -> Self {
        let facing = Vec2::from_angle(config.angle);
        Self {
            config,
            mount: facing * body_radius,
            facing,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &LightSensorConfig {
        &self.config
    }

    /// The noise-free reading: the sum over visible lights in front of the photocell of
    /// V0 cos(theta) / d^2, saturated at `max_reading`. Walls are looked up in `grid`, the
    /// touch grid over `edges` (see [`crate::arena::Arena::touch_grid`]).
    pub fn read(
        &self,
        centre: Vec2,
        cos_h: f64,
        sin_h: f64,
        lights: &[Light],
        edges: &[Edge],
        grid: &EdgeGrid,
    ) -> f64 {
        let origin = centre + rotate(self.mount, cos_h, sin_h);
        let facing = rotate(self.facing, cos_h, sin_h);
        let mut sum = 0.0;
        for light in lights {
            let target = Vec2::new(light.x, light.y);
            let to_light = target - origin;
            let d_sq = to_light.norm_sq();
            if d_sq == 0.0 {
                return self.config.max_reading;
            }
            let cos_theta = to_light.dot(facing) / d_sq.sqrt();
            if cos_theta <= 0.0 {
                continue;
            }
            if self.config.occlusion
                && grid.any_along(origin, target, |i| {
                    edges[i as usize].blocks_segment(origin, target)
                })
            {
                continue;
            }
            sum += light.intensity * cos_theta / d_sq;
        }
        sum.min(self.config.max_reading)
    }

    /// Applies the sensor's noise to a reading, given a standard normal draw.
    #[inline]
    pub fn add_noise(&self, reading: f64, normal: f64) -> f64 {
        (reading + self.config.noise * normal).clamp(0.0, self.config.max_reading)
    }
}

/// The light sensors' noise source, `[noise] light` (reading units).
pub const LIGHT_NOISE: Noise = Noise {
    key: "light",
    about: "Light sensor noise.",
    stream: 5,
    unit_level: 0.0,
    quiet_at_zero: false,
    fitted: |robot| !robot.light_sensors.is_empty(),
    set: |robot, level| robot.light_sensors.iter_mut().for_each(|s| s.noise = level),
    level: |robot| robot.light_sensors.first().map_or(0.0, |s| s.noise),
};

impl SensorKind for LightSensor {
    const NOISE: Option<&'static Noise> = Some(&LIGHT_NOISE);

    fn fitted(robot: &RobotConfig) -> impl Iterator<Item = Self> {
        let radius = robot.body.radius;
        robot
            .light_sensors
            .iter()
            .map(move |c| LightSensor::new(*c, radius))
    }

    fn timing(&self) -> &SensorTiming {
        &self.config.timing
    }

    fn input_names(&self, nth: usize, names: &mut Vec<String>) {
        names.push(format!("light{}", nth + 1));
    }

    /// Walls between it and a light are looked up in the arena's touch grid: built here.
    fn prepare(&self, arena: &Arena) {
        arena.touch_grid();
    }

    #[inline(never)] // a loop of its own: see `Sensor::read`
    fn read(&self, at: &Surroundings<'_>, noise: &mut NoiseDraws<'_>, out: &mut [f64]) {
        let arena = at.arena;
        let mut r = LightSensor::read(
            self,
            at.centre,
            at.cos_h,
            at.sin_h,
            arena.lights(),
            arena.edges(),
            arena.touch_grid(),
        );
        if self.config.noise > 0.0 {
            r = self.add_noise(r, noise.normal());
        }
        out[0] = r;
    }
}

impl Tables for LightSensorConfig {
    const EVENT: &'static str = "light";

    fn check_table(&self, key: &str) -> Check {
        self.check(key)
    }

    fn timing(&mut self) -> &mut SensorTiming {
        &mut self.timing
    }
}

impl LightSensorConfig {
    /// Checks its values; `key` is its key path in the scenario file (its timing is checked
    /// with the others', against dt).
    pub(crate) fn check(&self, key: &str) -> Check {
        finite(&format!("{key}.angle"), self.angle)?;
        non_negative(&format!("{key}.noise"), self.noise)?;
        positive(&format!("{key}.max_reading"), self.max_reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reading_follows_inverse_square_and_cosine() {
        let s = LightSensor::new(
            LightSensorConfig {
                max_reading: 100.0,
                ..LightSensorConfig::default()
            },
            0.1,
        );
        // Photocell at (0.1, 0) facing +x; light 2 m ahead and 2 m to the side.
        let light = [Light {
            x: 2.1,
            y: 2.0,
            intensity: 3.0,
        }];
        let open = EdgeGrid::new(&[], 0.0);
        let r = s.read(Vec2::new(0.0, 0.0), 1.0, 0.0, &light, &[], &open);
        let expected = 3.0 * (std::f64::consts::FRAC_PI_4).cos() / 8.0;
        assert!((r - expected).abs() < 1e-12, "{r}");
        // A light behind the photocell is not seen, nor one behind a wall.
        let behind = [Light {
            x: -2.0,
            y: 0.0,
            intensity: 3.0,
        }];
        assert_eq!(
            s.read(Vec2::new(0.0, 0.0), 1.0, 0.0, &behind, &[], &open),
            0.0
        );
        let wall = [Edge::new(Vec2::new(1.0, -5.0), Vec2::new(1.0, 5.0))];
        let walled = EdgeGrid::new(&wall, 0.0);
        assert_eq!(
            s.read(Vec2::new(0.0, 0.0), 1.0, 0.0, &light, &wall, &walled),
            0.0
        );
    }
}
