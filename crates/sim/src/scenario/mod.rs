//! Scenario files: one simulation described in TOML, checked into a ready world and brain.
//!
//! Every key is optional and takes ARSim's value when omitted; unknown keys are refused. The
//! raw file is read into [`ScenarioConfig`] (serde), then [`ScenarioConfig::check`] validates it
//! into a [`Scenario`], so that every later stage works with valid values only.

mod arity;
pub(crate) mod check;
pub(crate) mod dynamics;
pub mod locate;
pub mod polygon;
pub mod quote;
mod read;
pub mod team;
pub(crate) mod values;
mod written;

pub use arity::check_lengths;
pub use check::Problem;
pub use read::read_text;
pub use team::TeamConfig;
pub use written::Written;

use crate::arena::{Arena, ArenaPreset, Light};
use crate::brain::Brain;
use crate::brains::BrainConfig;
use crate::error::ScenarioError;
use crate::geometry::{Pose, Vec2};
use crate::profile::PhysicsProfile;
use crate::rng::RngKey;
use crate::robot::RobotConfig;
use crate::swarm::Swarm;
use crate::world::{World, WorldConfig};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The most steps a scenario may ask for.
pub const MAX_STEPS: u64 = 10_000_000;

/// A scenario file as written (every field defaulted).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioConfig {
    /// At most this many steps (1 to 10 000 000). Default 1000.
    pub steps: u64,
    /// Time step (s), in (0, 1]. Default 0.01.
    pub dt: f64,
    /// Physics profile: "textbook" (default) or "arsim-1.1.9".
    pub physics: PhysicsProfile,
    /// Master seed of every noise source and stochastic brain. Default 0.
    pub seed: u64,
    /// Whether a collision ends the run (ARSim's behaviour). Default true.
    pub stop_on_collision: bool,
    /// The arena.
    pub arena: ArenaConfig,
    /// The robot: every robot's hardware, and the lone robot's start pose.
    pub robot: RobotConfig,
    /// Several robots in the arena, each with its own start pose (see [`team`]). Default: none,
    /// one robot started at `[robot]`'s pose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub team: Option<TeamConfig>,
    /// The brain (each robot of a team runs its own). Default: ARSim's random walk.
    pub brain: BrainConfig,
    /// Hardware durations of the per-step events.
    pub timing: TimingConfig,
}

impl Default for ScenarioConfig {
    fn default() -> Self {
        Self {
            steps: 1000,
            dt: 0.01,
            physics: PhysicsProfile::default(),
            seed: 0,
            stop_on_collision: true,
            arena: ArenaConfig::default(),
            robot: RobotConfig::default(),
            team: None,
            brain: BrainConfig::default(),
            timing: TimingConfig::default(),
        }
    }
}

/// The `[arena]` table.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArenaConfig {
    /// A named arena ("arsim-default" or "epuck"). Default "arsim-default" when no polygons are
    /// given; with polygons, the preset's polygons come first.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<ArenaPreset>,
    /// Closed simple polygons, each of 3 to 10 000 distinct [x, y] vertices (m, |x|, |y| <= 1e6)
    /// enclosing an area; the last joins the first. See [`polygon`].
    pub polygons: Vec<Vec<[f64; 2]>>,
    /// Light sources, for light sensors.
    pub lights: Vec<Light>,
}

impl ArenaConfig {
    /// The arena this table describes.
    pub fn build(&self) -> Arena {
        let preset = match (self.preset, self.polygons.is_empty()) {
            (Some(p), _) => Some(p),
            (None, true) => Some(ArenaPreset::ArsimDefault),
            (None, false) => None,
        };
        let mut polygons = preset.map(ArenaPreset::polygons).unwrap_or_default();
        polygons.extend(
            self.polygons
                .iter()
                .map(|poly| poly.iter().map(|&[x, y]| Vec2::new(x, y)).collect()),
        );
        Arena::new(polygons, self.lights.clone())
    }
}

/// The `[timing]` table: hardware durations of the events of each step besides sensor reads
/// (which each sensor declares in its own `timing`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimingConfig {
    /// Time the brain takes per step on the robot (s). Default 0.
    pub brain: f64,
    /// Time to transfer the motor signals (s). Default 0.
    pub motor_transfer: f64,
    /// Run even if a step's events take longer than dt. Default false.
    pub accept_unrealistic: bool,
}

/// Reads a TOML file's text into `T` and checks the text as written ([`Written`]); a syntax
/// error, an unknown key, a wrong type or a problem of the text becomes one
/// [`ScenarioError::Invalid`] naming `file`, the line and the key.
pub fn parse_toml<T: serde::de::DeserializeOwned + Written>(
    src: &str,
    file: &Path,
) -> Result<T, ScenarioError> {
    let config: T = read_toml(src, file)?;
    config
        .check_written(src)
        .map_err(|p| locate_problem(src, file, p))?;
    Ok(config)
}

