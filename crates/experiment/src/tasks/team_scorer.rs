//! Scoring a team's trial.
//!
//! A lone robot's task on a team scores the mean over the robots of each robot's own score:
//! each robot's per-step terms summed over the steps it ran and divided by the trial's full
//! length, its collision costing it what `task.collision` says (with `zero-trial` a robot that
//! collided scores 0, the others keep theirs); success is likewise the mean of each robot's.
//! A team task ([`Aggregation`], [`Dispersion`]) scores the team as a whole, every step;
//! with `zero-trial` a trial in which any robot collided scores 0, so robots that touch as they
//! gather need `collision = "forfeit-rest"` (and `stop_on_collision = false`, under which a
//! collision costs a robot only its move).

use super::{TrialOutcome, outcome};
use crate::task::{CollisionCost, TeamTrialScorer, TrialScorer};
use ares_sim::World;

/// Scores one trial of a team.
pub enum TeamScorer {
    /// A lone robot's task, one scorer per robot.
    EachRobot(Vec<Box<dyn TrialScorer>>),
    /// A team task's scorer of the team as a whole.
    Whole(Box<dyn TeamTrialScorer>),
}

impl TeamScorer {
    /// Takes note of the team after a step; `ran` tells which robots took it (a halted robot
    /// does not, and is scored, as a lone robot is, only up to its collision).
    pub fn observe(&mut self, robots: &[World], ran: impl Fn(usize) -> bool) {
        match self {
            TeamScorer::EachRobot(scorers) => {
                for (i, (s, w)) in scorers.iter_mut().zip(robots).enumerate() {
                    if ran(i) {
                        s.observe(w);
                    }
                }
            }
            TeamScorer::Whole(s) => s.observe(robots),
        }
    }

    /// The trial's outcome: `full_steps` the trial's length, `steps` the steps the team ran,
    /// `collided[i]` whether robot i collided.
    pub fn finish(
        &mut self,
        robots: &[World],
        full_steps: u64,
        steps: u64,
        collided: &[bool],
        cost: CollisionCost,
    ) -> TrialOutcome {
        let any = collided.iter().any(|&c| c);
        let scorers = match self {
            TeamScorer::Whole(s) => return outcome(s.finish(robots), full_steps, steps, any, cost),
            TeamScorer::EachRobot(scorers) => scorers,
        };
        let mut fitness = 0.0;
        let mut success = 0.0;
        for ((s, w), &c) in scorers.iter().zip(robots).zip(collided) {
            let o = outcome(
                s.finish(full_steps, w.steps(), c),
                full_steps,
                w.steps(),
                c,
                cost,
            );
            fitness += o.fitness;
            success += o.success;
        }
        let k = scorers.len().max(1) as f64;
        let fitness = fitness / k;
        TrialOutcome {
            fitness: if fitness.is_finite() {
                fitness
            } else {
                f64::NAN
            },
            success: success / k,
            collided: any,
            steps,
        }
    }
}
