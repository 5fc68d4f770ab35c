//! A range-and-bearing sensor: how near the nearest other robot is in each of K sectors around
//! the body, as the e-puck's range-and-bearing board tells a swarm robot where its neighbours
//! are.
//!
//! Sector 1 is centred straight ahead, the others follow anticlockwise, each 2 pi / K wide and
//! half open: sector k (1-based) holds the bearings from (2k - 3) pi / K, included, to
//! (2k - 1) pi / K, excluded, wrapped into (-pi, pi]. Its reading is 1 - d / range for the
//! nearest other robot whose centre lies in the sector at centre distance d <= range, and 0
//! when there is none. The board talks by infrared messages that pass over walls and other
//! robots in the model it stands for, so nothing occludes a robot: walls and the robots in
//! between are ignored.

use super::kind::{SensorKind, Surroundings, Tables};
use super::schedule::SensorTiming;
use crate::noise_source::Noise;
use crate::noise_streams::NoiseDraws;
use crate::robot::RobotConfig;
use crate::scenario::values::{Check, count, non_negative, positive};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The most sectors a range-and-bearing sensor may have.
pub const MAX_SECTORS: u32 = 16;

/// A range-and-bearing sensor as declared in a scenario file (`[robot.range_and_bearing]`;
/// not fitted unless declared).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RangeAndBearingConfig {
    /// Number of sectors K (1 to 16), each 2 pi / K wide, sector 1 centred straight ahead,
    /// then anticlockwise. Default 4.
    pub sectors: u32,
    /// The farthest a robot's centre can be and still be seen (m, > 0). Default 0.5.
    pub range: f64,
    /// Standard deviation of the additive normal noise on each sector's reading (reading
    /// units), the sum then clipped to [0, 1]. Default 0.
    pub noise: f64,
    /// Update period and hardware read time.
    pub timing: SensorTiming,
}

impl Default for RangeAndBearingConfig {
    fn default() -> Self {
        Self {
            sectors: 4,
            range: 0.5,
            noise: 0.0,
            timing: SensorTiming::default(),
        }
    }
}

/// A checked range-and-bearing sensor, with the factors of its reading precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeAndBearing {
    config: RangeAndBearingConfig,
    /// Sectors per radian, K / (2 pi).
    sectors_per_rad: f64,
    range_sq: f64,
}

