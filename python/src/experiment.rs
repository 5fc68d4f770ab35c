//! `ares.Experiment`: a checked experiment file, which evaluates genomes.

use crate::error::experiment_error;
use crate::evaluation::{PyEvaluation, evaluate};
use crate::genomes::read_genomes;
use crate::network::PyNetwork;
use crate::trial::PyTrial;
use ares_evo::ParallelEvaluator;
use ares_experiment::Experiment;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// The most trials one evaluation may ask for per genome (as `ares validate --trials`).
const MAX_TRIALS: u64 = 1_000_000;

/// An experiment file, read and checked as `ares evolve` checks it.
#[pyclass(name = "Experiment", module = "ares", frozen)]
pub struct PyExperiment {
    experiment: Arc<Experiment>,
    path: PathBuf,
    /// The last evaluator made, with the thread count asked for (0: one per CPU).
    pool: Mutex<Option<(usize, Arc<ParallelEvaluator>)>>,
}

impl PyExperiment {
    /// The Python object of a checked experiment read from `path`.
    pub fn new(experiment: Experiment, path: PathBuf) -> Self {
        Self {
            experiment: Arc::new(experiment),
            path,
            pool: Mutex::new(None),
        }
    }

    /// The checked experiment.
    pub fn inner(&self) -> &Arc<Experiment> {
        &self.experiment
    }

    /// An evaluator on `threads` threads (0: one per CPU), made once per thread count.
    fn evaluator(&self, threads: usize) -> PyResult<Arc<ParallelEvaluator>> {
        let mut pool = self.pool.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((n, e)) = pool.as_ref()
            && *n == threads
        {
            return Ok(Arc::clone(e));
        }
        let e = Arc::new(
            ParallelEvaluator::new(threads).map_err(|e| PyRuntimeError::new_err(e.to_string()))?,
        );
        *pool = Some((threads, Arc::clone(&e)));
        Ok(e)
    }
}

#[pymethods]
impl PyExperiment {
    /// Reads and checks the experiment file at `path`, with the checks and messages of the
    /// `ares` command; a bad file raises `ares.ExperimentError` naming file, line and key.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let experiment = Experiment::load(&path).map_err(|e| experiment_error(py, &e))?;
        Ok(Self::new(experiment, path))
    }

    /// The experiment file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The experiment's `name`.
    #[getter]
    fn name(&self) -> String {
        self.experiment.config().name.clone()
    }

    /// The experiment's master `seed`.
    #[getter]
    fn seed(&self) -> u64 {
        self.experiment.config().seed
    }

    /// Genes in a genome (the network's weights, biases and any time constants or gains).
    #[getter]
    fn genome_length(&self) -> usize {
        self.experiment.checked_spec().genome_len()
    }

    /// The genes' bounds as two arrays, (low, high), each of `genome_length` values. Genes
    /// outside them are clamped into them when a genome is decoded.
    #[getter]
    fn bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let b = self.experiment.spec().bounds();
        let low: Vec<f64> = b.iter().map(|x| x.0).collect();
        let high: Vec<f64> = b.iter().map(|x| x.1).collect();
        (low.into_pyarray(py), high.into_pyarray(py))
    }

    /// Trials per evaluation (`task.trials`), the default of `evaluate`'s `trials`.
    #[getter]
    fn trials(&self) -> u64 {
        self.experiment.config().task.trials
    }

    /// Steps per trial (`simulation.steps`).
    #[getter]
    fn steps(&self) -> u64 {
        self.experiment.config().simulation.steps
    }

    /// Robot-steps simulated by this experiment's `evaluate` calls so far (over all
    /// threads), to measure throughput.
    #[getter]
    fn robot_steps(&self) -> u64 {
        self.experiment.robot_steps()
    }

    /// The task's kind (`task.kind`).
    #[getter]
    fn task(&self) -> String {
        self.experiment.config().task.kind.clone()
    }

    /// The names of the behaviour descriptor's values (`task.descriptor`); empty without one.
    #[getter]
    fn descriptor_names(&self) -> Vec<String> {
        self.experiment
            .describer()
            .map_or_else(Vec::new, |d| d.names())
    }

    /// The bounds of the descriptor's values, (low, high) arrays; empty without one.
    #[getter]
    fn descriptor_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let b = self
            .experiment
            .describer()
            .map_or_else(Vec::new, |d| d.bounds());
        let low: Vec<f64> = b.iter().map(|x| x.0).collect();
        let high: Vec<f64> = b.iter().map(|x| x.1).collect();
        (low.into_pyarray(py), high.into_pyarray(py))
    }

    /// Evaluates each row of `genomes` (a 2-D float64 array of `genome_length` columns) on
    /// `trials` fresh trials (default: `task.trials`) drawn from `trials_seed` (default: the
    /// experiment's seed), the trials of `ares validate --trials-seed K`: fitness is the
    /// validation's at the experiment's own noise, to the bit. Runs on `threads` threads
    /// (default: one per CPU) with the GIL released; results do not depend on the count.
    #[pyo3(signature = (genomes, trials=None, trials_seed=None, threads=None))]
    fn evaluate(
        &self,
        py: Python<'_>,
        genomes: &Bound<'_, PyAny>,
        trials: Option<u64>,
        trials_seed: Option<u64>,
        threads: Option<usize>,
    ) -> PyResult<PyEvaluation> {
        let genomes = read_genomes(genomes, self.genome_length())?;
        let trials = trials.unwrap_or_else(|| self.trials());
        if !(1..=MAX_TRIALS).contains(&trials) {
            return Err(PyValueError::new_err(format!(
                "trials={trials}: give from 1 to {MAX_TRIALS} trials"
            )));
        }
        if threads == Some(0) {
            return Err(PyValueError::new_err(
                "threads=0: give 1 thread or more, or None for one per CPU",
            ));
        }
        let evaluator = self.evaluator(threads.unwrap_or(0))?;
        let seed = trials_seed.unwrap_or_else(|| self.seed());
        let experiment = &*self.experiment;
        let result = py.detach(|| evaluate(experiment, &genomes, trials, seed, &*evaluator));
        Ok(PyEvaluation::new(py, result))
    }

    /// Trial `trial` (default 0) of `trials_seed` (default: the experiment's seed), stepped
    /// from Python: the world, start pose and noise `evaluate` uses for that trial, the task's
    /// score as reward.
    #[pyo3(signature = (trial=0, trials_seed=None))]
    fn trial(&self, trial: u64, trials_seed: Option<u64>) -> PyResult<PyTrial> {
        let seed = trials_seed.unwrap_or_else(|| self.seed());
        PyTrial::start(Arc::clone(&self.experiment), seed, trial)
    }

    /// The experiment's network with the weights of `genome` (one genome of
    /// `genome_length` finite genes), to run as a policy.
    fn network(&self, genome: &Bound<'_, PyAny>) -> PyResult<PyNetwork> {
        let py = genome.py();
        let rows = py
            .import("numpy")?
            .getattr("atleast_2d")?
            .call1((genome,))?;
        let genomes = read_genomes(&rows, self.genome_length())?;
        if genomes.len() != 1 {
            return Err(PyValueError::new_err(format!(
                "genome: one genome is needed, not {}",
                genomes.len()
            )));
        }
        let network = self
            .experiment
            .checked_spec()
            .decode(&genomes[0])
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyNetwork::new(network, self.experiment.world_config().dt))
    }

    fn __repr__(&self) -> String {
        format!(
            "Experiment({:?}, task={:?}, genome_length={})",
            self.path.display().to_string(),
            self.task(),
            self.genome_length()
        )
    }
}
