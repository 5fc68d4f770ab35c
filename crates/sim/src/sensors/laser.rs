//! A laser range finder: many rays from the robot's centre, each reading a distance.
//!
//! Its rays spread evenly over a fan (`angle`, `rays`, `opening`), or point where a list of
//! angles says (`angles`), as the six rangefinders of Lehman and Stanley's maze robot do
//! (-90, -45, 0, 45, 90 and 180 degrees).

use super::kind::{SensorKind, Surroundings, Tables};
use super::ray::{fan, nearest_hit_with_robots, rotate};
use super::schedule::SensorTiming;
use crate::geometry::{Disc, Edge, Vec2};
use crate::noise_source::Noise;
use crate::noise_streams::NoiseDraws;
use crate::robot::RobotConfig;
use crate::scenario::values::{Check, count, finite, non_negative, positive, problem, within};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A laser range finder as declared in a scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LaserConfig {
    /// Direction of the middle ray relative to the heading (rad). Default 0.
    pub angle: f64,
    /// Number of rays (>= 1). Default 9. With `angles`, it must be their count.
    pub rays: u32,
    /// Field of view from the first to the last ray (rad), in [0, 2 pi]. Default pi.
    pub opening: f64,
    /// The rays' directions relative to the heading (rad), in order, 1 to
    /// [`MAX_LISTED_RAYS`] finite numbers, instead of the fan of `angle` and `opening` (which
    /// are then unused). Default none: the fan.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angles: Option<RayAngles>,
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
            angles: None,
            range: 2.0,
            noise: 0.0,
            timing: SensorTiming::default(),
        }
    }
}

/// The most rays a laser's `angles` list may hold.
pub const MAX_LISTED_RAYS: usize = 16;

/// A laser's listed ray angles (rad): a short list held inline, so that the configuration
/// stays `Copy`. Read from and written as a TOML array of numbers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<f64>", into = "Vec<f64>")]
pub struct RayAngles {
    len: usize,
    values: [f64; MAX_LISTED_RAYS],
}

impl RayAngles {
    /// The angles, in order.
    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.len]
    }
}

impl TryFrom<Vec<f64>> for RayAngles {
    type Error = String;

    fn try_from(angles: Vec<f64>) -> Result<Self, String> {
        if angles.is_empty() || angles.len() > MAX_LISTED_RAYS {
            return Err(format!(
                "{} angles are not allowed: give 1 to {MAX_LISTED_RAYS} ray angles (rad)",
                angles.len()
            ));
        }
        let mut values = [0.0; MAX_LISTED_RAYS];
        values[..angles.len()].copy_from_slice(&angles);
        Ok(Self {
            len: angles.len(),
            values,
        })
    }
}

impl From<RayAngles> for Vec<f64> {
    fn from(angles: RayAngles) -> Self {
        angles.as_slice().to_vec()
    }
}

/// A checked laser range finder with its ray directions precomputed in the body frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Laser {
    // Boxed: its listed angles would make every fitted sensor (see `Sensor`) as large.
    config: Box<LaserConfig>,
    dirs: Vec<Vec2>,
}

impl Laser {
    /// Builds the range finder.
    pub fn new(config: LaserConfig) -> Self {
        let dirs = match &config.angles {
            Some(angles) => angles
                .as_slice()
                .iter()
                .map(|&a| Vec2::from_angle(a))
                .collect(),
            None => fan(config.angle, config.opening, config.rays)
                .map(Vec2::from_angle)
                .collect(),
        };
        Self {
            config: Box::new(config),
            dirs,
        }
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

/// The laser's noise source, `[noise] laser` (m per ray).
pub const LASER_NOISE: Noise = Noise {
    key: "laser",
    about: "Laser noise (m).",
    stream: 6,
    unit_level: 0.0,
    quiet_at_zero: false,
    fitted: |robot| robot.laser.is_some(),
    set: |robot, level| robot.laser.iter_mut().for_each(|l| l.noise = level),
    level: |robot| robot.laser.map_or(0.0, |l| l.noise),
};

impl SensorKind for Laser {
    const NOISE: Option<&'static Noise> = Some(&LASER_NOISE);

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

impl Tables for LaserConfig {
    const EVENT: &'static str = "laser";

    fn check_table(&self, key: &str) -> Check {
        self.check(key)
    }

    fn timing(&mut self) -> &mut SensorTiming {
        &mut self.timing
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
        non_negative(&format!("{key}.noise"), self.noise)?;
        if let Some(angles) = &self.angles {
            for (i, &a) in angles.as_slice().iter().enumerate() {
                finite(&format!("{key}.angles[{i}]"), a)?;
            }
            let n = angles.as_slice().len();
            if self.rays as usize != n {
                return Err(problem(
                    format!("{key}.rays"),
                    format!(
                        "{} rays with {n} angles is not allowed: with `angles`, `rays` must be their count, {n}",
                        self.rays
                    ),
                ));
            }
        }
        Ok(())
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

    /// Lehman and Stanley's six rangefinders: listed angles, each ray where its angle says.
    #[test]
    fn listed_angles_point_each_ray_where_it_says() {
        let deg = |d: f64| d.to_radians();
        let angles = [-90.0, -45.0, 0.0, 45.0, 90.0, 180.0].map(deg);
        let laser = Laser::new(LaserConfig {
            rays: 6,
            angles: Some(RayAngles::try_from(angles.to_vec()).unwrap()),
            range: 3.0,
            ..LaserConfig::default()
        });
        assert!(laser.config().check("robot.laser").is_ok());
        // A box around the centre: 1 m right, 2 m ahead, 0.5 m left, 1.5 m behind.
        let edges = [
            Edge::new(Vec2::new(-10.0, -1.0), Vec2::new(10.0, -1.0)),
            Edge::new(Vec2::new(2.0, -10.0), Vec2::new(2.0, 10.0)),
            Edge::new(Vec2::new(-10.0, 0.5), Vec2::new(10.0, 0.5)),
            Edge::new(Vec2::new(-1.5, -10.0), Vec2::new(-1.5, 10.0)),
        ];
        let mut out = [0.0; 6];
        laser.read(Vec2::new(0.0, 0.0), 1.0, 0.0, &edges, &mut out);
        let want = [1.0, 2f64.sqrt(), 2.0, 0.5 * 2f64.sqrt(), 0.5, 1.5];
        for (g, w) in out.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{out:?}");
        }
        // Its count must match `rays`.
        let wrong = LaserConfig {
            rays: 9,
            ..*laser.config()
        };
        let p = wrong.check("robot.laser").unwrap_err();
        assert_eq!(p.key, "robot.laser.rays");
        assert!(
            p.message.contains("must be their count, 6"),
            "{}",
            p.message
        );
        assert!(RayAngles::try_from(Vec::new()).is_err());
        assert!(RayAngles::try_from(vec![0.0; MAX_LISTED_RAYS + 1]).is_err());
    }
}
