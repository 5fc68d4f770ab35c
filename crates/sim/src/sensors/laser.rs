//! A laser range finder: many rays from the robot's centre, each reading a distance.

use super::kind::{SensorKind, Surroundings};
use super::ray::{fan, nearest_hit_with_robots, rotate};
use super::schedule::SensorTiming;
use crate::geometry::{Disc, Edge, Vec2};
use crate::noise_source::NoiseSource;
use crate::noise_streams::NoiseDraws;
use crate::robot::RobotConfig;
use crate::scenario::values::{Check, count, finite, non_negative, positive, within};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A laser range finder as declared in a scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LaserConfig {
    /// Direction of the middle ray relative to the heading (rad). Default 0.
    pub angle: f64,
    /// Number of rays (>= 1). Default 9.
    pub rays: u32,
    /// Field of view from the first to the last ray (rad), in [0, 2 pi]. Default pi.
    pub opening: f64,
    /// Maximum range (m); a ray meeting nothing nearer reads this. Default 2.
    pub range: f64,
    /// Standard deviation of the additive normal noise on each distance (m). Default 0.
    pub noise: f64,
    /// Update period and hardware read time.
    pub timing: SensorTiming,
}

impl Default for LaserConfig {
    fn default() -> Self {
        Self {
            angle: 0.0,
            rays: 9,
            opening: std::f64::consts::PI,
            range: 2.0,
            noise: 0.0,
            timing: SensorTiming::default(),
        }
    }
}

/// A checked laser range finder with its ray directions precomputed in the body frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Laser {
    config: LaserConfig,
    dirs: Vec<Vec2>,
}

impl Laser {
    /// Builds the range finder.
    pub fn new(config: LaserConfig) -> Self {
        let dirs = fan(config.angle, config.opening, config.rays)
            .map(Vec2::from_angle)
            .collect();
        Self { config, dirs }
    }

    /// The configuration.
    pub fn config(&self) -> &LaserConfig {
        &self.config
    }

    /// World-frame unit directions of the rays.
    pub fn ray_directions(&self, cos_h: f64, sin_h: f64) -> impl Iterator<Item = Vec2> + '_ {
        self.dirs.iter().map(move |&d| rotate(d, cos_h, sin_h))
    }

    /// Writes the noise-free distance of each ray (capped at the range) into `out`, from the
    /// edges within the range of the centre.
    #[inline]
    pub fn read(&self, centre: Vec2, cos_h: f64, sin_h: f64, near: &[Edge], out: &mut [f64]) {
        self.read_with_robots(centre, cos_h, sin_h, near, &[], out);
    }

    /// [`Laser::read`] with the other robots' bodies as obstacles too.
    pub fn read_with_robots(
        &self,
        centre: Vec2,
        cos_h: f64,
        sin_h: f64,
        near: &[Edge],
        robots: &[Disc],
        out: &mut [f64],
    ) {
        for (slot, &d) in out.iter_mut().zip(&self.dirs) {
            let dir = rotate(d, cos_h, sin_h);
            *slot = nearest_hit_with_robots(centre, dir, near, robots).min(self.config.range);
        }
    }

    /// Applies the noise to one distance, given a standard normal draw.
    #[inline]
    pub fn add_noise(&self, distance: f64, normal: f64) -> f64 {
        (distance + self.config.noise * normal).clamp(0.0, self.config.range)
    }
}

impl SensorKind for Laser {
    const NOISE: Option<NoiseSource> = Some(NoiseSource::Laser);

    fn fitted(robot: &RobotConfig) -> impl Iterator<Item = Self> {
        robot.laser.map(Laser::new).into_iter()
    }

    fn timing(&self) -> &SensorTiming {
        &self.config.timing
    }

    /// One input per ray.
    fn inputs(&self) -> usize {
        self.config.rays as usize
    }

    fn input_names(&self, _nth: usize, names: &mut Vec<String>) {
        names.extend((1..=self.config.rays).map(|i| format!("laser{i}")));
    }

    fn reach(&self, _body_radius: f64) -> f64 {
        self.config.range
    }

    #[inline(never)] // a loop of its own: see `Sensor::read`
    fn read(&self, at: &Surroundings<'_>, noise: &mut NoiseDraws<'_>, out: &mut [f64]) {
        self.read_with_robots(at.centre, at.cos_h, at.sin_h, at.near, at.robots, out);
        if self.config.noise > 0.0 {
            for d in out.iter_mut() {
                *d = self.add_noise(*d, noise.normal());
            }
        }
    }
}

impl LaserConfig {
    /// Checks its values; `key` is its key path in the scenario file (its timing is checked
    /// with the others', against dt).
    pub(crate) fn check(&self, key: &str) -> Check {
        finite(&format!("{key}.angle"), self.angle)?;
        count(&format!("{key}.rays"), u64::from(self.rays), 1, 10_000)?;
        within(
            &format!("{key}.opening"),
            self.opening,
            0.0,
            2.0 * PI,
            "numbers from 0 to 2 pi (rad)",
        )?;
        positive(&format!("{key}.range"), self.range)?;
        non_negative(&format!("{key}.noise"), self.noise)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rays_read_distances_to_walls() {
        let laser = Laser::new(LaserConfig {
            rays: 3,
            opening: std::f64::consts::PI,
            range: 5.0,
            ..LaserConfig::default()
        });
        // Walls 1 m to the right (y = -1), 2 m ahead (x = 2); nothing to the left within range.
        let edges = [
            Edge::new(Vec2::new(-10.0, -1.0), Vec2::new(10.0, -1.0)),
            Edge::new(Vec2::new(2.0, -10.0), Vec2::new(2.0, 0.5)),
        ];
        let mut out = [0.0; 3];
        laser.read(Vec2::new(0.0, 0.0), 1.0, 0.0, &edges, &mut out);
        assert!((out[0] - 1.0).abs() < 1e-12, "{out:?}");
        assert!((out[1] - 2.0).abs() < 1e-12, "{out:?}");
        assert_eq!(out[2], 5.0);
    }
}
