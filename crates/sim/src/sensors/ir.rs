//! Ray-traced IR proximity sensors, eqs. 1.48 to 1.52 of the chapter.

use super::kind::{SensorKind, Surroundings, Tables};
use super::ray::{fan, nearest_hit_with_robots, rotate};
use super::schedule::SensorTiming;
use crate::geometry::{Disc, Edge, Vec2};
use crate::noise_source::Noise;
use crate::noise_streams::NoiseDraws;
use crate::robot::RobotConfig;
use crate::scenario::values::{Check, count, finite, non_negative, positive, within};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// How noise enters an IR reading.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IrNoiseKind {
    /// ARSim's: s (1 + sigma n), then clipped to [0, 1].
    #[default]
    Multiplicative,
    /// The chapter's suggestion: s + sigma n, then clipped to [0, 1].
    Additive,
}

/// ARSim's two IR sensors, at +0.7854 and -0.7854 rad: a robot's default.
// ARSim's sensor angles are the literal 0.7854, not pi/4.
#[allow(clippy::approx_constant)]
pub(crate) fn arsim_pair() -> Vec<IrSensorConfig> {
    [0.7854, -0.7854]
        .map(|angle| IrSensorConfig {
            angle,
            ..IrSensorConfig::default()
        })
        .to_vec()
}

/// An IR sensor as declared in a scenario file. Defaults are ARSim's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IrSensorConfig {
    /// Direction relative to the heading (rad); the sensor sits on the body's rim there.
    pub angle: f64,
    /// Number of rays N (>= 1). Default 3.
    pub rays: u32,
    /// Opening angle gamma (rad), in [0, pi]. Default 0.5.
    pub opening: f64,
    /// Range r (m): rays meeting nothing nearer contribute 0. Default 1.
    pub range: f64,
    /// The constant a of eq. 1.50 (m^2). Default 0.03.
    pub a: f64,
    /// The constant b of eq. 1.50. Default 0.1.
    pub b: f64,
    /// Noise standard deviation sigma (relative for multiplicative noise). Default 0.
    pub noise: f64,
    /// How the noise enters. Default multiplicative (ARSim's).
    pub noise_kind: IrNoiseKind,
    /// Update period and hardware read time.
    pub timing: SensorTiming,
}

impl Default for IrSensorConfig {
    fn default() -> Self {
        Self {
            angle: 0.0,
            rays: 3,
            opening: 0.5,
            range: 1.0,
            a: 0.03,
            b: 0.1,
            noise: 0.0,
            noise_kind: IrNoiseKind::Multiplicative,
            timing: SensorTiming::default(),
        }
    }
}

/// What a reading looks at: the pose, the edges within reach with the bits of the sensors that
/// may see each, the sensor's own bit (0: no marks) and the other robots' bodies.
#[derive(Clone, Copy)]
struct View<'a> {
    centre: Vec2,
    cos_h: f64,
    sin_h: f64,
    near: &'a [Edge],
    near_sight: &'a [u64],
    sight_bit: u64,
    robots: &'a [Disc],
}

/// One ray of an IR sensor, precomputed in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
struct IrRay {
    /// Unit direction in the body frame (heading along +x).
    dir: Vec2,
    /// cos(kappa_i) of eq. 1.50.
    cos_kappa: f64,
}

/// A checked IR sensor with its rays precomputed relative to the body.
#[derive(Clone, Debug, PartialEq)]
pub struct IrSensor {
    config: IrSensorConfig,
    /// Mounting point in the body frame (m).
    mount: Vec2,
    rays: Vec<IrRay>,
    /// A disc in the body frame holding every point a ray can meet nearer than the range:
    /// edges and bodies clear of it read 0, so the rays skip them.
    sight: Disc,
}

/// Margin on the sight disc's radius, relative and absolute (m): far above rounding, so that
/// skipping what lies outside never changes a reading.
const SIGHT_MARGIN: (f64, f64) = (1e-9, 1e-9);

/// A disc holding the sector of radius `range` and opening `opening` (rad) with apex `mount`
/// and axis `axis`: up to an opening of 2 pi / 3 the circle through the apex and the arc's two
/// ends (the smallest such disc up to pi / 2), beyond it the range's circle about the apex.
fn sight_disc(mount: Vec2, axis: Vec2, opening: f64, range: f64) -> Disc {
    let cos_half = crate::math::cos((opening / 2.0).clamp(0.0, PI));
    let (centre, radius) = if cos_half > 0.5 {
        let circum = range / (2.0 * cos_half);
        (mount + axis * circum, circum)
    } else {
        (mount, range)
    };
    Disc {
        centre,
        radius: radius * (1.0 + SIGHT_MARGIN.0) + SIGHT_MARGIN.1,
    }
}

