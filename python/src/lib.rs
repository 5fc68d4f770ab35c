//! # ares-python: the `ares._ares` extension module
//!
//! A thin PyO3 layer over ares's library crates, with no simulation or scoring logic of its
//! own:
//! - `experiment::PyExperiment` (`ares.Experiment`) loads an experiment file and evaluates a
//!   numpy array of genomes in parallel in Rust with the GIL released
//!   (`evaluation::evaluate`); fitness is bit-identical to `ares validate --trials-seed K`,
//!   the trials' keys being [`ares_validate::keys::validation_key`]'s;
//! - `world::PyWorld` (`ares.World`) steps a scenario's world with motor commands from
//!   Python, `trial::PyTrial` (`ares.Trial`) an experiment's trial with the task's score as
//!   reward (the Gymnasium environment's core), `network::PyNetwork` a decoded genome;
//! - `evolve::evolve` runs `ares evolve` in-process, stopped cleanly by Ctrl-C, and
//!   `run::PyRun` (`ares.Run`) reads a run folder's champion and replays it.
//!
//! The `ares` Python package (`ares/`) re-exports it. Built by maturin (`pip install
//! ./python`); the Python tests are in `python/tests/`, the examples in `python/examples/`.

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
