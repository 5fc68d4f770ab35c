//! # ares-python: the `ares._ares` extension module
//!
//! A thin PyO3 layer over ares's library crates, with no simulation or scoring logic of its
//! own: [`experiment::PyExperiment`] loads an experiment file and evaluates a numpy array of
//! genomes in parallel in Rust with the GIL released; the `ares` Python package (`ares/`)
//! re-exports it. Fitness is bit-identical to `ares validate --trials-seed K`: the trials'
//! keys are those of [`ares_validate::keys::validation_key`].
//!
//! Built by maturin (`pip install ./python`); the Python tests are in `python/tests/`.

mod commands;
mod error;
mod evaluation;
mod evolve;
mod experiment;
mod genomes;
mod network;
mod run;
mod trial;
mod world;

use pyo3::prelude::*;

/// The `ares._ares` module.
#[pymodule]
fn _ares(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ExperimentError", py.get_type::<error::ExperimentError>())?;
    m.add_class::<experiment::PyExperiment>()?;
    m.add_class::<evaluation::PyEvaluation>()?;
    m.add_class::<network::PyNetwork>()?;
    m.add_class::<trial::PyTrial>()?;
    m.add_class::<world::PyWorld>()?;
    m.add_class::<run::PyRun>()?;
    m.add_function(wrap_pyfunction!(evolve::evolve, m)?)?;
    m.add_function(wrap_pyfunction!(evolve::resume, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
