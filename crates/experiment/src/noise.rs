//! The `[noise]` table: one level per noise source the simulator declares
//! ([`NoiseSource::ALL`], each declared beside its sensor), then the per-trial perturbations.
//! Its keys, their order, what is written and what is refused all come from those
//! declarations, so a new sensor with noise is a key of this table without a word here.

use ares_sim::{ModelError, NoiseSource, RobotConfig};
use serde::de::{self, DeserializeSeed, MapAccess, Visitor};
use serde::ser::SerializeStruct;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// The `[noise]` table: standard deviations that replace the sensors' own, source by source
/// (the sources of [`NoiseSource`], each in the unit its sensor declares), and per-trial
/// perturbations of the robot's constants (the ways a real robot differs from its model beyond
/// noise). Unknown keys are refused; each given level is a number.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoiseConfig {
    /// The level of each [`NoiseSource`], by its index; None when not given.
    levels: [Option<f64>; NoiseSource::COUNT],
    /// Miscalibrated IR sensors: each trial, each IR sensor's constants `a` and `b` (its
    /// reading) are scaled by `max(0, 1 + e)`, `e` normal with this standard deviation.
    pub ir_gain: Option<f64>,
    /// Unequal motors: each trial, the motors' torque constant is scaled by `max(0.05, 1 +
    /// e)`, `e` normal with this standard deviation.
    pub motor_gain: Option<f64>,
}

/// The per-trial perturbations, the sources of a `[noise]` table beyond the sensors' noise.
pub const PERTURBATIONS: [&str; 2] = ["ir_gain", "motor_gain"];

/// How many keys a `[noise]` table has.
const KEYS: usize = NoiseSource::COUNT + PERTURBATIONS.len();

impl NoiseConfig {
    /// Every source's key, in the table's order: the sensors' ([`NoiseSource::ALL`]) then the
    /// [`PERTURBATIONS`]. The one list that checks, grids and reports go through.
    pub const SOURCES: [&'static str; KEYS] = {
        let mut keys = [""; KEYS];
        let mut i = 0;
        while i < KEYS {
            keys[i] = if i < NoiseSource::COUNT {
                NoiseSource::ALL[i].key()
            } else {
                PERTURBATIONS[i - NoiseSource::COUNT]
            };
            i += 1;
        }
        keys
    };

    /// Every source at the level it declares for a validation scale of 1 (ARSim v1.1.9's
    /// noise: IR sigma 0.02, odometer sigma 0.0001, 0 for the others), perturbations 0.
    pub const fn unit_levels() -> Self {
        let mut levels = [None; NoiseSource::COUNT];
        let mut i = 0;
        while i < NoiseSource::COUNT {
            levels[i] = Some(NoiseSource::ALL[i].noise().unit_level);
            i += 1;
        }
        Self {
            levels,
            ir_gain: Some(0.0),
            motor_gain: Some(0.0),
        }
    }

    /// The level given for `source`.
    pub fn level(&self, source: NoiseSource) -> Option<f64> {
        self.levels[source.index()]
    }

    /// The level of source `name` (one of [`NoiseConfig::SOURCES`]).
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.slot(name).and_then(|v| *v)
    }

    /// The level of source `name`, to set it; None for an unknown name.
    pub fn slot(&mut self, name: &str) -> Option<&mut Option<f64>> {
        Self::SOURCES
            .iter()
            .position(|&k| k == name)
            .map(|i| self.slot_at(i))
    }

    /// The level of the `i`th of [`NoiseConfig::SOURCES`].
    fn slot_at(&mut self, i: usize) -> &mut Option<f64> {
        match i.checked_sub(NoiseSource::COUNT) {
            None => &mut self.levels[i],
            Some(0) => &mut self.ir_gain,
            Some(_) => &mut self.motor_gain,
        }
    }

    /// Every source's level mapped by `f`.
    pub fn map(&self, f: impl Fn(Option<f64>) -> Option<f64>) -> Self {
        let mut out = *self;
        for i in 0..KEYS {
            let v = out.slot_at(i);
            *v = f(*v);
        }
        out
    }

    /// Writes the given sensor and motor noise levels into every sensor of their kind (the
    /// per-trial perturbations are drawn when each trial's world is built).
    pub fn apply(&self, robot: &mut RobotConfig) {
        for source in NoiseSource::ALL {
            if let Some(level) = self.level(source) {
                source.set(robot, level);
            }
        }
    }

    /// The levels actually in effect on `robot` with these perturbations, every source filled
    /// in (0 for a sensor the robot does not carry).
    pub fn of(robot: &RobotConfig, perturbations: &NoiseConfig) -> Self {
        Self {
            levels: NoiseSource::ALL.map(|s| Some(s.level(robot))),
            ir_gain: Some(perturbations.ir_gain.unwrap_or(0.0)),
            motor_gain: Some(perturbations.motor_gain.unwrap_or(0.0)),
        }
    }

    /// The per-trial perturbations as the simulator's model errors.
    pub fn model_error(&self) -> ModelError {
        ModelError {
            ir_gain: self.ir_gain.unwrap_or(0.0),
            motor_gain: self.motor_gain.unwrap_or(0.0),
        }
    }

    /// Whether any per-trial perturbation is set.
    pub fn perturbs(&self) -> bool {
        self.ir_gain.unwrap_or(0.0) > 0.0 || self.motor_gain.unwrap_or(0.0) > 0.0
    }

    /// The keys written, with their levels, in the table's order: each given level, but a
    /// source that is [`ares_sim::Noise::quiet_at_zero`] only when above 0.
    fn written(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        let mut copy = *self;
        (0..KEYS).filter_map(move |i| {
            let v = (*copy.slot_at(i))?;
            let quiet = NoiseSource::ALL
                .get(i)
                .is_some_and(|s| s.noise().quiet_at_zero);
            (!(quiet && v == 0.0)).then_some((Self::SOURCES[i], v))
        })
    }
}

