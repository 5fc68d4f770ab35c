//! `ares.Network`: a genome decoded into the experiment's network, as a Python policy.

use ares_brain::Network;
use ares_rng::RngKey;
use ares_sim::Brain;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;

/// The experiment's network with a genome's weights: readings in, motor commands out, as the
/// robot's brain runs inside `Experiment.evaluate` (genes clamped into their bounds).
#[pyclass(name = "Network", module = "ares")]
pub struct PyNetwork {
    network: Network,
    dt: f64,
}

impl PyNetwork {
    /// `network`, stepped with the time step `dt` (s).
    pub fn new(network: Network, dt: f64) -> Self {
        Self { network, dt }
    }
}

#[pymethods]
impl PyNetwork {
    /// Clears the network's state (recurrent context, CTRNN states), as at a trial's start.
    fn reset(&mut self) {
        self.network.reset(&RngKey::from_seed(0));
    }

    /// The motor commands (left, right) for the sensor readings `readings`.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        readings: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let out = self.network.step(readings.as_slice()?, self.dt);
        Ok(out.to_vec().into_pyarray(py))
    }

    /// Makes the network callable: `network(readings)` is `network.step(readings)`.
    fn __call__<'py>(
        &mut self,
        py: Python<'py>,
        readings: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.step(py, readings)
    }
}
