//! A team's trial: every robot of a [`Swarm`] runs its own copy of the evaluated network (its
//! own state, reset with its own key), the team steps until the trial's steps run out or every
//! robot has halted, and a [`TeamScorer`] scores it (see [`crate::tasks`]).

use crate::experiment::Experiment;
use crate::task::TeamStart;
use crate::tasks::{TeamScorer, TrialOutcome};
use ares_rng::RngKey;
use ares_sim::{Brain, MotionRecord, Pose, Swarm, Vec2};

impl Experiment {
    /// The team of the trial with this key, at its start poses, built from the trial's world
    /// (with its perturbations, shared by all robots: a team's hardware is one design). Its
    /// robots are the columns of [`Experiment::run_team_trial_in`]'s records.
    pub fn swarm(&self, key: &RngKey) -> Swarm {
        Swarm::new(
            &self.trial_world_config(key),
            &self.team_start_poses(key),
            key,
        )
    }

    /// Runs the team trial with the start poses and noise draws of `key` in `swarm` (made by
    /// [`Experiment::swarm`] with the same key, and left at the trial's end, e.g. for drawing):
    /// `brains[i]` drives robot i and is reset with `key.for_robot(i)`. If `records` is given,
    /// `records[i]` gets robot i's rows (its start, then one row per step the team took; a
    /// halted robot's rows repeat where it stopped) for each of the first `records.len()`
    /// robots (all of them, or e.g. robot 0 alone). Robot-steps count as robots x steps.
    ///
    /// # Panics
    /// If `brains` does not hold one brain per robot of `swarm`, or `records` more records.
    pub fn run_team_trial_in<B: Brain>(
        &self,
        swarm: &mut Swarm,
        brains: &mut [B],
        key: &RngKey,
        mut records: Option<&mut [MotionRecord]>,
    ) -> TrialOutcome {
        let n = swarm.len();
        assert_eq!(brains.len(), n, "one brain per robot");
        if let Some(r) = records.as_deref() {
            assert!(r.len() <= n, "at most one record per robot");
        }
        let starts = self.team_start_poses(key);
        swarm.reset(&starts, key);
        for (i, brain) in brains.iter_mut().enumerate() {
            brain.reset(&key.for_robot(i as u64));
        }
        let mut scorer = self.team_scorer(swarm, &starts);
        let push = |records: &mut Option<&mut [MotionRecord]>, swarm: &Swarm, brains: &[B]| {
            if let Some(rs) = records.as_deref_mut() {
                for ((r, w), b) in rs.iter_mut().zip(swarm.robots()).zip(brains) {
                    r.push_with_brain(w, b.activations());
                }
            }
        };
        push(&mut records, swarm, brains);
        let full = self.config.simulation.steps;
        let mut collided = vec![false; n];
        for _ in 0..full {
            let outcome = swarm.step(brains);
            let steps = swarm.steps();
            for (c, w) in collided.iter_mut().zip(swarm.robots()) {
                *c |= w.collided();
            }
            scorer.observe(swarm.robots(), |i| swarm.robots()[i].steps() == steps);
            push(&mut records, swarm, brains);
            if outcome.terminated {
                break;
            }
        }
        self.count_robot_steps(swarm.steps() * n as u64);
        scorer.finish(
            swarm.robots(),
            full,
            swarm.steps(),
            &collided,
            self.config.task.collision,
        )
    }

    /// The scorer of a team standing at its start poses `starts`: the task's scorer of the
    /// team as a whole, or one lone scorer per robot.
    fn team_scorer(&self, swarm: &Swarm, starts: &[Pose]) -> TeamScorer {
        let team = TeamStart {
            robots: swarm.robots(),
            bounds: self.team_box(starts),
        };
        match self.task.team_scorer(team) {
            Some(whole) => TeamScorer::Whole(whole),
            None => TeamScorer::EachRobot(starts.iter().map(|&s| self.task.scorer(s)).collect()),
        }
    }

    /// The box the team moves in, for the scorers' neighbour grids: the arena's bounds, or
    /// those of the start poses in an unbounded arena.
    fn team_box(&self, starts: &[Pose]) -> (Vec2, Vec2) {
        self.world.arena.bounds().unwrap_or_else(|| {
            starts.iter().fold(
                (Vec2::new(f64::MAX, f64::MAX), Vec2::new(f64::MIN, f64::MIN)),
                |(lo, hi), p| {
                    (
                        Vec2::new(lo.x.min(p.x), lo.y.min(p.y)),
                        Vec2::new(hi.x.max(p.x), hi.y.max(p.y)),
                    )
                },
            )
        })
    }
}
