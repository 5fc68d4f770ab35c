//! The robot's noise sources, each with the one key that experiment files, checks, validation
//! grids and reports know it by.
//!
//! A source's level is the standard deviation of every sensor of its kind (or of the motors'
//! torque noise); setting it writes that level into each such sensor. Each source is declared
//! as a [`Noise`] beside what it perturbs: a sensor kind in its own file, as its
//! [`crate::sensors::SensorKind::NOISE`] (so a new sensor with noise brings its source with it),
//! the odometer and the motors, which are no sensors of the registration list, in
//! [`EXTRA_SOURCES`]. [`NoiseSource::ALL`] is every declared source in the order of their
//! stream numbers; a new source takes a number above the others and so comes last.

use crate::motor::MOTOR_NOISE;
use crate::rng::Purpose;
use crate::robot::RobotConfig;
use crate::sensors::fitted::SENSOR_NOISE;
use crate::sensors::odometer::ODOMETER_NOISE;

/// A noise source as the sensor it perturbs declares it: its key, its random stream, and how a
/// level is written into a robot and read back.
#[derive(Clone, Copy, Debug)]
pub struct Noise {
    /// Its key in `[noise]` tables and `--noise` grids, e.g. `"laser"`.
    pub key: &'static str,
    /// One sentence for the experiment schema's `[noise]` table, with the unit of its level.
    pub about: &'static str,
    /// Its ChaCha stream number (see [`crate::RngKey::numbered`]): stable for ever, since every
    /// recorded run draws from it, and shared with no other source and no [`Purpose`]. A new
    /// source takes the next number above the others'.
    pub stream: u32,
    /// The level a champion evolved without noise is validated at for a scale of 1 (ARSim
    /// v1.1.9's noise: 0.02 for IR, 0.0001 for the odometer, 0 for the sources it lacks).
    pub unit_level: f64,
    /// Whether a `[noise]` level of 0 is left out when a table is written, so that the files
    /// and reports of robots without the sensor read as they did before it existed (true for
    /// every source newer than the first six).
    pub quiet_at_zero: bool,
    /// Whether a robot carries anything this source perturbs.
    pub fitted: fn(&RobotConfig) -> bool,
    /// Gives everything this source perturbs on a robot the standard deviation `level`.
    pub set: fn(&mut RobotConfig, level: f64),
    /// The level in effect on a robot: its first sensor's of this kind, 0 when none is fitted.
    pub level: fn(&RobotConfig) -> f64,
}

/// The sources that belong to no sensor kind of the registration list: the odometer and the
/// motors.
pub const EXTRA_SOURCES: [&Noise; 2] = [&ODOMETER_NOISE, &MOTOR_NOISE];

/// How many sources are declared: the sensor kinds' and [`EXTRA_SOURCES`].
const COUNT: usize = {
    let mut n = EXTRA_SOURCES.len();
    let mut i = 0;
    while i < SENSOR_NOISE.len() {
        if SENSOR_NOISE[i].is_some() {
            n += 1;
        }
        i += 1;
    }
    n
};

/// Every declared source, in stream-number order; checked at compile time for keys and stream
/// numbers that two sources (or a source and a [`Purpose`]) share.
const DECLARED: [&Noise; COUNT] = declared();

const fn declared() -> [&'static Noise; COUNT] {
    let mut all = [EXTRA_SOURCES[0]; COUNT];
    let mut n = 0;
    let mut i = 0;
    while i < SENSOR_NOISE.len() {
        if let Some(noise) = SENSOR_NOISE[i] {
            all[n] = noise;
            n += 1;
        }
        i += 1;
    }
    let mut i = 0;
    while i < EXTRA_SOURCES.len() {
        all[n] = EXTRA_SOURCES[i];
        n += 1;
        i += 1;
    }
    sort_by_stream(&mut all);
    check_unique(&all);
    all
}

