//! # ares-sim: the ARSim robot simulator core
//!
//! A headless re-creation of ARSim, Mattias Wahde's simulator for two-wheeled, differentially
//! steered robots: a circular body driven by two DC motors with gears, ray-traced IR proximity
//! sensors, wheel odometry, a compass, light sensors, a laser range finder, bumpers and a
//! range-and-bearing sensor that sees the other robots of a team ([`Swarm`]), in an arena of
//! polygons. Two physics profiles: `textbook` (the chapter's equations) and
//! `arsim-1.1.9` (exactly what ARSim v1.1.9 computes).
//!
//! A [`World`] is built once and stepped many times; [`World::step`] allocates nothing.
//! Independent worlds step faster together, stage by stage, in a [`WorldBatch`], with the same
//! bits as alone.
//!
//! ```
//! use ares_sim::{Scenario, run};
//! use std::path::Path;
//!
//! let toml = r#"
//!     physics = "arsim-1.1.9"
//!     [brain]
//!     kind = "constant"
//!     signals = [0.5, 0.5]
//! "#;
//! let scenario = Scenario::from_toml(toml, Path::new("example.toml")).unwrap();
//! let mut world = scenario.world();
//! let mut brain = scenario.brain();
//! let summary = run(&mut world, &mut brain, 1000, None);
//! assert!(summary.collided); // straight ahead into the east wall
//! ```

pub mod angle;
pub mod arena;
pub mod batch;
pub mod benchmark;
pub mod body;
pub mod brain;
pub mod brains;
pub mod edge_grid;
pub mod error;
pub mod export;
pub mod geometry;
pub mod math;
pub mod model_error;
pub mod motor;
pub mod neighbour_grid;
pub mod noise_source;
pub mod noise_streams;
pub mod profile;
pub mod record;
pub mod robot;
pub mod run;
pub mod run_team;
pub mod scenario;
pub mod sensors;
pub mod sight;
pub mod swarm;
pub mod swarm_benchmark;
pub mod timing;
pub mod world;
mod world_config;

pub use arena::{Arena, ArenaPreset, Light};
pub use ares_rng::{self as rng, Purpose, RngKey};
pub use batch::{BatchRuns, WorldBatch};
pub use body::Body;
pub use brain::Brain;
pub use brains::BrainConfig;
pub use error::ScenarioError;
pub use geometry::{Disc, Pose, Vec2};
pub use model_error::ModelError;
pub use motor::DcMotor;
pub use noise_source::{Noise, NoiseSource};
pub use profile::PhysicsProfile;
pub use record::MotionRecord;
pub use robot::RobotConfig;
pub use run::{RunSummary, run};
pub use run_team::{RobotTotals, TeamSummary, run_team};
pub use scenario::{Scenario, ScenarioConfig};
pub use swarm::{Swarm, SwarmOutcome};
pub use world::{StepOutcome, World, WorldConfig};
