//! The tasks that ship with ares, one file each, registered in [`builtin`]. Each task's scorer
//! ([`crate::task::TrialScorer`]) watches the world after every step and gives the trial's
//! score and the task's own success measure at the end; [`outcome`] turns them into fitness.
//!
//! With `v_L = V - R phi-dot`, `v_R = V + R phi-dot` the wheel speeds (the chapter's kinematics)
//! and `v_max` the task's `max_speed`:
//! - speed `S = clamp((v_L + v_R) / (2 v_max), 0, 1)` (backwards counts as 0),
//! - turning `D = clamp(|v_L - v_R| / (2 v_max), 0, 1)`.
//!
//! Each per-step term is summed and divided by the trial's full length in steps, so a trial cut
//! short by a collision scores nothing for the steps it did not run; under the task's default
//! collision cost ([`CollisionCost::ZeroTrial`]) a trial with a collision scores 0 in all.
//!
//! A team's trial is scored by a [`TeamScorer`]: a lone robot's task as the mean over the
//! robots of each robot's own score, a team task ([`Aggregation`], [`Dispersion`]) over the
//! team as a whole.

pub mod aggregation;
pub mod dispersion;
mod exploration;
pub mod exploration_grid;
mod homing;
mod neighbours;
mod obstacle_avoidance;
pub mod reach_goal;
mod team_scorer;
mod wall_following;

pub use aggregation::{Aggregation, AggregationConfig};
pub use dispersion::{Dispersion, DispersionConfig};
pub use exploration::{Exploration, ExplorationConfig};
pub use homing::{Homing, HomingConfig};
pub use neighbours::Neighbours;
pub use obstacle_avoidance::{ObstacleAvoidance, ObstacleAvoidanceConfig};
pub use team_scorer::TeamScorer;
pub use wall_following::{WallFollowing, WallFollowingConfig};

use crate::task::{CollisionCost, Score, TaskEntry};
use ares_sim::World;
use serde::{Deserialize, Serialize};

/// The tasks that ship with ares, one line each; the first is the default.
pub fn builtin() -> Vec<TaskEntry> {
    vec![
        TaskEntry::of::<ObstacleAvoidanceConfig>(),
        TaskEntry::of::<HomingConfig>(),
        TaskEntry::of::<ExplorationConfig>(),
        TaskEntry::of::<WallFollowingConfig>(),
        TaskEntry::of::<AggregationConfig>(),
        TaskEntry::of::<DispersionConfig>(),
        TaskEntry::of::<reach_goal::ReachGoalConfig>(),
    ]
}

/// The result of one trial.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialOutcome {
    /// The trial's fitness, in [0, 1].
    pub fitness: f64,
    /// The task's own success measure, in [0, 1] (see each task).
    pub success: f64,
    /// Whether the robot collided.
    pub collided: bool,
    /// Steps run.
    pub steps: u64,
}

/// The outcome of a trial of `full_steps` steps of which `steps` ran that scored `score`,
/// a collision costing what `cost` says; a non-finite fitness becomes NaN.
pub fn outcome(
    score: Score,
    full_steps: u64,
    steps: u64,
    collided: bool,
    cost: CollisionCost,
) -> TrialOutcome {
    let n = full_steps.max(1) as f64;
    let fitness = match cost {
        CollisionCost::ZeroTrial if collided => 0.0,
        _ => score.total / n,
    };
    TrialOutcome {
        fitness: if fitness.is_finite() {
            fitness
        } else {
            f64::NAN
        },
        success: score.success,
        collided,
        steps,
    }
}

/// The speed and turning terms of the current step, both in [0, 1].
pub fn speed_terms(world: &World, max_speed: f64) -> (f64, f64) {
    let st = world.state();
    let r = world.robot().body.radius;
    let (vl, vr) = (st.v - r * st.phidot, st.v + r * st.phidot);
    let speed = ((vl + vr) / (2.0 * max_speed)).clamp(0.0, 1.0);
    let turning = ((vl - vr).abs() / (2.0 * max_speed)).clamp(0.0, 1.0);
    (speed, turning)
}
