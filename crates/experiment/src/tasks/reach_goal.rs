//! Reaching a goal point, as in Lehman and Stanley's (2011) deceptive maze.
//!
//! The fitness rewards ending near the goal: `max(0, 1 - d / d_ref)`, with `d` the distance
//! from the robot's centre to the goal at the trial's end and `d_ref` the task's
//! `reference_distance` (default: the diagonal of the arena's bounding box, about the paper's
//! 300 units in its maze). A robot that comes within `success_radius` of the goal has reached
//! it: from then on its fitness is 1 and its success 1, as the paper's trial ends when the
//! exit is found. Otherwise success is 0.

use crate::task::{Score, Task, TaskContext, TaskKindConfig, TrialScorer, own_keys};
use ares_sim::scenario::Problem;
use ares_sim::scenario::quote::number;
use ares_sim::{Pose, Vec2, World};
use serde::{Deserialize, Serialize};

/// `kind = "reach-goal"`: the goal, how near counts as reaching it, the distance that scores 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReachGoalConfig {
    /// The goal [x, y] (m). Default: the goal of the robot's goal radar.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<[f64; 2]>,
    /// Coming this near the goal reaches it (m). Default 0.125 (the paper's 5 units in
    /// ares's maze); > 0.
    pub success_radius: f64,
    /// The end distance that scores 0 (m). Default: the arena's bounding-box diagonal; > 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_distance: Option<f64>,
}

impl Default for ReachGoalConfig {
    fn default() -> Self {
        Self {
            goal: None,
            success_radius: 0.125,
            reference_distance: None,
        }
    }
}

impl TaskKindConfig for ReachGoalConfig {
    const KIND: &'static str = "reach-goal";
    const KEYS: &'static [&'static str] = &["goal", "success_radius", "reference_distance"];

    fn check(mut self, context: &TaskContext<'_>) -> Result<Box<dyn Task>, Problem> {
        let radar = context.world.robot.goal_radar.as_ref().map(|r| r.goal);
        let Some(goal) = self.goal.or(radar) else {
            return Err(Problem::new(
                "task.goal",
                "the reach-goal task needs a goal: give goal = [x, y] (m), or fit the robot \
                 with a goal radar ([robot.goal_radar] goal = [x, y])",
            ));
        };
        for (i, v) in goal.iter().enumerate() {
            if !(v.is_finite() && v.abs() <= 1e6) {
                return Err(Problem::new(
                    format!("task.goal[{i}]"),
                    format!(
                        "{} is out of range: allowed are finite numbers from -1e6 to 1e6 (m)",
                        number(*v)
                    ),
                ));
            }
        }
        let diagonal = context
            .world
            .arena
            .bounds()
            .map_or(1.0, |(lo, hi)| (hi - lo).norm_sq().sqrt());
        for (key, v) in [
            ("success_radius", Some(self.success_radius)),
            ("reference_distance", self.reference_distance),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0 && v <= 1e6)
            {
                return Err(Problem::new(
                    format!("task.{key}"),
                    format!(
                        "{} is out of range: allowed are finite numbers above 0 and at most 1e6 (m)",
                        number(v)
                    ),
                ));
            }
        }
        self.goal = Some(goal);
        self.reference_distance.get_or_insert(diagonal);
        Ok(Box::new(ReachGoalTask(self)))
    }
}

/// The checked reach-goal task.
#[derive(Clone, Copy, Debug)]
pub struct ReachGoalTask(ReachGoalConfig);

impl Task for ReachGoalTask {
    fn kind(&self) -> &'static str {
        ReachGoalConfig::KIND
    }

    fn keys(&self) -> toml::Table {
        own_keys(&self.0)
    }

    fn scorer(&self, _start: Pose) -> Box<dyn TrialScorer> {
        let c = self.0;
        let [x, y] = c.goal.unwrap_or_default();
        Box::new(ReachGoal {
            goal: Vec2::new(x, y),
            radius: c.success_radius,
            reference: c.reference_distance.unwrap_or(1.0),
            distance: f64::INFINITY,
            reached: false,
        })
    }
}

/// Watches the distance to the goal.
#[derive(Clone, Copy, Debug)]
pub struct ReachGoal {
    goal: Vec2,
    radius: f64,
    reference: f64,
    /// The distance to the goal after the last step (m).
    pub distance: f64,
    /// Whether the robot has come within the success radius.
    pub reached: bool,
}

impl TrialScorer for ReachGoal {
    fn observe(&mut self, world: &World) {
        let p = world.state().pose;
        self.distance = (Vec2::new(p.x, p.y) - self.goal).norm_sq().sqrt();
        self.reached |= self.distance < self.radius;
    }

    fn finish(&self, full_steps: u64, _steps: u64, _collided: bool) -> Score {
        let near = if self.reached {
            1.0
        } else {
            (1.0 - self.distance / self.reference).max(0.0)
        };
        Score {
            total: near * full_steps.max(1) as f64,
            success: if self.reached { 1.0 } else { 0.0 },
        }
    }
}
