//! The `[task]` table as written: `kind`, the keys every task shares, and the kind's own keys,
//! kept as written until the kind's config type reads them (see [`super::TaskRegistry`]).

use super::settings::{CollisionCost, Combine, StartRegion};
use crate::descriptor::DescriptorKind;
use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The `[task]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskConfig {
    /// The task: "obstacle-avoidance" (default), "homing", "exploration", "wall-following",
    /// or a team's "aggregation" or "dispersion" (see [`crate::tasks`]).
    pub kind: String,
    /// Trials per evaluation, each from its own start pose. Default 3; 1 to 1000.
    pub trials: u64,
    /// How trial fitnesses are combined: "mean" (default) or "min".
    pub combine: Combine,
    /// Where trials start.
    pub start: StartRegion,
    /// Wheel speed that counts as full speed in the speed terms (m/s). Default: the robot's
    /// top speed (both signals 1), found by simulation.
    pub max_speed: Option<f64>,
    /// Trials of the fixed selection set on which each generation's best is re-tested to pick
    /// the run's champion (0: the champion is the best evaluation ever, however lucky its
    /// trials were). Default 20; 0 to 1000.
    pub selection_trials: u64,
    /// How many of each generation's best (by their evaluation) are re-tested on the
    /// selection set. Default 1; 1 to 100.
    pub selection_candidates: usize,
    /// Fresh trials on which the run's final champion is re-measured when a session ends, for
    /// an honest record of its fitness (trials never used to choose it). Default 100; 0 to
    /// 10 000 (0: no re-measurement).
    pub measure_trials: u64,
    /// What a collision costs a trial: "zero-trial" (default) or "forfeit-rest".
    pub collision: CollisionCost,
    /// The behaviour descriptor each trial reports beside its fitness, for quality-diversity
    /// and novelty search: "final-position", "trajectory" or "motion" (see
    /// [`DescriptorKind`]). Default none.
    pub descriptor: Option<DescriptorKind>,
    /// Positions a "trajectory" descriptor samples. Default 10; 1 to 1000.
    pub descriptor_samples: usize,
    /// The kind's own keys as written (e.g. homing's `light`), read by the kind's config.
    pub own: toml::Table,
}

impl Default for TaskConfig {
    fn default() -> Self {
        Self {
            kind: "obstacle-avoidance".into(),
            trials: 3,
            combine: Combine::Mean,
            start: StartRegion::default(),
            max_speed: None,
            selection_trials: 20,
            selection_candidates: 1,
            measure_trials: 100,
            collision: CollisionCost::ZeroTrial,
            descriptor: None,
            descriptor_samples: 10,
            own: toml::Table::new(),
        }
    }
}

impl TaskConfig {
    /// The keys every task shares, besides `kind`.
    pub const SHARED_KEYS: [&'static str; 10] = [
        "trials",
        "combine",
        "start",
        "max_speed",
        "selection_trials",
        "selection_candidates",
        "measure_trials",
        "collision",
        "descriptor",
        "descriptor_samples",
    ];
}

impl<'de> Deserialize<'de> for TaskConfig {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_map(TaskVisitor)
    }
}

struct TaskVisitor;

impl<'de> Visitor<'de> for TaskVisitor {
    type Value = TaskConfig;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a [task] table")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<TaskConfig, A::Error> {
        let mut t = TaskConfig::default();
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "kind" => t.kind = map.next_value()?,
                "trials" => t.trials = map.next_value()?,
                "combine" => t.combine = map.next_value()?,
                "start" => t.start = map.next_value()?,
                "max_speed" => t.max_speed = map.next_value()?,
                "selection_trials" => t.selection_trials = map.next_value()?,
                "selection_candidates" => t.selection_candidates = map.next_value()?,
                "measure_trials" => t.measure_trials = map.next_value()?,
                "collision" => t.collision = map.next_value()?,
                "descriptor" => t.descriptor = Some(map.next_value()?),
                "descriptor_samples" => t.descriptor_samples = map.next_value()?,
                _ => {
                    let value: toml::Value = map.next_value()?;
                    t.own.insert(key, value);
                }
            }
        }
        Ok(t)
    }
}

/// Written as `kind`, the kind's own keys, then the shared keys (the start region last, a
/// table after the values, as TOML needs).
impl Serialize for TaskConfig {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(None)?;
        map.serialize_entry("kind", &self.kind)?;
        for (key, value) in &self.own {
            map.serialize_entry(key, value)?;
        }
        map.serialize_entry("trials", &self.trials)?;
        map.serialize_entry("combine", &self.combine)?;
        if let Some(v) = self.max_speed {
            map.serialize_entry("max_speed", &v)?;
        }
        map.serialize_entry("selection_trials", &self.selection_trials)?;
        map.serialize_entry("selection_candidates", &self.selection_candidates)?;
        map.serialize_entry("measure_trials", &self.measure_trials)?;
        map.serialize_entry("collision", &self.collision)?;
        if let Some(d) = self.descriptor {
            map.serialize_entry("descriptor", &d)?;
            map.serialize_entry("descriptor_samples", &self.descriptor_samples)?;
        }
        map.serialize_entry("start", &self.start)?;
        map.end()
    }
}