impl IrSensor {
    /// Builds the sensor for a body of radius `body_radius`.
    pub fn new(config: IrSensorConfig, body_radius: f64) -> Self {
        let rays = fan(0.0, config.opening, config.rays)
            .map(|kappa| IrRay {
                dir: Vec2::from_angle(config.angle + kappa),
                cos_kappa: crate::math::cos(kappa),
            })
            .collect();
        let axis = Vec2::from_angle(config.angle);
        let mount = axis * body_radius;
        Self {
            config,
            mount,
            rays,
            sight: sight_disc(mount, axis, config.opening, config.range),
        }
    }

    /// The sensor's configuration.
    pub fn config(&self) -> &IrSensorConfig {
        &self.config
    }

    /// The sensor's position in the world for a robot at `centre` with heading cosine and sine.
    #[inline]
    pub fn position(&self, centre: Vec2, cos_h: f64, sin_h: f64) -> Vec2 {
        centre + rotate(self.mount, cos_h, sin_h)
    }

    /// World-frame unit directions of the rays.
    pub fn ray_directions(&self, cos_h: f64, sin_h: f64) -> impl Iterator<Item = Vec2> + '_ {
        self.rays.iter().map(move |r| rotate(r.dir, cos_h, sin_h))
    }

    /// The noise-free reading s of eq. 1.52 (the mean of the rays' rho_i, eq. 1.50), from the
    /// edges within reach of the robot and the other robots' bodies (discs) within reach.
    /// Every ray is cast against every edge: the reference that the world's reading, which
    /// skips what lies out of sight, equals bit for bit.
    pub fn read(
        &self,
        centre: Vec2,
        cos_h: f64,
        sin_h: f64,
        near: &[Edge],
        robots: &[Disc],
    ) -> f64 {
        let view = View {
            centre,
            cos_h,
            sin_h,
            near,
            near_sight: &[],
            sight_bit: 0,
            robots,
        };
        self.read_in(&view)
    }

    /// The noise-free reading at `at` for the sensor with sight bit `sight_bit`.
    #[inline(always)]
    pub(crate) fn clean_reading(&self, at: &Surroundings<'_>, sight_bit: u64) -> f64 {
        let view = View {
            centre: at.centre,
            cos_h: at.cos_h,
            sin_h: at.sin_h,
            near: at.near,
            near_sight: at.near_sight,
            sight_bit,
            robots: at.robots,
        };
        self.read_sighted(&view, at.in_sight)
    }

    /// [`IrSensor::clean_reading`] of a lone robot's sensor that has an edge in sight (its bit
    /// `sight_bit` is among `at.in_sight`): the fan is turned into the world frame at once,
    /// with none of the tests the general reading makes first. The same reading, bit for bit.
    #[inline]
    pub(crate) fn reading_in_sight(&self, at: &Surroundings<'_>, sight_bit: u64) -> f64 {
        match self.rays.len() {
            1 => self.fan_in_sight::<1>(at, sight_bit),
            2 => self.fan_in_sight::<2>(at, sight_bit),
            3 => self.fan_in_sight::<3>(at, sight_bit),
            4 => self.fan_in_sight::<4>(at, sight_bit),
            _ => None,
        }
        .unwrap_or_else(|| self.clean_reading(at, sight_bit))
    }

    /// [`IrSensor::reading_in_sight`] for a fan of N rays (None if it has another number).
    #[inline(always)]
    fn fan_in_sight<const N: usize>(&self, at: &Surroundings<'_>, sight_bit: u64) -> Option<f64> {
        let rays: &[IrRay; N] = self.rays.as_slice().try_into().ok()?;
        let (cos_h, sin_h) = (at.cos_h, at.sin_h);
        let fan = (
            self.position(at.centre, cos_h, sin_h),
            rays.map(|r| rotate(r.dir, cos_h, sin_h)),
        );
        let mut best = [f64::INFINITY; N];
        for (edge, &mask) in at.near.iter().zip(at.near_sight) {
            if mask & sight_bit != 0 {
                Self::cast_edge(edge, &fan, &mut best);
            }
        }
        let sum = rays
            .iter()
            .zip(best)
            .fold(0.0, |sum, (ray, d)| sum + self.rho(ray, d));
        Some(sum / N as f64)
    }

    /// [`IrSensor::read_in`] given `in_sight`, the bits of every sensor with an edge in sight.
    #[inline(always)]
    fn read_sighted(&self, view: &View<'_>, in_sight: u64) -> f64 {
        // Nothing in sight, and no robots to see: every ray reads 0.
        if in_sight & view.sight_bit == 0 && view.sight_bit != 0 && view.robots.is_empty() {
            0.0
        } else {
            self.read_in(view)
        }
    }

    /// [`IrSensor::read`] skipping the edges and the robots that lie out of sight.
    #[inline(always)]
    fn read_in(&self, view: &View<'_>) -> f64 {
        // Two copies of the ray loop: a lone robot's (most runs) carries nothing for robots.
        if view.robots.is_empty() {
            self.read_among::<false>(view)
        } else {
            self.read_among::<true>(view)
        }
    }

    /// [`IrSensor::read_in`], among other robots if `ROBOTS`.
    #[inline]
    fn read_among<const ROBOTS: bool>(&self, view: &View<'_>) -> f64 {
        if view.near.is_empty() && !ROBOTS {
            return 0.0; // every ray reads 0, and so does their mean
        }
        let sum = match self.rays.len() {
            1 => self.fan_sum::<1, ROBOTS>(view),
            2 => self.fan_sum::<2, ROBOTS>(view),
            3 => self.fan_sum::<3, ROBOTS>(view),
            4 => self.fan_sum::<4, ROBOTS>(view),
            _ => None,
        };
        let sum = sum.unwrap_or_else(|| {
            let origin = self.position(view.centre, view.cos_h, view.sin_h);
            self.rays.iter().fold(0.0, |sum, ray| {
                let dir = rotate(ray.dir, view.cos_h, view.sin_h);
                let d = nearest_hit_with_robots(origin, dir, view.near, view.robots);
                sum + self.rho(ray, d)
            })
        });
        sum / self.rays.len() as f64
    }

    /// rho_i of eq. 1.50 for a ray whose nearest wall is `d` away.
    #[inline]
    fn rho(&self, ray: &IrRay, d: f64) -> f64 {
        let c = &self.config;
        if d <= 0.0 {
            1.0
        } else if d < c.range {
            (ray.cos_kappa * (c.a / (d * d) + c.b)).min(1.0)
        } else {
            0.0
        }
    }

    /// The ray origin and the world-frame ray directions at the view's pose.
    #[inline(always)]
    fn fan<const N: usize>(&self, rays: &[IrRay; N], view: &View<'_>) -> (Vec2, [Vec2; N]) {
        let (cos_h, sin_h) = (view.cos_h, view.sin_h);
        (
            self.position(view.centre, cos_h, sin_h),
            rays.map(|r| rotate(r.dir, cos_h, sin_h)),
        )
    }

    /// Shortens each ray's nearest hit to `edge` where it meets it nearer.
    #[inline(always)]
    fn cast_edge<const N: usize>(edge: &Edge, fan: &(Vec2, [Vec2; N]), best: &mut [f64; N]) {
        let w = edge.start - fan.0;
        let tn = w.cross(edge.dir);
        for (b, &dir) in best.iter_mut().zip(&fan.1) {
            if let Some(t) = edge.cast_ray_from(w, tn, dir)
                && t < *b
            {
                *b = t;
            }
        }
    }

    /// The sum of the rho_i of a fan of N rays (None if the sensor has another number), edge
    /// by edge so that the rays share what depends only on the edge and the origin; the same
    /// hits, in the same order, as casting ray by ray. What is out of sight is skipped, and
    /// the rays are turned into the world frame only once something is in it.
    #[inline]
    fn fan_sum<const N: usize, const ROBOTS: bool>(&self, view: &View<'_>) -> Option<f64> {
        let rays: &[IrRay; N] = self.rays.as_slice().try_into().ok()?;
        let mut best = [f64::INFINITY; N];
        let mut fan: Option<(Vec2, [Vec2; N])> = None;
        if view.sight_bit == 0 {
            // No marks: every edge within reach.
            for edge in view.near {
                Self::cast_edge(
                    edge,
                    fan.get_or_insert_with(|| self.fan(rays, view)),
                    &mut best,
                );
            }
        } else {
            for (edge, &mask) in view.near.iter().zip(view.near_sight) {
                if mask & view.sight_bit != 0 {
                    let f = fan.get_or_insert_with(|| self.fan(rays, view));
                    Self::cast_edge(edge, f, &mut best);
                }
            }
        }
        if ROBOTS {
            // Robots are listed out to the farthest-seeing sensor's reach.
            let sight = view.centre + rotate(self.sight.centre, view.cos_h, view.sin_h);
            for disc in view.robots {
                let apart = self.sight.radius + disc.radius;
                if (disc.centre - sight).norm_sq() > apart * apart {
                    continue;
                }
                let (origin, dirs) = fan.get_or_insert_with(|| self.fan(rays, view));
                for (b, &dir) in best.iter_mut().zip(dirs.iter()) {
                    if let Some(t) = disc.cast_ray(*origin, dir)
                        && t < *b
                    {
                        *b = t;
                    }
                }
            }
        }
        if fan.is_none() {
            return Some(0.0); // nothing in sight: every ray reads 0
        }
        Some(
            rays.iter()
                .zip(best)
                .fold(0.0, |sum, (ray, d)| sum + self.rho(ray, d)),
        )
    }

    /// Applies the sensor's noise to a reading, given a standard normal draw.
    #[inline]
    pub fn add_noise(&self, reading: f64, normal: f64) -> f64 {
        let noisy = match self.config.noise_kind {
            IrNoiseKind::Multiplicative => reading * (1.0 + self.config.noise * normal),
            IrNoiseKind::Additive => reading + self.config.noise * normal,
        };
        noisy.clamp(0.0, 1.0)
    }
}

