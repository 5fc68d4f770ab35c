//! `ares.World`: one robot in a scenario file's arena, stepped from Python with motor
//! commands.

use crate::commands::read_commands;
use crate::error::scenario_error;
use ares_rng::RngKey;
use ares_sim::{Pose, Scenario, World};
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// A scenario's world (arena, robot, sensors, noise), its brain replaced by the caller: each
/// `step` applies the motor commands given, moves the robot and returns the sensor readings
/// at the new pose (those the next commands answer).
#[pyclass(name = "World", module = "ares")]
pub struct PyWorld {
    scenario: Scenario,
    world: World,
    /// The readings of the last sense, given with the commands to the next `act`.
    readings: Vec<f64>,
    terminated: bool,
}

#[pymethods]
impl PyWorld {
    /// The world of the scenario file `scenario` (as `ares simulate` reads it; a bad file
    /// raises `ares.ExperimentError`), reset to the scenario's start pose and seed.
    #[new]
    fn new(py: Python<'_>, scenario: PathBuf) -> PyResult<Self> {
        let path = scenario;
        let scenario = Scenario::load(&path).map_err(|e| scenario_error(py, &e))?;
        if scenario.is_team() {
            return Err(PyValueError::new_err(format!(
                "{}: a [team] scenario; ares.World steps one robot",
                path.display()
            )));
        }
        let world = scenario.world();
        let mut this = Self {
            scenario,
            world,
            readings: Vec::new(),
            terminated: false,
        };
        this.reset_to(None);
        Ok(this)
    }

    /// Puts the robot back at the scenario's start pose with its noise streams restarted from
    /// `seed` (default: the scenario's); returns the first sensor readings.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> Bound<'py, PyArray1<f64>> {
        self.reset_to(seed);
        self.readings.clone().into_pyarray(py)
    }

    /// Applies `motor_commands` (left, right; 1 is full voltage) for one time step and
    /// returns the sensor readings at the new pose. After a collision in a scenario that stops
    /// on collision (`terminated`), a step raises RuntimeError: reset first.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        motor_commands: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let commands = read_commands(motor_commands)?;
        if self.terminated {
            return Err(pyo3::exceptions::PyRuntimeError::new_err(
                "the run ended at a collision (terminated): call reset() first",
            ));
        }
        self.terminated = self.world.act(commands).terminated;
        self.readings.clear();
        self.readings.extend_from_slice(self.world.sense());
        Ok(self.readings.clone().into_pyarray(py))
    }

    /// The sensor readings the next step's commands answer.
    #[getter]
    fn readings<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.readings.clone().into_pyarray(py)
    }

    /// The names of the readings, in order (e.g. `ir0`, `odometer_x`).
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.world.input_names()
    }

    /// The robot's pose: (x, y, heading) in metres and radians.
    #[getter]
    fn pose(&self) -> (f64, f64, f64) {
        pose_tuple(self.world.state().pose)
    }

    /// The odometer's estimate of the pose, (x, y, heading).
    #[getter]
    fn odometer(&self) -> (f64, f64, f64) {
        pose_tuple(self.world.odometer_reading())
    }

    /// Whether the body touches an edge now.
    #[getter]
    fn collided(&self) -> bool {
        self.world.collided()
    }

    /// Whether the run has ended (a collision in a scenario that stops on collision).
    #[getter]
    fn terminated(&self) -> bool {
        self.terminated
    }

    /// Simulated time since the reset (s).
    #[getter]
    fn time(&self) -> f64 {
        self.world.time()
    }

    /// Steps since the reset.
    #[getter]
    fn steps(&self) -> u64 {
        self.world.steps()
    }

    /// The time step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.world.dt()
    }

    /// The scenario's `steps`: how long `ares simulate` runs it.
    #[getter]
    fn max_steps(&self) -> u64 {
        self.scenario.config.steps
    }
}

impl PyWorld {
    /// Resets to the start pose, streams from `seed` (None: the scenario's), and senses.
    fn reset_to(&mut self, seed: Option<u64>) {
        let key = seed.map_or_else(|| self.scenario.rng_key(), RngKey::from_seed);
        let start = self.scenario.starts()[0];
        self.world.reset(start, &key);
        self.terminated = false;
        self.readings.clear();
        self.readings.extend_from_slice(self.world.sense());
    }
}

/// A pose as (x, y, heading).
pub fn pose_tuple(p: Pose) -> (f64, f64, f64) {
    (p.x, p.y, p.heading)
}
