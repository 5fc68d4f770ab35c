//! The experiment file as written: every section with its defaults; unknown keys are refused.

pub use crate::noise::{NoiseConfig, PERTURBATIONS};
use crate::task::TaskConfig;
use crate::team::TeamConfig;
use ares_brain::NetworkSpec;
use ares_evo::OptimizerConfig;
use ares_sim::scenario::ArenaConfig;
use ares_sim::{PhysicsProfile, RobotConfig};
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
