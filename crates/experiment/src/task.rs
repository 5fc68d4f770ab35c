//! The `[task]` table: which fitness function, how many trials, where trials start.

use serde::{Deserialize, Serialize};

/// The tasks ares knows. Each scores one trial; see [`crate::tasks`] for the formulas.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TaskKind {
    /// Floreano and Mondada (1994): move fast, straight, and far from obstacles.
    #[default]
    ObstacleAvoidance,
    /// Phototaxis: approach a light, sensed with the chapter's homing sensors (eq. 1.1).
    Homing,
    /// Visit as many distinct cells of a grid over the arena as possible.
    Exploration,
    /// Move along a wall, keeping one IR sensor's reading near a target, without collisions.
    WallFollowing,
    /// A team's task: gather in one cluster (needs `team.size` of 2 or more).
    Aggregation,
    /// A team's task: spread out until no robot has a neighbour nearer than a target gap
    /// (needs `team.size` of 2 or more).
    Dispersion,
}

impl TaskKind {
    /// The name used in experiment files.
    pub fn name(self) -> &'static str {
        match self {
            TaskKind::ObstacleAvoidance => "obstacle-avoidance",
            TaskKind::Homing => "homing",
            TaskKind::Exploration => "exploration",
            TaskKind::WallFollowing => "wall-following",
            TaskKind::Aggregation => "aggregation",
            TaskKind::Dispersion => "dispersion",
        }
    }

    /// Whether the task scores a team as a whole (so it needs two robots or more) rather than
    /// each robot on its own.
    pub fn is_swarm(self) -> bool {
        matches!(self, TaskKind::Aggregation | TaskKind::Dispersion)
    }
}

/// How the fitnesses of an evaluation's trials are combined.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Combine {
    /// Their mean.
    #[default]
    Mean,
    /// The worst of them (a robust brain must do well from every start).
    Min,
}

/// What a collision costs a trial.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CollisionCost {
    /// The whole trial scores 0: a brain that collides in a fifth of its trials loses a fifth
    /// of its fitness at least, so evolved brains rarely collide.
    #[default]
    ZeroTrial,
    /// The trial keeps what it scored before the collision and forfeits only the steps it did
    /// not run (ARSim's way: the run ends at a collision).
    ForfeitRest,
}

/// Where the start poses of trials are drawn from (uniformly, rejecting poses closer than the
/// clearance to an edge or inside a polygon).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StartRegion {
    /// Range of x (m). Default: the arena's bounding box.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x: Option<[f64; 2]>,
    /// Range of y (m). Default: the arena's bounding box.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y: Option<[f64; 2]>,
    /// Range of the heading (rad). Default [-pi, pi].
    pub heading: [f64; 2],
    /// Least free space between the body and any edge at the start (m). Default 0.05.
    pub clearance: f64,
}

impl Default for StartRegion {
    fn default() -> Self {
        Self {
            x: None,
            y: None,
            heading: [-std::f64::consts::PI, std::f64::consts::PI],
            clearance: 0.05,
        }
    }
}

/// The `[task]` table. Keys that belong to another task are refused (see
/// [`crate::own_keys`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TaskConfig {
    /// The task: "obstacle-avoidance" (default), "homing", "exploration", "wall-following",
    /// or a team's "aggregation" or "dispersion".
    pub kind: TaskKind,
    /// Trials per evaluation, each from its own start pose. Default 3.
    pub trials: u64,
    /// How trial fitnesses are combined: "mean" (default) or "min".
    pub combine: Combine,
    /// Where trials start.
    pub start: StartRegion,
    /// Wheel speed that counts as full speed in the speed terms (m/s). Default: the robot's
    /// top speed (both signals 1), found by simulation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
    /// Trials of the fixed selection set on which each generation's best is re-tested to pick
    /// the run's champion (0: the champion is the best evaluation ever, however lucky its
    /// trials were). Default 20.
    pub selection_trials: u64,
    /// How many of each generation's best (by their evaluation) are re-tested on the
    /// selection set. Default 1; from 1 to 100.
    pub selection_candidates: usize,
    /// Fresh trials on which the run's final champion is re-measured when a session ends, for
    /// an honest record of its fitness (trials never used to choose it). Default 100; 0 to
    /// 10 000 (0: no re-measurement).
    pub measure_trials: u64,
    /// What a collision costs a trial: "zero-trial" (default) or "forfeit-rest".
    pub collision: CollisionCost,
    /// Homing: index of the light to approach (0-based). Default 0.
    pub light: usize,
    /// Homing: a trial succeeds if the robot comes this close to the light (m). Default 0.2.
    pub success_radius: f64,
    /// Exploration: side of the grid cells (m). Default 0.2.
    pub cell_size: f64,
    /// Wall following: the IR sensor (1-based, in declared order) that watches the wall.
    /// Default 2 (ARSim's right-hand sensor).
    pub sensor: usize,
    /// Wall following: the reading to keep on that sensor. Default 0.3.
    pub target: f64,
    /// Aggregation: two robots whose bodies are at most this far apart (rim to rim, m) are in
    /// one cluster. Default: one body diameter. Written only for aggregation, so other
    /// experiments keep their fingerprints.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cluster_gap: Option<f64>,
    /// Dispersion: the free space (rim to rim, m) each robot should keep to its nearest
    /// neighbour. Default: the robots' sensing range (the longest IR range, or two body
    /// diameters without IR sensors). Written only for dispersion.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_gap: Option<f64>,
}

impl Default for TaskConfig {
    fn default() -> Self {
        Self {
            kind: TaskKind::ObstacleAvoidance,
            trials: 3,
            combine: Combine::Mean,
            start: StartRegion::default(),
            max_speed: None,
            selection_trials: 20,
            selection_candidates: 1,
            measure_trials: 100,
            collision: CollisionCost::ZeroTrial,
            light: 0,
            success_radius: 0.2,
            cell_size: 0.2,
            sensor: 2,
            target: 0.3,
            cluster_gap: None,
            target_gap: None,
        }
    }
}
