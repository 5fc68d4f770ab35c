//! The task seam: what a task is to the rest of ares.
//!
//! A task is one file under [`crate::tasks`]: a config type for its own `[task]` keys
//! ([`TaskKindConfig`]), whose `check` turns it into a checked [`Task`], which makes a scorer
//! per trial. It is registered with one line in [`crate::tasks::builtin`], or, for a task that
//! lives outside ares, with [`TaskRegistry::with`].
//!
//! The `[task]` table holds `kind`, the keys every task shares ([`TaskConfig`]: trials, how
//! they combine, where they start, ...) and the kind's own keys; a key of another kind is
//! refused with its location and the kind's allowed keys.

mod config;
mod registry;
mod settings;

pub use config::TaskConfig;
pub use registry::{TaskEntry, TaskKindConfig, TaskRegistry, own_keys};
pub use settings::{CollisionCost, Combine, StartRegion};

use ares_sim::{Pose, Vec2, World, WorldConfig};

/// What a task's check may look at: the world every trial is built from, and what the
/// experiment has resolved before the task.
#[derive(Clone, Copy, Debug)]
pub struct TaskContext<'a> {
    /// The checked world (arena, robot with its sensors, time step).
    pub world: &'a WorldConfig,
    /// Robots per trial (1 for a lone robot).
    pub team_size: usize,
    /// The wheel speed that counts as full speed (m/s): `task.max_speed` or the robot's top
    /// speed.
    pub max_speed: f64,
    /// Steps per trial.
    pub steps: u64,
}

/// A trial's raw score, before the collision cost is applied: the sum of the per-step terms
/// (the fitness is it divided by the trial's full length) and the task's success measure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    /// Sum of the per-step terms (or the fitness times the trial's full length).
    pub total: f64,
    /// The task's own success measure, in [0, 1].
    pub success: f64,
}

/// Scores one robot's trial: it watches the world after every step.
pub trait TrialScorer: Send {
    /// Takes note of the world after a step.
    fn observe(&mut self, world: &World);
    /// The trial's score, for a trial of `full_steps` steps of which `steps` ran.
    fn finish(&self, full_steps: u64, steps: u64, collided: bool) -> Score;
}

/// Scores a team's trial as a whole (a team task's scorer).
pub trait TeamTrialScorer: Send {
    /// Takes note of the team after a step.
    fn observe(&mut self, robots: &[World]);
    /// The trial's score, the team standing as `robots` do at its end.
    fn finish(&mut self, robots: &[World]) -> Score;
}

/// Where a team starts, for a team task's scorer.
#[derive(Clone, Copy, Debug)]
pub struct TeamStart<'a> {
    /// The robots, reset to their start poses.
    pub robots: &'a [World],
    /// The box the team moves in: the arena's bounds, or the start poses' (low, high).
    pub bounds: (Vec2, Vec2),
}

/// A checked task: it makes the scorer of each trial.
pub trait Task: std::fmt::Debug + Send + Sync {
    /// The kind's name, as written in `[task] kind`.
    fn kind(&self) -> &'static str;

    /// The kind's own keys with every default filled in, as they are written into a champion
    /// file's experiment.
    fn keys(&self) -> toml::Table;

    /// The scorer of a lone robot's trial starting at `start` (on a team running a lone
    /// task, each robot has its own).
    fn scorer(&self, start: Pose) -> Box<dyn TrialScorer>;

    /// For a task that scores a team as a whole (and so needs two robots or more): the
    /// scorer of a team's trial. None (the default) for a lone robot's task, which a team
    /// scores as the mean of each robot's score.
    fn team_scorer(&self, _team: TeamStart<'_>) -> Option<Box<dyn TeamTrialScorer>> {
        None
    }

    /// Whether the task scores a team as a whole (see [`Task::team_scorer`]).
    fn is_team(&self) -> bool {
        false
    }
}