/// Insertion sort on the stream numbers (a const fn cannot call `sort`).
const fn sort_by_stream(all: &mut [&'static Noise; COUNT]) {
    let mut i = 1;
    while i < COUNT {
        let mut j = i;
        while j > 0 && all[j - 1].stream > all[j].stream {
            let t = all[j - 1];
            all[j - 1] = all[j];
            all[j] = t;
            j -= 1;
        }
        i += 1;
    }
}

/// Stops the build when two sources share a stream number or a key, or a source takes a
/// [`Purpose`]'s number.
const fn check_unique(all: &[&'static Noise; COUNT]) {
    let mut i = 0;
    while i < COUNT {
        let mut j = i + 1;
        while j < COUNT {
            assert!(
                all[i].stream != all[j].stream,
                "two noise sources share a stream number"
            );
            assert!(
                !same(all[i].key, all[j].key),
                "two noise sources share a key"
            );
            j += 1;
        }
        let mut p = 0;
        while p < Purpose::ALL.len() {
            assert!(
                all[i].stream != Purpose::ALL[p].number(),
                "a noise source takes the stream number of a Purpose"
            );
            p += 1;
        }
        i += 1;
    }
}

/// Whether two strings are equal (a const fn cannot use `==` on them).
const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// A kind of noise a robot's model can carry: one of the declared [`Noise`] sources.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NoiseSource(u8);

impl std::fmt::Debug for NoiseSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "NoiseSource({})", self.key())
    }
}

impl NoiseSource {
    /// How many sources there are.
    pub const COUNT: usize = COUNT;

    /// Every source, in the order files and reports list them (that of their stream numbers).
    pub const ALL: [NoiseSource; COUNT] = {
        let mut all = [NoiseSource(0); COUNT];
        let mut i = 0;
        while i < COUNT {
            all[i] = NoiseSource(i as u8);
            i += 1;
        }
        all
    };

    /// IR proximity sensors (relative for ARSim's multiplicative noise).
    pub const IR: NoiseSource = NoiseSource::of(&crate::sensors::ir::IR_NOISE);
    /// Odometer: per wheel per step (m).
    pub const ODOMETER: NoiseSource = NoiseSource::of(&ODOMETER_NOISE);
    /// Motor torque (N m).
    pub const MOTOR: NoiseSource = NoiseSource::of(&MOTOR_NOISE);

    /// The source `noise` declares (found by its stream number).
    ///
    /// # Panics
    /// If `noise` is not declared (at compile time when called in a const).
    pub const fn of(noise: &Noise) -> NoiseSource {
        let mut i = 0;
        while i < COUNT {
            if DECLARED[i].stream == noise.stream {
                return NoiseSource(i as u8);
            }
            i += 1;
        }
        panic!("a noise source that is not declared")
    }

    /// Its declaration.
    pub const fn noise(self) -> &'static Noise {
        DECLARED[self.index()]
    }

    /// Its key in `[noise]` tables and `--noise` grids.
    pub const fn key(self) -> &'static str {
        DECLARED[self.0 as usize].key
    }

    /// Its position in [`NoiseSource::ALL`], to index per-source tables by.
    #[inline]
    pub const fn index(self) -> usize {
        self.0 as usize
    }

    /// The number of its random stream (see [`crate::RngKey::numbered`]): each source has its
    /// own stream.
    pub const fn stream(self) -> u32 {
        DECLARED[self.0 as usize].stream
    }

    /// The source called `key`.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.key() == key)
    }

    /// Whether `robot` has anything this source perturbs (the motors and odometer always).
    pub fn fitted(self, robot: &RobotConfig) -> bool {
        (self.noise().fitted)(robot)
    }

    /// Gives every sensor of this kind on `robot` the standard deviation `level`.
    pub fn set(self, robot: &mut RobotConfig, level: f64) {
        (self.noise().set)(robot, level);
    }

    /// The level in effect on `robot`: its first sensor's of this kind, 0 when none is fitted.
    pub fn level(self, robot: &RobotConfig) -> f64 {
        (self.noise().level)(robot)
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
        let compass = NoiseSource::from_key("compass").unwrap();
        assert!(!compass.fitted(&RobotConfig::default()));
    }

    /// Every recorded run draws each source from the stream it always had: the keys, their
    /// order, and the stream numbers (those of the `Purpose` variants they once were).
    #[test]
    fn the_sources_keep_their_keys_order_and_streams() {
        let keys: Vec<_> = NoiseSource::ALL.map(|s| (s.key(), s.stream())).into();
        assert_eq!(
            keys,
            [
                ("ir", 1),
                ("odometer", 2),
                ("compass", 3),
                ("motor", 4),
                ("light", 5),
                ("laser", 6),
                ("range_and_bearing", 15),
            ]
        );
        let quiet: Vec<_> = NoiseSource::ALL.map(|s| s.noise().quiet_at_zero).into();
        assert_eq!(quiet, [false, false, false, false, false, false, true]);
        assert_eq!(NoiseSource::IR.key(), "ir");
        assert_eq!(NoiseSource::ODOMETER.key(), "odometer");
        assert_eq!(NoiseSource::MOTOR.key(), "motor");
    }
}