impl Serialize for NoiseConfig {
    /// As a struct of its [`NoiseConfig::SOURCES`], the levels not given left out.
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut table = serializer.serialize_struct("NoiseConfig", self.written().count())?;
        for (key, v) in self.written() {
            table.serialize_field(key, &v)?;
        }
        table.end()
    }
}

impl<'de> Deserialize<'de> for NoiseConfig {
    /// From a struct of [`NoiseConfig::SOURCES`], any of them left out; an unknown or repeated
    /// key is refused at that key, as a derived struct with `deny_unknown_fields` refuses it.
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_struct("NoiseConfig", &NoiseConfig::SOURCES, Table)
    }
}

/// The visitor of a `[noise]` table.
struct Table;

impl<'de> Visitor<'de> for Table {
    type Value = NoiseConfig;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("struct NoiseConfig")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<NoiseConfig, A::Error> {
        let mut out = NoiseConfig::default();
        let mut seen = [false; KEYS];
        while let Some(i) = map.next_key_seed(Key)? {
            if seen[i] {
                return Err(de::Error::duplicate_field(NoiseConfig::SOURCES[i]));
            }
            seen[i] = true;
            *out.slot_at(i) = map.next_value()?;
        }
        Ok(out)
    }
}

/// A key of a `[noise]` table, as its index in [`NoiseConfig::SOURCES`].
struct Key;

impl<'de> DeserializeSeed<'de> for Key {
    type Value = usize;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<usize, D::Error> {
        deserializer.deserialize_identifier(self)
    }
}

impl Visitor<'_> for Key {
    type Value = usize;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("field identifier")
    }

    fn visit_str<E: de::Error>(self, key: &str) -> Result<usize, E> {
        NoiseConfig::SOURCES
            .iter()
            .position(|&k| k == key)
            .ok_or_else(|| E::unknown_field(key, &NoiseConfig::SOURCES))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every listed source is a key of the `[noise]` table and has its own slot.
    #[test]
    fn every_source_is_a_table_key_with_its_own_slot() {
        for (i, name) in NoiseConfig::SOURCES.iter().enumerate() {
            let level = 0.125 * (i + 1) as f64;
            let parsed: NoiseConfig = toml::from_str(&format!("{name} = {level}")).unwrap();
            assert_eq!(parsed.get(name), Some(level), "{name}");
            let others = NoiseConfig::SOURCES.iter().filter(|n| *n != name);
            assert!(others.clone().all(|n| parsed.get(n).is_none()), "{name}");
        }
    }

    /// The table reads and writes as the derived struct of named fields it once was: the keys
    /// in their order, levels not given left out, range and bearing only when above 0.
    #[test]
    fn the_table_is_written_as_it_always_was() {
        let src = "ir = 0.02\nodometer = 0.0001\nmotor = 0.0\nrange_and_bearing = 0.0\n\
                   motor_gain = 0.1\n";
        let parsed: NoiseConfig = toml::from_str(src).unwrap();
        let json = serde_json::to_string(&parsed).unwrap();
        assert_eq!(
            json,
            r#"{"ir":0.02,"odometer":0.0001,"motor":0.0,"motor_gain":0.1}"#
        );
        assert_eq!(parsed.get("range_and_bearing"), Some(0.0));
        let back: NoiseConfig = serde_json::from_str(&json).unwrap();
        assert_eq!(back.get("ir"), Some(0.02));
        let rab = r#"{"compass":0.5,"range_and_bearing":0.25}"#;
        let json = serde_json::to_string(&serde_json::from_str::<NoiseConfig>(rab).unwrap());
        assert_eq!(json.unwrap(), rab);
        let e = toml::from_str::<NoiseConfig>("sonar = 1.0\n").unwrap_err();
        assert!(e.to_string().contains("unknown field `sonar`"), "{e}");
        assert!(
            e.to_string().contains("`range_and_bearing`, `ir_gain`"),
            "{e}"
        );
    }
}
