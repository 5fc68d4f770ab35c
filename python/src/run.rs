//! `ares.Run`: a run folder's champion, replayed from Python.

use crate::error::ExperimentError;
use crate::experiment::PyExperiment;
use ares_validate::replay::{TrialSet, replay_in};
use ares_validate::{LoadedChampion, load_champion};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;

/// A run folder (or a champion file): its champion, with the experiment embedded in it.
#[pyclass(name = "Run", module = "ares", subclass, frozen)]
pub struct PyRun {
    loaded: Arc<LoadedChampion>,
    path: PathBuf,
}

/// A validate error as `ares.ExperimentError`.
fn error(e: ares_validate::ValidateError) -> PyErr {
    ExperimentError::new_err(e.to_string())
}

#[pymethods]
impl PyRun {
    /// Reads the run folder `path` (its `champion.json`) or a champion file, as `ares replay`
    /// and `ares validate` read it; a bad file raises `ares.ExperimentError`.
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        let loaded = load_champion(&path).map_err(error)?;
        Ok(Self {
            loaded: Arc::new(loaded),
            path,
        })
    }

    /// The folder (or file) read.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The champion's genome.
    #[getter]
    fn genome<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.loaded.champion.genome.clone().into_pyarray(py)
    }

    /// The champion's fitness in its evaluation.
    #[getter]
    fn fitness(&self) -> f64 {
        self.loaded.champion.fitness
    }

    /// Its fitness on `task.measure_trials` fresh trials, if the run measured it.
    #[getter]
    fn measured_fitness(&self) -> Option<f64> {
        self.loaded.champion.measured_fitness
    }

    /// The run's seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.loaded.champion.seed
    }

    /// The generation the champion was found in.
    #[getter]
    fn generation(&self) -> u64 {
        self.loaded.champion.generation
    }

    /// The experiment the run evolved (embedded in the champion file), to evaluate with.
    #[getter]
    fn experiment(&self) -> PyResult<PyExperiment> {
        let config = self.loaded.experiment.config().clone();
        let experiment = ares_experiment::Experiment::from_config(config)
            .map_err(|p| ExperimentError::new_err(format!("{}: {p}", self.path.display())))?;
        Ok(PyExperiment::new(experiment, self.loaded.path.clone()))
    }

    /// Replays trial `trial` of the champion, as `ares replay` does: of its own evaluation,
    /// or with `trials_seed=K` trial `trial` of `ares validate --trials-seed K`. Returns a
    /// dict: `trace`, each column of the trace (step, time, pose, readings, neurons, signals,
    /// ...) as a numpy array, and the trial's `fitness`, `success`, `collided` and `steps`.
    #[pyo3(signature = (trial=0, trials_seed=None))]
    fn replay<'py>(
        &self,
        py: Python<'py>,
        trial: u64,
        trials_seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let set = trials_seed.map_or(TrialSet::Evaluation, TrialSet::Validation);
        let loaded = &*self.loaded;
        let replay = py.detach(|| replay_in(loaded, trial, set)).map_err(error)?;
        let trace = PyDict::new(py);
        for name in replay.record.columns() {
            let column = replay.record.column(name).unwrap_or_default();
            trace.set_item(name, column.into_pyarray(py))?;
        }
        let out = PyDict::new(py);
        out.set_item("trace", trace)?;
        out.set_item("fitness", replay.outcome.fitness)?;
        out.set_item("success", replay.outcome.success)?;
        out.set_item("collided", replay.outcome.collided)?;
        out.set_item("steps", replay.outcome.steps)?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!(
            "Run({:?}, fitness={}, generation={})",
            self.path.display().to_string(),
            self.fitness(),
            self.generation()
        )
    }
}
