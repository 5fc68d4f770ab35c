//! Evaluating genomes on fresh trials: the work (pure Rust, run with the GIL released) and
//! its result as numpy arrays.

use ares_evo::{Evaluator, mean_descriptor};
use ares_experiment::Experiment;
use ares_validate::keys::validation_key;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

/// Genomes evaluated on the same fresh trials: per genome, its fitness (the trials combined
/// as the task says), and per genome and trial, fitness, success and collision; per genome,
/// its behaviour descriptor (the mean of its trials').
#[derive(Debug)]
pub struct Evaluated {
    /// Trials per genome.
    pub trials: usize,
    /// Fitness of each genome.
    pub fitness: Vec<f64>,
    /// Fitness of each trial, genome by genome (row-major, `trials` a row).
    pub trial_fitness: Vec<f64>,
    /// The task's success measure of each trial, row-major.
    pub success: Vec<f64>,
    /// Whether each trial had a collision, row-major.
    pub collided: Vec<bool>,
    /// Descriptor of each genome, row-major (`descriptor_len` a row).
    pub descriptors: Vec<f64>,
    /// Values in a descriptor (0 without one).
    pub descriptor_len: usize,
}

/// Evaluates `genomes` (each of the experiment's genome length and finite) on trials
/// `0..trials` of `trials_seed`: the keys of `ares validate --trials-seed`, so each genome's
/// fitness is what validation reports at the experiment's own noise. The trials of every genome
/// run on `evaluator`'s workers; results are collected in order and combined sequentially, so
/// they do not depend on the number of threads.
pub fn evaluate(
    experiment: &Experiment,
    genomes: &[Vec<f64>],
    trials: u64,
    trials_seed: u64,
    evaluator: &impl Evaluator,
) -> Evaluated {
    let spec = experiment.checked_spec();
    let networks: Vec<_> = genomes
        .iter()
        .map(|g| {
            spec.decode(g)
                .expect("genomes are checked before evaluation")
        })
        .collect();
    let units: Vec<(usize, u64)> = (0..genomes.len())
        .flat_map(|i| (0..trials).map(move |t| (i, t)))
        .collect();
    let results = evaluator.map(&units, &|_, &(i, t)| {
        let key = validation_key(trials_seed, t);
        experiment.run_described_trial(&mut networks[i].clone(), &key)
    });
    let trials = trials as usize;
    let descriptor_len = experiment.describer().map_or(0, |d| d.names().len());
    let mut out = Evaluated {
        trials,
        fitness: Vec::with_capacity(genomes.len()),
        trial_fitness: Vec::with_capacity(results.len()),
        success: Vec::with_capacity(results.len()),
        collided: Vec::with_capacity(results.len()),
        descriptors: Vec::with_capacity(genomes.len() * descriptor_len),
        descriptor_len,
    };
    for chunk in results.chunks(trials) {
        let outcomes: Vec<_> = chunk.iter().map(|r| r.0).collect();
        out.fitness.push(experiment.combine(&outcomes));
        out.trial_fitness.extend(outcomes.iter().map(|o| o.fitness));
        out.success.extend(outcomes.iter().map(|o| o.success));
        out.collided.extend(outcomes.iter().map(|o| o.collided));
        let parts: Vec<Vec<f64>> = chunk.iter().map(|r| r.1.clone()).collect();
        let descriptor = mean_descriptor(&parts);
        if descriptor.len() == descriptor_len {
            out.descriptors.extend(descriptor);
        } else {
            out.descriptors
                .extend(std::iter::repeat_n(f64::NAN, descriptor_len));
        }
    }
    out
}

/// The result of `Experiment.evaluate`: numpy arrays, one row per genome.
#[pyclass(name = "Evaluation", module = "ares", frozen)]
pub struct PyEvaluation {
    /// Fitness of each genome, shape (n,): its trials combined as the task says.
    #[pyo3(get)]
    fitness: Py<PyArray1<f64>>,
    /// Fitness of each trial, shape (n, trials).
    #[pyo3(get)]
    trial_fitness: Py<PyArray2<f64>>,
    /// The task's success measure of each trial, shape (n, trials).
    #[pyo3(get)]
    success: Py<PyArray2<f64>>,
    /// Whether each trial had a collision, shape (n, trials), bool.
    #[pyo3(get)]
    collisions: Py<PyArray2<bool>>,
    /// Behaviour descriptor of each genome (the mean of its trials'), shape (n, d); d is 0
    /// when the task has no descriptor.
    #[pyo3(get)]
    descriptors: Py<PyArray2<f64>>,
}

impl PyEvaluation {
    /// The arrays of `e`.
    pub fn new(py: Python<'_>, e: Evaluated) -> Self {
        let n = e.fitness.len();
        let grid = |v: Vec<f64>, cols: usize| {
            Array2::from_shape_vec((n, cols), v)
                .expect("row-major by construction")
                .into_pyarray(py)
                .unbind()
        };
        let collisions = Array2::from_shape_vec((n, e.trials), e.collided)
            .expect("row-major by construction")
            .into_pyarray(py)
            .unbind();
        Self {
            trial_fitness: grid(e.trial_fitness, e.trials),
            success: grid(e.success, e.trials),
            descriptors: grid(e.descriptors, e.descriptor_len),
            fitness: e.fitness.into_pyarray(py).unbind(),
            collisions,
        }
    }
}

#[pymethods]
impl PyEvaluation {
    fn __len__(&self, py: Python<'_>) -> usize {
        use numpy::PyUntypedArrayMethods;
        self.fitness.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        use numpy::PyUntypedArrayMethods;
        let t = self.trial_fitness.bind(py).shape();
        format!("Evaluation(genomes={}, trials={})", t[0], t[1])
    }
}
