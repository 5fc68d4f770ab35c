//! Genomes from Python: a 2-D float64 array, one genome a row, checked before any work.

use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The rows of `genomes` (anything numpy turns into a float64 array) as genomes of
/// `genome_len` genes. A ValueError says what is wrong: not 2-D, a row of another length, no
/// row at all, or a gene that is NaN or infinite (with its row and column).
pub fn read_genomes(genomes: &Bound<'_, PyAny>, genome_len: usize) -> PyResult<Vec<Vec<f64>>> {
    let py = genomes.py();
    let numpy = py.import("numpy")?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let array = numpy
        .getattr("asarray")?
        .call((genomes,), Some(&kwargs))
        .map_err(|e| PyValueError::new_err(format!("genomes: not an array of numbers ({e})")))?;
    let ndim: usize = array.getattr("ndim")?.extract()?;
    if ndim != 2 {
        let shape: Vec<usize> = array.getattr("shape")?.extract()?;
        return Err(PyValueError::new_err(format!(
            "genomes: a 2-D array is needed, one genome of {genome_len} genes a row; this one \
             has shape {shape:?} (for one genome, pass genome.reshape(1, -1))"
        )));
    }
    let array: PyReadonlyArray2<'_, f64> = array.extract()?;
    let [rows, cols] = [array.shape()[0], array.shape()[1]];
    if cols != genome_len || rows == 0 {
        return Err(PyValueError::new_err(format!(
            "genomes: shape ({rows}, {cols}); the experiment's genomes have {genome_len} genes, \
             so the shape must be (n, {genome_len}) with n >= 1"
        )));
    }
    let view = array.as_array();
    let mut out = Vec::with_capacity(rows);
    for (i, row) in view.rows().into_iter().enumerate() {
        if let Some(j) = row.iter().position(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "genomes[{i}, {j}] is {}: every gene must be a finite number",
                row[j]
            )));
        }
        out.push(row.to_vec());
    }
    Ok(out)
}
