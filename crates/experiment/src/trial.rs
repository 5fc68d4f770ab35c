//! Running one trial of a lone robot: its world (with the trial's perturbations of the robot's
//! constants), its start pose, its brain, its scorer.

use crate::experiment::Experiment;
use crate::tasks::{TrialOutcome, outcome};
use ares_rng::RngKey;
use ares_sim::{Brain, MotionRecord, World, WorldConfig};
use std::borrow::Cow;

impl Experiment {
    /// Runs one trial of `brain` with the start pose and noise draws of `key`, recording it if
    /// asked. The world stops after a collision if the experiment says so.
    ///
    /// For a team (`team.size` > 1), every robot runs its own copy of `brain` (see
    /// [`Experiment::run_team_trial_in`]) and `record`, if given, gets robot 0's rows.
    pub fn run_trial<B: Brain + Clone>(
        &self,
        brain: &mut B,
        key: &RngKey,
        record: Option<&mut MotionRecord>,
    ) -> TrialOutcome {
        if self.team_size() > 1 {
            let mut brains = vec![brain.clone(); self.team_size()];
            let records = record.map(std::slice::from_mut);
            let outcome = self.run_team_trial_in(&mut self.swarm(key), &mut brains, key, records);
            *brain = brains.swap_remove(0);
            return outcome;
        }
        self.run_trial_in(&mut self.world(key), brain, key, record)
    }

    /// [`Experiment::run_trial`] of a lone robot in a given world (made by
    /// [`Experiment::world`]), which is left at the trial's end, e.g. for drawing. A team's
    /// trials run in a [`ares_sim::Swarm`] instead: see [`Experiment::run_team_trial_in`].
    pub fn run_trial_in(
        &self,
        world: &mut World,
        brain: &mut dyn Brain,
        key: &RngKey,
        record: Option<&mut MotionRecord>,
    ) -> TrialOutcome {
        self.run_described_trial_in(world, brain, key, record).0
    }

    /// [`Experiment::run_trial`] of a lone robot, with the trial's behaviour descriptor (empty
    /// when the experiment has none; see [`Experiment::describer`]).
    pub fn run_described_trial<B: Brain + Clone>(
        &self,
        brain: &mut B,
        key: &RngKey,
    ) -> (TrialOutcome, Vec<f64>) {
        if self.team_size() > 1 {
            return (self.run_trial(brain, key, None), Vec::new());
        }
        self.run_described_trial_in(&mut self.world(key), brain, key, None)
    }

    /// [`Experiment::run_trial_in`], with the trial's behaviour descriptor.
    pub fn run_described_trial_in(
        &self,
        world: &mut World,
        brain: &mut dyn Brain,
        key: &RngKey,
        mut record: Option<&mut MotionRecord>,
    ) -> (TrialOutcome, Vec<f64>) {
        let start = self.start_pose(key);
        world.reset(start, key);
        brain.reset(key);
        let mut scorer = self.task.scorer(start);
        let mut describer = self.describer.as_ref().map(|d| d.recorder());
        if let Some(r) = record.as_deref_mut() {
            r.push_with_brain(world, brain.activations());
        }
        let full = self.config.simulation.steps;
        let mut collided = false;
        for _ in 0..full {
            let step = world.step(brain);
            collided |= step.collided;
            scorer.observe(world);
            if let Some(d) = describer.as_mut() {
                d.observe(world);
            }
            if let Some(r) = record.as_deref_mut() {
                r.push_with_brain(world, brain.activations());
            }
            if step.terminated {
                break;
            }
        }
        let steps = world.steps();
        self.count_robot_steps(steps);
        let score = scorer.finish(full, steps, collided);
        let descriptor = describer.map_or_else(Vec::new, |d| d.finish(world));
        let trial = outcome(score, full, steps, collided, self.config.task.collision);
        (trial, descriptor)
    }

    /// The world of the trial with this key (its columns match [`Experiment::run_trial`]'s
    /// rows): the experiment's, with the trial's perturbations of the robot's constants
    /// (`noise.ir_gain`, `noise.motor_gain`) drawn from the key's own stream.
    pub fn world(&self, key: &RngKey) -> World {
        World::new(&self.trial_world_config(key), key)
    }

    /// What the world of the trial with this key is built from: the experiment's, with the
    /// trial's perturbations (one draw for the whole team, whose robots share their hardware).
    pub fn trial_world_config(&self, key: &RngKey) -> Cow<'_, WorldConfig> {
        self.config.noise.model_error().apply(&self.world, key)
    }
}
