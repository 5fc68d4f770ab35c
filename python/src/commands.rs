//! Motor commands from Python: two finite numbers, left and right.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `commands` (any sequence or array of two numbers) as the left and right motor signals; a
/// ValueError unless there are exactly two and both are finite.
pub fn read_commands(commands: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    let values: Vec<f64> = match commands.extract::<numpy::PyReadonlyArray1<'_, f64>>() {
        Ok(array) => array.as_array().to_vec(),
        Err(_) => commands.extract().map_err(|_| {
            PyValueError::new_err("motor commands: give two numbers, left and right")
        })?,
    };
    match values[..] {
        [l, r] if l.is_finite() && r.is_finite() => Ok([l, r]),
        [_, _] => Err(PyValueError::new_err(format!(
            "motor commands {values:?}: both must be finite numbers (1 is full voltage)"
        ))),
        _ => Err(PyValueError::new_err(format!(
            "motor commands: two numbers are needed (left, right), not {}",
            values.len()
        ))),
    }
}
