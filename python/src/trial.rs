//! `ares.Trial`: one trial of an experiment, stepped from Python (the Gymnasium
//! environment's core): the trial's world and start pose, the task's per-step score as reward.

use crate::commands::read_commands;
use crate::world::pose_tuple;
use ares_experiment::task::TrialScorer;
use ares_experiment::tasks::outcome;
use ares_experiment::{Experiment, TrialOutcome};
use ares_rng::RngKey;
use ares_sim::World;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

/// One trial of an experiment with the caller as the brain: the world, start pose and noise
/// of trial `trial` of `trials_seed` (the trial `Experiment.evaluate` runs under those
/// numbers), scored by the task after every step.
#[pyclass(name = "Trial", module = "ares")]
pub struct PyTrial {
    experiment: Arc<Experiment>,
    world: World,
    /// The task's scorer (behind a lock only because a Python object must be shareable).
    scorer: Mutex<Box<dyn TrialScorer>>,
    readings: Vec<f64>,
    collided: bool,
    /// The score's total after the last step (the sum of the per-step terms).
    total: f64,
    /// The rewards given so far, summed.
    given: f64,
    outcome: Option<TrialOutcome>,
}

impl PyTrial {
    /// Trial `trial` of `trials_seed` of `experiment`, at its start, its readings sensed.
    pub fn start(experiment: Arc<Experiment>, trials_seed: u64, trial: u64) -> PyResult<Self> {
        if experiment.team_size() > 1 {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "a team experiment: a Trial steps one robot",
            ));
        }
        let key: RngKey = ares_validate::keys::validation_key(trials_seed, trial);
        let start = experiment.start_pose(&key);
        let mut world = experiment.world(&key);
        world.reset(start, &key);
        let scorer = Mutex::new(experiment.task().scorer(start));
        let readings = world.sense().to_vec();
        Ok(Self {
            experiment,
            world,
            scorer,
            readings,
            collided: false,
            total: 0.0,
            given: 0.0,
            outcome: None,
        })
    }

    fn full_steps(&self) -> u64 {
        self.experiment.config().simulation.steps
    }
}

#[pymethods]
impl PyTrial {
    /// Applies `motor_commands` (left, right; 1 is full voltage) for one step. Returns
    /// (readings, reward, done): the readings at the new pose; the step's share of the task's
    /// score (the per-step term over the trial's full length; at the last step, whatever
    /// makes the rewards sum to the trial's fitness, e.g. minus what was given when a collision
    /// zeroes the trial); whether the trial is over (a collision that stops it, or its
    /// `simulation.steps` run).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        motor_commands: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64, bool)> {
        let commands = read_commands(motor_commands)?;
        if self.outcome.is_some() {
            return Err(PyRuntimeError::new_err(
                "the trial is over: start another (Experiment.trial, or the env's reset)",
            ));
        }
        let step = self.world.act(commands);
        self.collided |= step.collided;
        let full = self.full_steps();
        let steps = self.world.steps();
        let score = {
            let mut scorer = self.scorer.lock().unwrap_or_else(|e| e.into_inner());
            scorer.observe(&self.world);
            scorer.finish(full, steps, self.collided)
        };
        let mut reward = (score.total - self.total) / full.max(1) as f64;
        self.total = score.total;
        if step.terminated || steps >= full {
            let cost = self.experiment.config().task.collision;
            let trial = outcome(score, full, steps, self.collided, cost);
            reward = trial.fitness - self.given;
            self.outcome = Some(trial);
        } else {
            self.readings.clear();
            self.readings.extend_from_slice(self.world.sense());
        }
        self.given += reward;
        let done = self.outcome.is_some();
        Ok((self.readings.clone().into_pyarray(py), reward, done))
    }

    /// The readings the next step's commands answer.
    #[getter]
    fn readings<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.readings.clone().into_pyarray(py)
    }

    /// The names of the readings, in order.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.world.input_names()
    }

    /// The robot's pose, (x, y, heading) in metres and radians.
    #[getter]
    fn pose(&self) -> (f64, f64, f64) {
        pose_tuple(self.world.state().pose)
    }

    /// Whether the robot has collided in this trial.
    #[getter]
    fn collided(&self) -> bool {
        self.collided
    }

    /// Steps run.
    #[getter]
    fn steps(&self) -> u64 {
        self.world.steps()
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.world.time()
    }

    /// The time step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.world.dt()
    }

    /// The trial's length in steps (`simulation.steps`).
    #[getter]
    fn max_steps(&self) -> u64 {
        self.full_steps()
    }

    /// Whether the trial is over.
    #[getter]
    fn done(&self) -> bool {
        self.outcome.is_some()
    }

    /// The trial's fitness once it is over (what `Experiment.evaluate` gives this trial for
    /// the same commands), else None.
    #[getter]
    fn fitness(&self) -> Option<f64> {
        self.outcome.map(|o| o.fitness)
    }

    /// The task's success measure once the trial is over, else None.
    #[getter]
    fn success(&self) -> Option<f64> {
        self.outcome.map(|o| o.success)
    }
}
