//! A bumper: a binary contact sensor over an arc of the body's rim.

use super::kind::{SensorKind, Surroundings, Tables};
use super::schedule::SensorTiming;
use crate::angle::wrap;
use crate::geometry::{Disc, Edge, Vec2};
use crate::noise_source::Noise;
use crate::noise_streams::NoiseDraws;
use crate::robot::RobotConfig;
use crate::scenario::values::{Check, finite, non_negative, within};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A bumper as declared in a scenario file.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BumperConfig {
    /// Centre of the arc it covers, relative to the heading (rad). Default 0.
    pub angle: f64,
    /// Width of that arc (rad), in (0, 2 pi]. Default 2 pi (the whole rim).
    pub width: f64,
    /// It reads 1 when an edge is closer than this to the rim within the arc (m). Default 0.005.
    pub margin: f64,
    /// Update period and hardware read time.
    pub timing: SensorTiming,
}

impl Default for BumperConfig {
    fn default() -> Self {
        Self {
            angle: 0.0,
            width: 2.0 * std::f64::consts::PI,
            margin: 0.005,
            timing: SensorTiming::default(),
        }
    }
}

impl BumperConfig {
    /// 1 if an edge touches the rim (within the margin) inside the arc, else 0.
    #[inline]
    pub fn read(&self, centre: Vec2, heading: f64, radius: f64, near: &[Edge]) -> f64 {
        self.read_with_robots(centre, heading, radius, near, &[])
    }

    /// [`BumperConfig::read`] with the other robots' bodies too: a robot counts where its rim
    /// comes within the margin, at the bearing of its centre.
    #[inline]
    pub fn read_with_robots(
        &self,
        centre: Vec2,
        heading: f64,
        radius: f64,
        near: &[Edge],
        robots: &[Disc],
    ) -> f64 {
        let reach = radius + self.margin;
        let edge_contacts = near
            .iter()
            .map(|edge| (edge.closest_point(centre) - centre, 0.0));
        let robot_contacts = robots.iter().map(|d| (d.centre - centre, d.radius));
        for (offset, beyond) in edge_contacts.chain(robot_contacts) {
            let within = reach + beyond;
            if offset.norm_sq() >= within * within {
                continue;
            }
            if self.bears(offset, heading) {
                return 1.0;
            }
        }
        0.0
    }

    /// Whether a contact at `offset` from the centre lies on the bumper's arc.
    fn bears(&self, offset: Vec2, heading: f64) -> bool {
        self.width >= 2.0 * std::f64::consts::PI
            || wrap(crate::math::atan2(offset.y, offset.x) - heading - self.angle).abs()
                <= self.width / 2.0
    }
}

impl SensorKind for BumperConfig {
    const NOISE: Option<&'static Noise> = None;

    fn fitted(robot: &RobotConfig) -> impl Iterator<Item = Self> {
        robot.bumpers.iter().copied()
    }

    fn timing(&self) -> &SensorTiming {
        &self.timing
    }

    fn input_names(&self, nth: usize, names: &mut Vec<String>) {
        names.push(format!("bumper{}", nth + 1));
    }

    fn reach(&self, body_radius: f64) -> f64 {
        body_radius + self.margin
    }

    #[inline]
    fn read(&self, at: &Surroundings<'_>, _noise: &mut NoiseDraws<'_>, out: &mut [f64]) {
        out[0] = self.read_with_robots(at.centre, at.heading, at.body_radius, at.near, at.robots);
    }
}

impl Tables for BumperConfig {
    const EVENT: &'static str = "bumper";

    fn check_table(&self, key: &str) -> Check {
        self.check(key)
    }

    fn timing(&mut self) -> &mut SensorTiming {
        &mut self.timing
    }
}

impl BumperConfig {
    /// Checks its values; `key` is its key path in the scenario file (its timing is checked
    /// with the others', against dt).
    pub(crate) fn check(&self, key: &str) -> Check {
        finite(&format!("{key}.angle"), self.angle)?;
        within(
            &format!("{key}.width"),
            self.width,
            f64::MIN_POSITIVE,
            2.0 * PI,
            "numbers > 0 and <= 2 pi (rad)",
        )?;
        non_negative(&format!("{key}.margin"), self.margin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_bumper_feels_only_what_is_in_front() {
        let front = BumperConfig {
            width: 1.0,
            ..BumperConfig::default()
        };
        let wall_ahead = [Edge::new(Vec2::new(0.203, -1.0), Vec2::new(0.203, 1.0))];
        let wall_behind = [Edge::new(Vec2::new(-0.203, -1.0), Vec2::new(-0.203, 1.0))];
        let c = Vec2::new(0.0, 0.0);
        assert_eq!(front.read(c, 0.0, 0.2, &wall_ahead), 1.0);
        assert_eq!(front.read(c, 0.0, 0.2, &wall_behind), 0.0);
        assert_eq!(BumperConfig::default().read(c, 0.0, 0.2, &wall_behind), 1.0);
        let far = [Edge::new(Vec2::new(0.21, -1.0), Vec2::new(0.21, 1.0))];
        assert_eq!(front.read(c, 0.0, 0.2, &far), 0.0);
    }
}