fn read_toml<T: serde::de::DeserializeOwned>(src: &str, file: &Path) -> Result<T, ScenarioError> {
    toml::from_str(src).map_err(|e| {
        let message = e.message().trim().to_string();
        let mut at = e.span().map(|s| s.start);
        let mut key = at
            .and_then(|o| locate::path_at(src, o))
            .or_else(|| e.span().and_then(|span| written_key(src, span)))
            .unwrap_or_default();
        // An unknown key inside a table read as a whole (the brain) is reported at the
        // table; point at the key itself when it can be found.
        if let Some(field) = unknown_field(&message) {
            let inner = if key.is_empty() || key.ends_with(field) {
                key.clone()
            } else {
                format!("{key}.{field}")
            };
            if let Some(offset) = locate::offset_of(src, &inner).filter(|_| inner.ends_with(field))
            {
                at = Some(offset);
                key = inner;
            }
        }
        invalid(src, file, at, key, message)
    })
}

/// The error for `key` at byte offset `at` (if known) of the text `src` of `file`.
fn invalid(
    src: &str,
    file: &Path,
    at: Option<usize>,
    key: String,
    message: String,
) -> ScenarioError {
    let (line, column) = at.map(|o| locate::line_column(src, o)).unzip();
    ScenarioError::Invalid {
        file: file.to_path_buf(),
        line,
        column,
        key: quote::text(&key),
        message: quote::message(&message),
    }
}

/// Turns a [`Problem`] found in the text `src` of `file` into an error that names the line of
/// its key (or of its fallback key, when the key itself is not written).
pub fn locate_problem(src: &str, file: &Path, p: Problem) -> ScenarioError {
    let (at, key) = match (locate::offset_of(src, &p.key), p.fallback) {
        (None, Some(fallback)) => (locate::offset_of(src, &fallback), fallback),
        (at, _) => (at, p.key),
    };
    invalid(src, file, at, key, p.message)
}

/// The text at `span` if it reads as a key (for errors such as a duplicate key, where the
/// file cannot be parsed far enough to know the key's path).
fn written_key(src: &str, span: std::ops::Range<usize>) -> Option<String> {
    let text = src.get(span)?.trim();
    let is_key = !text.is_empty()
        && text.len() < 100
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    is_key.then(|| text.to_string())
}

/// The name in serde's "unknown field `name`, expected ..." message.
fn unknown_field(message: &str) -> Option<&str> {
    let rest = message.strip_prefix("unknown field `")?;
    rest.split('`').next()
}

/// A checked scenario, ready to run.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The configuration with every default filled in.
    pub config: ScenarioConfig,
    /// What the world is built from (with robot 0's start pose, for a team).
    pub world: WorldConfig,
}

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        Self::from_toml(&read_text(path)?, path)
    }

    /// Parses and checks scenario text; `file` names it in errors.
    pub fn from_toml(src: &str, file: &Path) -> Result<Self, ScenarioError> {
        let config: ScenarioConfig = parse_toml(src, file)?;
        config.check().map_err(|p| locate_problem(src, file, p))
    }

    /// A new world at the start pose (robot 0's, for a team), with noise streams from the
    /// scenario's seed.
    pub fn world(&self) -> World {
        World::new(&self.world, &self.rng_key())
    }

    /// A new brain, reset for the scenario's seed (robot 0's, for a team).
    pub fn brain(&self) -> Box<dyn Brain + Send> {
        self.robot_brain(0)
    }

    /// Whether the file declares a `[team]` (of any size, one included).
    pub fn is_team(&self) -> bool {
        self.config.team.is_some()
    }

    /// How many robots the scenario has: 1 without a `[team]`.
    pub fn team_size(&self) -> usize {
        self.config.team.as_ref().map_or(1, |t| t.poses.len())
    }

    /// Every robot's start pose, robot 0 first: the team's, or `[robot]`'s alone.
    pub fn starts(&self) -> Vec<Pose> {
        match &self.config.team {
            Some(team) => team.starts(),
            None => {
                let r = &self.config.robot;
                vec![Pose {
                    x: r.x,
                    y: r.y,
                    heading: r.heading,
                }]
            }
        }
    }

    /// A new team of every robot at its start pose, robot i's noise streams from
    /// `rng_key().for_robot(i)`.
    pub fn swarm(&self) -> Swarm {
        Swarm::new(&self.world, &self.starts(), &self.rng_key())
    }

    /// One new brain per robot, robot i's reset with `rng_key().for_robot(i)`, so that each
    /// stochastic brain draws its own stream (robot 0's is the lone robot's).
    pub fn brains(&self) -> Vec<Box<dyn Brain + Send>> {
        (0..self.team_size()).map(|i| self.robot_brain(i)).collect()
    }

    fn robot_brain(&self, robot: usize) -> Box<dyn Brain + Send> {
        let mut brain = self
            .config
            .brain
            .build(self.config.robot.input_names().len());
        brain.reset(&self.rng_key().for_robot(robot as u64));
        brain
    }

    /// The random-stream key of this scenario's single run.
    pub fn rng_key(&self) -> RngKey {
        RngKey::from_seed(self.config.seed)
    }
}