/// The IR sensors' noise source, `[noise] ir` (relative for ARSim's multiplicative noise).
pub const IR_NOISE: Noise = Noise {
    key: "ir",
    about: "IR noise, replacing every IR sensor's.",
    stream: 1,
    unit_level: 0.02,
    quiet_at_zero: false,
    fitted: |robot| !robot.ir_sensors.is_empty(),
    set: |robot, level| robot.ir_sensors.iter_mut().for_each(|s| s.noise = level),
    level: |robot| robot.ir_sensors.first().map_or(0.0, |s| s.noise),
};

impl SensorKind for IrSensor {
    const NOISE: Option<&'static Noise> = Some(&IR_NOISE);

    fn fitted(robot: &RobotConfig) -> impl Iterator<Item = Self> {
        let radius = robot.body.radius;
        robot
            .ir_sensors
            .iter()
            .map(move |c| IrSensor::new(*c, radius))
    }

    fn timing(&self) -> &SensorTiming {
        &self.config.timing
    }

    fn input_names(&self, nth: usize, names: &mut Vec<String>) {
        names.push(format!("ir{}", nth + 1));
    }

    fn reach(&self, body_radius: f64) -> f64 {
        body_radius + self.config.range
    }

    fn sight(&self) -> Option<Disc> {
        Some(self.sight)
    }