impl RangeAndBearing {
    /// Builds the sensor from its (checked) configuration.
    pub fn new(config: RangeAndBearingConfig) -> Self {
        Self {
            config,
            sectors_per_rad: f64::from(config.sectors) / TAU,
            range_sq: config.range * config.range,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &RangeAndBearingConfig {
        &self.config
    }

    /// The sector (0-based) of a bearing relative to the heading (rad, in [-pi, pi]).
    #[inline]
    pub fn sector(&self, bearing: f64) -> usize {
        // Half a sector on, sector 0 starts at 0: the floor of the sector count there.
        let k = self.config.sectors as i64;
        ((bearing * self.sectors_per_rad + 0.5).floor() as i64).rem_euclid(k) as usize
    }

    /// Writes each sector's noise-free reading into `out` (one slot per sector), for a robot at
    /// `centre` heading (`cos_h`, `sin_h`) among `others`, the other robots' centres.
    #[inline]
    pub fn read_noise_free(
        &self,
        centre: crate::geometry::Vec2,
        cos_h: f64,
        sin_h: f64,
        others: impl Iterator<Item = crate::geometry::Vec2>,
        out: &mut [f64],
    ) {
        out.fill(0.0);
        for c in others {
            let offset = c - centre;
            let d_sq = offset.norm_sq();
            if d_sq > self.range_sq {
                continue;
            }
            // The offset in the body frame: x ahead, y to the left.
            let ahead = offset.x * cos_h + offset.y * sin_h;
            let left = offset.y * cos_h - offset.x * sin_h;
            let slot = &mut out[self.sector(crate::math::atan2(left, ahead))];
            *slot = slot.max(1.0 - d_sq.sqrt() / self.config.range);
        }
    }

    /// Applies the noise to one reading, given a standard normal draw.
    #[inline]
    pub fn add_noise(&self, reading: f64, normal: f64) -> f64 {
        (reading + self.config.noise * normal).clamp(0.0, 1.0)
    }
}

/// The range-and-bearing sensor's noise source, `[noise] range_and_bearing` (reading units per
/// sector).
pub const RANGE_AND_BEARING_NOISE: Noise = Noise {
    key: "range_and_bearing",
    about: "Range-and-bearing noise.",
    stream: 15,
    unit_level: 0.0,
    quiet_at_zero: true,
    fitted: |robot| robot.range_and_bearing.is_some(),
    set: |robot, level| {
        robot
            .range_and_bearing
            .iter_mut()
            .for_each(|s| s.noise = level)
    },
    level: |robot| robot.range_and_bearing.map_or(0.0, |s| s.noise),
};

impl SensorKind for RangeAndBearing {
    const NOISE: Option<&'static Noise> = Some(&RANGE_AND_BEARING_NOISE);

    fn fitted(robot: &RobotConfig) -> impl Iterator<Item = Self> {
        robot
            .range_and_bearing
            .map(RangeAndBearing::new)
            .into_iter()
    }

    fn timing(&self) -> &SensorTiming {
        &self.config.timing
    }

    /// One input per sector.
    fn inputs(&self) -> usize {
        self.config.sectors as usize
    }

    fn input_names(&self, _nth: usize, names: &mut Vec<String>) {
        names.extend((1..=self.config.sectors).map(|i| format!("rab{i}")));
    }

    /// It sees no edges (nothing occludes it).
    fn reach(&self, _body_radius: f64) -> f64 {
        0.0
    }

    /// A robot whose centre is within range has its rim within range too.
    fn robot_reach(&self, _body_radius: f64) -> f64 {
        self.config.range
    }

    #[inline(never)] // a loop of its own: see `Sensor::read`
    fn read(&self, at: &Surroundings<'_>, noise: &mut NoiseDraws<'_>, out: &mut [f64]) {
        let others = at.robots.iter().map(|d| d.centre);
        self.read_noise_free(at.centre, at.cos_h, at.sin_h, others, out);
        if self.config.noise > 0.0 {
            for r in out.iter_mut() {
                *r = self.add_noise(*r, noise.normal());
            }
        }
    }
}

impl Tables for RangeAndBearingConfig {
    const EVENT: &'static str = "range and bearing";

    fn check_table(&self, key: &str) -> Check {
        self.check(key)
    }

    fn timing(&mut self) -> &mut SensorTiming {
        &mut self.timing
    }
}

impl RangeAndBearingConfig {
    /// Checks its values; `key` is its key path in the scenario file (its timing is checked
    /// with the others', against dt).
    pub(crate) fn check(&self, key: &str) -> Check {
        count(
            &format!("{key}.sectors"),
            u64::from(self.sectors),
            1,
            u64::from(MAX_SECTORS),
        )?;
        positive(&format!("{key}.range"), self.range)?;
        non_negative(&format!("{key}.noise"), self.noise)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Vec2;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    fn sensor(sectors: u32, range: f64) -> RangeAndBearing {
        RangeAndBearing::new(RangeAndBearingConfig {
            sectors,
            range,
            ..RangeAndBearingConfig::default()
        })
    }

    /// The readings of a robot at `centre` heading `heading` among robots at `others`.
    fn read(s: &RangeAndBearing, centre: Vec2, heading: f64, others: &[Vec2]) -> Vec<f64> {
        let mut out = vec![f64::NAN; s.inputs()];
        let (sin_h, cos_h) = heading.sin_cos();
        s.read_noise_free(centre, cos_h, sin_h, others.iter().copied(), &mut out);
        out
    }

    fn at(distance: f64, bearing: f64) -> Vec2 {
        Vec2::from_angle(bearing) * distance
    }

    #[test]
    fn one_robot_per_quadrant_reads_one_minus_distance_over_range() {
        let s = sensor(4, 0.5);
        // Ahead 0.1 m, left 0.2 m, behind 0.3 m, right 0.4 m.
        let others = [
            at(0.1, 0.0),
            at(0.2, FRAC_PI_2),
            at(0.3, PI),
            at(0.4, -FRAC_PI_2),
        ];
        let got = read(&s, Vec2::new(0.0, 0.0), 0.0, &others);
        let want = [0.8, 0.6, 0.4, 0.2];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{got:?}");
        }
    }

    #[test]
    fn bearings_are_relative_to_the_heading_and_position() {
        let s = sensor(4, 0.5);
        let me = Vec2::new(1.0, -2.0);
        // Heading north: a robot due west is on the left (sector 2), one due north ahead.
        let got = read(
            &s,
            me,
            FRAC_PI_2,
            &[me + Vec2::new(-0.25, 0.0), me + Vec2::new(0.0, 0.45)],
        );
        assert!((got[0] - 0.1).abs() < 1e-12, "{got:?}");
        assert!((got[1] - 0.5).abs() < 1e-12, "{got:?}");
        assert_eq!((got[2], got[3]), (0.0, 0.0));
    }

    #[test]
    fn the_nearest_robot_of_a_sector_counts_and_beyond_range_none() {
        let s = sensor(8, 0.4);
        let others = [
            at(0.3, 0.1),
            at(0.1, -0.1),
            at(0.2, 0.2),
            at(0.41, FRAC_PI_2),
        ];
        let got = read(&s, Vec2::new(0.0, 0.0), 0.0, &others);
        assert!((got[0] - 0.75).abs() < 1e-12, "{got:?}");
        assert!(got[1..].iter().all(|&r| r == 0.0), "{got:?}");
        // Exactly at the range it reads 0 from the sector, not nothing: still 0.
        let edge = read(&s, Vec2::new(0.0, 0.0), 0.0, &[at(0.4, 0.0)]);
        assert!(edge[0].abs() < 1e-12, "{edge:?}");
    }

    #[test]
    fn sector_boundaries_lie_half_a_sector_either_side_of_each_centre() {
        let s = sensor(4, 1.0);
        let e = 1e-9;
        // Sector 1 spans [-pi/4, pi/4), sector 2 [pi/4, 3 pi/4), and so on.
        for (bearing, sector) in [
            (FRAC_PI_4 - e, 0),
            (FRAC_PI_4 + e, 1),
            (3.0 * FRAC_PI_4 - e, 1),
            (3.0 * FRAC_PI_4 + e, 2),
            (PI, 2),
            (-PI, 2),
            (-3.0 * FRAC_PI_4 - e, 2),
            (-3.0 * FRAC_PI_4 + e, 3),
            (-FRAC_PI_4 - e, 3),
            (-FRAC_PI_4 + e, 0),
        ] {
            assert_eq!(s.sector(bearing), sector, "bearing {bearing}");
            let got = read(&s, Vec2::new(0.0, 0.0), 0.0, &[at(0.5, bearing)]);
            let lit: Vec<usize> = (0..4).filter(|&i| got[i] > 0.0).collect();
            assert_eq!(lit, [sector], "bearing {bearing}: {got:?}");
        }
        // One sector covers everything; sixteen split it finely.
        assert_eq!(sensor(1, 1.0).sector(PI), 0);
        let fine = sensor(16, 1.0);
        assert_eq!(fine.sector(TAU / 16.0 + 1e-9), 1);
        assert_eq!(fine.sector(-TAU / 32.0 - 1e-9), 15);
    }

    #[test]
    fn noise_is_added_to_every_sector_and_clipped() {
        let s = RangeAndBearing::new(RangeAndBearingConfig {
            noise: 0.1,
            ..RangeAndBearingConfig::default()
        });
        assert!((s.add_noise(0.5, 1.0) - 0.6).abs() < 1e-12);
        assert_eq!(s.add_noise(0.0, -1.0), 0.0);
        assert_eq!(s.add_noise(0.95, 1.0), 1.0);
    }

    #[test]
    fn its_inputs_are_named_per_sector_and_it_looks_for_robots_not_edges() {
        let s = sensor(3, 0.7);
        let mut names = Vec::new();
        s.input_names(0, &mut names);
        assert_eq!(names, ["rab1", "rab2", "rab3"]);
        assert_eq!(s.reach(0.037), 0.0);
        assert_eq!(s.robot_reach(0.037), 0.7);
    }

    /// In a team, each robot's sectors see the others where they stood before the step.
    #[test]
    fn a_team_sees_each_other_at_the_analytic_readings() {
        use crate::arena::{Arena, ArenaPreset};
        use crate::brains::ConstantBrain;
        use crate::geometry::Pose;
        use crate::profile::PhysicsProfile;
        use crate::rng::RngKey;
        use crate::swarm::Swarm;
        use crate::world::WorldConfig;
        let config = WorldConfig {
            dt: 0.01,
            physics: PhysicsProfile::Textbook,
            stop_on_collision: false,
            arena: Arena::preset(ArenaPreset::ArsimDefault),
            robot: RobotConfig {
                ir_sensors: Vec::new(),
                range_and_bearing: Some(RangeAndBearingConfig {
                    sectors: 4,
                    range: 0.8,
                    ..RangeAndBearingConfig::default()
                }),
                ..RobotConfig::default()
            },
        };
        let pose = |x, y, heading| Pose { x, y, heading };
        // Robot 0 faces +x; robot 1 is 0.4 m ahead of it and faces it, robot 2 is 0.6 m to its
        // right and faces +y.
        let starts = [
            pose(0.0, 0.0, 0.0),
            pose(0.4, 0.0, PI),
            pose(0.0, -0.6, FRAC_PI_2),
        ];
        let mut team = Swarm::new(&config, &starts, &RngKey::default());
        let mut brains = [ConstantBrain([0.0, 0.0]); 3];
        team.step(&mut brains);
        let r = |i: usize| team.robots()[i].readings().to_vec();
        let close = |got: Vec<f64>, want: [f64; 4]| {
            assert!(
                got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-12),
                "{got:?} != {want:?}"
            );
        };
        close(r(0), [0.5, 0.0, 0.0, 0.25]);
        // Robot 1 sees robot 0 0.4 m ahead, and robot 2 0.72 m away at 56 degrees to its left.
        let d12 = (0.4f64 * 0.4 + 0.6 * 0.6).sqrt();
        close(r(1), [0.5, 1.0 - d12 / 0.8, 0.0, 0.0]);
        // Robot 2 sees robot 0 0.6 m ahead, and robot 1 0.72 m away at 34 degrees to its right:
        // in sector 1 too, but farther, so robot 0 sets its reading.
        close(r(2), [0.25, 0.0, 0.0, 0.0]);
    }

    /// Its noise comes from a stream of its own: fitting it, noisy or not, leaves every other
    /// reading and the motion of a lone robot exactly as they were without it.
    #[test]
    fn its_noise_changes_no_other_draw() {
        use crate::arena::{Arena, ArenaPreset};
        use crate::brains::ConstantBrain;
        use crate::profile::PhysicsProfile;
        use crate::rng::RngKey;
        use crate::world::{World, WorldConfig};
        let world = |rab: Option<RangeAndBearingConfig>| {
            let mut robot = RobotConfig {
                range_and_bearing: rab,
                ..RobotConfig::default()
            };
            robot.ir_sensors.iter_mut().for_each(|s| s.noise = 0.05);
            robot.motors.torque_noise = 0.01;
            let config = WorldConfig {
                dt: 0.01,
                physics: PhysicsProfile::Textbook,
                stop_on_collision: false,
                arena: Arena::preset(ArenaPreset::ArsimDefault),
                robot,
            };
            World::new(&config, &RngKey::from_seed(3))
        };
        let noisy = RangeAndBearingConfig {
            noise: 0.2,
            ..RangeAndBearingConfig::default()
        };
        let mut worlds = [
            world(None),
            world(Some(RangeAndBearingConfig::default())),
            world(Some(noisy)),
        ];
        let mut brain = ConstantBrain([0.4, 0.5]);
        let mut rab_read = 0.0;
        for _ in 0..300 {
            for w in &mut worlds {
                w.step(&mut brain);
            }
            let [plain, quiet, loud] = &worlds;
            for w in [quiet, loud] {
                assert_eq!(w.state(), plain.state());
                assert_eq!(w.readings()[..2], plain.readings()[..2], "the IR readings");
            }
            assert_eq!(
                quiet.readings()[2..],
                [0.0; 4],
                "a lone robot sees no other"
            );
            rab_read += loud.readings()[2..].iter().sum::<f64>();
        }
        assert!(rab_read > 0.0, "the noise shows in the readings");
    }
}
