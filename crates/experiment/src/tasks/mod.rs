//! Scoring a trial, task by task. A [`Scorer`] watches the world after every step and gives the
//! trial's fitness and the task's own success measure at the end.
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
//! robots of each robot's own score, a swarm task ([`Aggregation`], [`Dispersion`]) over the
//! team as a whole.

pub mod aggregation;
pub mod dispersion;
mod exploration;
pub mod exploration_grid;
mod homing;
mod neighbours;
mod obstacle_avoidance;
mod team_scorer;
mod wall_following;

pub use aggregation::Aggregation;
pub use dispersion::Dispersion;
pub use exploration::Exploration;
pub use homing::Homing;
pub use neighbours::Neighbours;
pub use obstacle_avoidance::ObstacleAvoidance;
pub use team_scorer::TeamScorer;
pub use wall_following::WallFollowing;

use crate::task::CollisionCost;
use ares_sim::World;
use serde::{Deserialize, Serialize};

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

/// The speed and turning terms of the current step, both in [0, 1].
pub fn speed_terms(world: &World, max_speed: f64) -> (f64, f64) {
    let st = world.state();
    let r = world.robot().body.radius;
    let (vl, vr) = (st.v - r * st.phidot, st.v + r * st.phidot);
    let speed = ((vl + vr) / (2.0 * max_speed)).clamp(0.0, 1.0);
    let turning = ((vl - vr).abs() / (2.0 * max_speed)).clamp(0.0, 1.0);
    (speed, turning)
}

/// Scores one trial of a task.
#[derive(Clone, Debug)]
pub enum Scorer {
    /// See [`ObstacleAvoidance`].
    ObstacleAvoidance(ObstacleAvoidance),
    /// See [`Homing`].
    Homing(Homing),
    /// See [`Exploration`].
    Exploration(Exploration),
    /// See [`WallFollowing`].
    WallFollowing(WallFollowing),
}

impl Scorer {
    /// Takes note of the world after a step.
    pub fn observe(&mut self, world: &World) {
        match self {
            Scorer::ObstacleAvoidance(s) => s.observe(world),
            Scorer::Homing(s) => s.observe(world),
            Scorer::Exploration(s) => s.observe(world),
            Scorer::WallFollowing(s) => s.observe(world),
        }
    }

    /// The trial's fitness and success, for a trial of `full_steps` steps of which `steps` ran,
    /// a collision costing what `cost` says.
    pub fn finish(
        &self,
        full_steps: u64,
        steps: u64,
        collided: bool,
        cost: CollisionCost,
    ) -> TrialOutcome {
        let n = full_steps.max(1) as f64;
        let (total, success) = match self {
            Scorer::ObstacleAvoidance(s) => (
                s.total,
                if collided || steps < full_steps {
                    0.0
                } else {
                    1.0
                },
            ),
            Scorer::Homing(s) => (s.total, s.success()),
            Scorer::Exploration(s) => (s.coverage() * n, s.coverage()),
            Scorer::WallFollowing(s) => (s.total, s.on_target as f64 / n),
        };
        let fitness = match cost {
            CollisionCost::ZeroTrial if collided => 0.0,
            _ => total / n,
        };
        TrialOutcome {
            fitness: if fitness.is_finite() {
                fitness
            } else {
                f64::NAN
            },
            success,
            collided,
            steps,
        }
    }
}