    #[inline]
    fn read(&self, at: &Surroundings<'_>, noise: &mut NoiseDraws<'_>, out: &mut [f64]) {
        let mut r = self.clean_reading(at, at.sight_bit);
        if self.config.noise > 0.0 {
            r = self.add_noise(r, noise.normal());
        }
        out[0] = r;
    }
}

impl Tables for IrSensorConfig {
    const EVENT: &'static str = "ir";

    fn check_table(&self, key: &str) -> Check {
        self.check(key)
    }

    fn timing(&mut self) -> &mut SensorTiming {
        &mut self.timing
    }
}

impl IrSensorConfig {
    /// Checks its values; `key` is its key path in the scenario file (its timing is checked
    /// with the others', against dt).
    pub(crate) fn check(&self, key: &str) -> Check {
        finite(&format!("{key}.angle"), self.angle)?;
        count(&format!("{key}.rays"), u64::from(self.rays), 1, 1000)?;
        within(
            &format!("{key}.opening"),
            self.opening,
            0.0,
            PI,
            "numbers from 0 to pi (rad)",
        )?;
        positive(&format!("{key}.range"), self.range)?;
        non_negative(&format!("{key}.a"), self.a)?;
        non_negative(&format!("{key}.b"), self.b)?;
        non_negative(&format!("{key}.noise"), self.noise)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sight::{BodyEdge, Sights};
    use proptest::prelude::*;

    proptest! {
        /// Skipping what lies out of sight changes no reading, bit for bit: random sensors
        /// (openings up to pi, so both shapes of sight disc), random edges around a robot at a
        /// random pose, near ones and grazing ones, with and without other robots.
        #[test]
        fn sighted_reading_equals_casting_every_ray(
            angle in -3.2f64..3.2,
            rays in 1u32..7,
            opening in 0.0f64..std::f64::consts::PI,
            range in 0.01f64..0.5,
            radius in 0.01f64..0.2,
            heading in -3.2f64..3.2,
            centre in (-1.0f64..1.0, -1.0f64..1.0),
            ends in prop::collection::vec((-1.5f64..1.5, -1.5f64..1.5, -1.5f64..1.5, -1.5f64..1.5), 1..12),
            robots in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 0..3),
        ) {
            let config = IrSensorConfig { angle, rays, opening, range, ..IrSensorConfig::default() };
            let sensor = IrSensor::new(config, radius);
            let mut sights = Sights::default();
            let bit = sights.add(SensorKind::sight(&sensor));
            let centre = Vec2::new(centre.0, centre.1);
            let (sin_h, cos_h) = heading.sin_cos();
            // Half the edges pass close by the sensor, so that many are in sight.
            let near: Vec<Edge> = ends
                .iter()
                .enumerate()
                .map(|(i, &(ax, ay, bx, by))| {
                    let k = if i % 2 == 0 { 0.2 } else { 1.0 };
                    Edge::new(centre + Vec2::new(ax, ay) * k, centre + Vec2::new(bx, by) * k)
                })
                .collect();
            let masks: Vec<u64> = near
                .iter()
                .map(|e| sights.mask(&BodyEdge::new(e, centre, cos_h, sin_h)))
                .collect();
            let in_sight = masks.iter().fold(0, |a, m| a | m);
            let discs: Vec<Disc> = robots
                .iter()
                .map(|&(x, y)| Disc { centre: centre + Vec2::new(x, y) * 0.3, radius: 0.03 })
                .collect();
            for others in [&[][..], &discs[..]] {
                let reference = sensor.read(centre, cos_h, sin_h, &near, others);
                let marked = View {
                    centre,
                    cos_h,
                    sin_h,
                    near: &near,
                    near_sight: &masks,
                    sight_bit: bit,
                    robots: others,
                };
                let sighted = sensor.read_sighted(&marked, in_sight);
                prop_assert_eq!(sighted.to_bits(), reference.to_bits(), "{} vs {}", sighted, reference);
            }
        }
    }

