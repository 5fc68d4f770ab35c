//! # ares-experiment: experiments, tasks and fitness functions
//!
//! An experiment file (TOML) says what to evolve (a network architecture, from ares-brain), for
//! which task (obstacle avoidance, homing, exploration, wall following), in which world (the
//! simulator's arena and robot schema), with which noise and which genetic algorithm (ares-evo).
//! [`Experiment`] checks it and is the GA's fitness function: it decodes a genome into a
//! network, runs the task's trials in fresh worlds and scores them. With a `[team]` of several
//! robots, each trial is a [`ares_sim::Swarm`] in which every robot runs its own copy of the
//! network, scored by the team's tasks (aggregation, dispersion) or the mean of each robot's.
//!
//! ```
//! use ares_experiment::Experiment;
//! use std::path::Path;
//!
//! let toml = r#"
//!     name = "tiny"
//!     [simulation]
//!     steps = 50
//!     [task]
//!     trials = 2
//! "#;
//! let experiment = Experiment::from_toml(toml, Path::new("tiny.toml")).unwrap();
//! let genome = vec![0.0; experiment.spec().genome_len()];
//! let mut network = experiment.spec().decode(&genome).unwrap();
//! let (fitness, trials) = experiment.evaluate_network(&mut network, 0);
//! assert_eq!(trials.len(), 2);
//! assert_eq!(fitness, 0.0); // zero weights: the robot never moves
//! ```

pub mod champion;
mod champion_check;
pub mod champion_writer;
pub mod config;
pub mod descriptor;
pub mod error;
pub mod experiment;
mod experiment_check;
mod fitness;
mod noise;
pub mod own_keys;
mod start;
pub mod task;
pub mod tasks;
pub mod team;
mod team_check;
mod team_start;
mod team_trial;
mod trial;

pub use champion::{CHAMPION_FORMAT, ChampionFile};
pub use champion_writer::ChampionWriter;
pub use config::{ExperimentConfig, NoiseConfig, SimulationConfig};
pub use descriptor::{Describer, DescriptorKind};
pub use error::ExperimentError;
pub use experiment::Experiment;
pub use experiment_check::MAX_NAME_CHARS;
pub use task::{
    CollisionCost, Combine, StartRegion, Task, TaskConfig, TaskContext, TaskEntry, TaskKindConfig,
    TaskRegistry,
};
pub use tasks::TrialOutcome;
pub use team::TeamConfig;
