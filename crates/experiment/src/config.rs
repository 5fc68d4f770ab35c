//! The experiment file as written: every section with its defaults; unknown keys are refused.

use crate::task::TaskConfig;
use crate::team::TeamConfig;
use ares_brain::NetworkSpec;
use ares_evo::OptimizerConfig;
use ares_sim::scenario::ArenaConfig;
use ares_sim::{ModelError, NoiseSource, PhysicsProfile, RobotConfig};
use serde::{Deserialize, Serialize};

/// An experiment: what to evolve, on which task, in which world, with which optimiser.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExperimentConfig {
    /// A short name, used for the run folder. Default "experiment".
    pub name: String,
    /// What the experiment is about.
    pub description: String,
    /// Master seed of every random draw of the run. Default 1.
    pub seed: u64,
    /// Time step, trial length and physics.
    pub simulation: SimulationConfig,
    /// The arena (as in scenario files).
    pub arena: ArenaConfig,
    /// The robot (as in scenario files; its start pose is replaced by each trial's).
    pub robot: RobotConfig,
    /// The noise the robot is evolved with; each given level replaces that of every sensor of
    /// its kind.
    pub noise: NoiseConfig,
    /// The network architecture; `inputs` is set from the robot's sensors.
    pub brain: NetworkSpec,
    /// The task: fitness function, trials, start poses.
    pub task: TaskConfig,
    /// The team each trial puts in the arena (default: one robot; not written then).
    #[serde(skip_serializing_if = "TeamConfig::is_default")]
    pub team: TeamConfig,
    /// The optimiser: `kind` (`ga`, ...) and that kind's own keys.
    pub optimizer: OptimizerConfig,
    /// Folder under which run folders are made. Default "results".
    pub output: String,
}

impl Default for ExperimentConfig {
    fn default() -> Self {
        Self {
            name: "experiment".into(),
            description: String::new(),
            seed: 1,
            simulation: SimulationConfig::default(),
            arena: ArenaConfig::default(),
            robot: RobotConfig::default(),
            noise: NoiseConfig::default(),
            brain: NetworkSpec::default(),
            task: TaskConfig::default(),
            team: TeamConfig::default(),
            optimizer: OptimizerConfig::default(),
            output: "results".into(),
        }
    }
}

/// The `[simulation]` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationConfig {
    /// Time step (s). Default 0.01.
    pub dt: f64,
    /// Steps per trial. Default 1000.
    pub steps: u64,
    /// Physics profile. Default "textbook".
    pub physics: PhysicsProfile,
    /// Whether a collision ends a trial (ARSim's behaviour). Default true.
    pub stop_on_collision: bool,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            dt: 0.01,
            steps: 1000,
            physics: PhysicsProfile::Textbook,
            stop_on_collision: true,
        }
    }
}

/// The `[noise]` table: standard deviations that replace the sensors' own, source by source
/// (the sources of [`NoiseSource`]), and per-trial perturbations of the robot's constants (the
/// ways a real robot differs from its model beyond noise).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseConfig {
    /// IR sensor noise (relative for ARSim's multiplicative noise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ir: Option<f64>,
    /// Odometer noise per wheel per step (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub odometer: Option<f64>,
    /// Compass noise (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub compass: Option<f64>,
    /// Motor torque noise (N m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motor: Option<f64>,
    /// Light sensor noise (reading units).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub light: Option<f64>,
    /// Laser range finder noise (m per ray).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub laser: Option<f64>,
    /// Range-and-bearing sensor noise (reading units per sector). Written only when above 0,
    /// so that the files and reports of robots without the sensor read as they did before it.
    #[serde(skip_serializing_if = "unset_or_zero")]
    pub range_and_bearing: Option<f64>,
    /// Miscalibrated IR sensors: each trial, each IR sensor's constants `a` and `b` (its
    /// reading) are scaled by `max(0, 1 + e)`, `e` normal with this standard deviation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ir_gain: Option<f64>,
    /// Unequal motors: each trial, the motors' torque constant is scaled by `max(0.05, 1 +
    /// e)`, `e` normal with this standard deviation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motor_gain: Option<f64>,
}

fn unset_or_zero(level: &Option<f64>) -> bool {
    level.is_none_or(|v| v == 0.0)
}

/// The per-trial perturbations, the sources of a `[noise]` table beyond the sensors' noise.
pub const PERTURBATIONS: [&str; 2] = ["ir_gain", "motor_gain"];

impl NoiseConfig {
    /// Every source's key, in the table's order: the sensors' ([`NoiseSource::ALL`]) then the
    /// [`PERTURBATIONS`]. The one list that checks, grids and reports go through.
    pub const SOURCES: [&'static str; 9] = [
        NoiseSource::ALL[0].key(),
        NoiseSource::ALL[1].key(),
        NoiseSource::ALL[2].key(),
        NoiseSource::ALL[3].key(),
        NoiseSource::ALL[4].key(),
        NoiseSource::ALL[5].key(),
        NoiseSource::ALL[6].key(),
        PERTURBATIONS[0],
        PERTURBATIONS[1],
    ];

    /// The level of source `name` (one of [`NoiseConfig::SOURCES`]).
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.slot(name).and_then(|v| *v)
    }

    /// The level of source `name`, to set it; None for an unknown name.
    pub fn slot(&mut self, name: &str) -> Option<&mut Option<f64>> {
        Some(match name {
            "ir" => &mut self.ir,
            "odometer" => &mut self.odometer,
            "compass" => &mut self.compass,
            "motor" => &mut self.motor,
            "light" => &mut self.light,
            "laser" => &mut self.laser,
            "range_and_bearing" => &mut self.range_and_bearing,
            "ir_gain" => &mut self.ir_gain,
            "motor_gain" => &mut self.motor_gain,
            _ => return None,
        })
    }

    /// Every source's level mapped by `f`.
    pub fn map(&self, f: impl Fn(Option<f64>) -> Option<f64>) -> Self {
        let mut out = *self;
        for name in Self::SOURCES {
            if let Some(v) = out.slot(name) {
                *v = f(*v);
            }
        }
        out
    }

    /// Writes the given sensor and motor noise levels into every sensor of their kind (the
    /// per-trial perturbations are drawn when each trial's world is built).
    pub fn apply(&self, robot: &mut RobotConfig) {
        for source in NoiseSource::ALL {
            if let Some(level) = self.get(source.key()) {
                source.set(robot, level);
            }
        }
    }

    /// The levels actually in effect on `robot` with these perturbations, every source filled
    /// in (0 for a sensor the robot does not carry).
    pub fn of(robot: &RobotConfig, perturbations: &NoiseConfig) -> Self {
        let mut out = Self::default();
        for source in NoiseSource::ALL {
            if let Some(slot) = out.slot(source.key()) {
                *slot = Some(source.level(robot));
            }
        }
        for name in PERTURBATIONS {
            if let Some(slot) = out.slot(name) {
                *slot = Some(perturbations.get(name).unwrap_or(0.0));
            }
        }
        out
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
}