    fn wall_at(x: f64) -> Vec<Edge> {
        vec![Edge::new(Vec2::new(x, -5.0), Vec2::new(x, 5.0))]
    }

    #[test]
    fn reading_against_a_wall_at_known_distance() {
        // Robot at the origin facing +x, sensor straight ahead on a rim of radius 0.2; the wall is
        // 0.5 m from the sensor. Rays at kappa = -0.25, 0, 0.25 travel 0.5 / cos(kappa).
        let s = IrSensor::new(IrSensorConfig::default(), 0.2);
        let edges = wall_at(0.7);
        let reading = s.read(Vec2::new(0.0, 0.0), 1.0, 0.0, &edges, &[]);
        let rho = |k: f64| {
            let d = 0.5 / k.cos();
            (k.cos() * (0.03 / (d * d) + 0.1)).min(1.0)
        };
        let expected = (rho(-0.25) + rho(0.0) + rho(0.25)) / 3.0;
        assert!(
            (reading - expected).abs() < 1e-15,
            "{reading} vs {expected}"
        );
        // By hand: (0.22 + 2 * 0.96891 * (0.03 / 0.51603^2 + 0.1)) / 3 = 0.21070.
        assert!((expected - 0.21070).abs() < 1e-5, "{expected}");
    }

    #[test]
    fn reading_saturates_close_and_vanishes_beyond_range() {
        let s = IrSensor::new(IrSensorConfig::default(), 0.2);
        assert_eq!(
            s.read(Vec2::new(0.0, 0.0), 1.0, 0.0, &wall_at(0.21), &[]),
            1.0
        );
        assert_eq!(
            s.read(Vec2::new(0.0, 0.0), 1.0, 0.0, &wall_at(1.3), &[]),
            0.0
        );
    }

    #[test]
    fn noise_is_clipped() {
        let s = IrSensor::new(
            IrSensorConfig {
                noise: 0.5,
                ..IrSensorConfig::default()
            },
            0.2,
        );
        assert_eq!(s.add_noise(0.8, 1.0), 1.0);
        assert_eq!(s.add_noise(0.4, 1.0), 0.6000000000000001);
        assert_eq!(s.add_noise(0.4, -3.0), 0.0);
    }
}
