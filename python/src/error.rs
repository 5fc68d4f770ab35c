//! `ares.ExperimentError`: a file that cannot be used, with its file, line, column and key.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    _ares,
    ExperimentError,
    PyValueError,
    "An experiment, scenario or run file that cannot be used. `str(e)` is the message the \
     `ares` command prints (file:line:column: key `k`: what is wrong and what is allowed); the \
     attributes `file`, `line`, `column`, `key` and `message` hold its parts (`line`, `column` \
     None and `key` empty where they do not apply)."
);

/// The parts of an error: file, line, column, key, message.
struct Parts {
    file: String,
    line: Option<usize>,
    column: Option<usize>,
    key: String,
    message: String,
}

/// The Python exception of a scenario error, its parts as attributes.
pub fn scenario_error(py: Python<'_>, e: &ares_sim::ScenarioError) -> PyErr {
    let parts = match e {
        ares_sim::ScenarioError::Invalid {
            file,
            line,
            column,
            key,
            message,
        } => Parts {
            file: file.display().to_string(),
            line: *line,
            column: *column,
            key: key.clone(),
            message: message.clone(),
        },
        ares_sim::ScenarioError::Read { file, source } => Parts {
            file: file.display().to_string(),
            line: None,
            column: None,
            key: String::new(),
            message: format!("cannot read the file: {source}"),
        },
        other => Parts {
            file: String::new(),
            line: None,
            column: None,
            key: String::new(),
            message: other.to_string(),
        },
    };
    with_parts(py, e.to_string(), parts)
}

/// The Python exception of an experiment error, its parts as attributes.
pub fn experiment_error(py: Python<'_>, e: &ares_experiment::ExperimentError) -> PyErr {
    use ares_experiment::ExperimentError as E;
    match e {
        E::Invalid(inner) => scenario_error(py, inner),
        E::Read { file, source } => {
            let parts = Parts {
                file: file.display().to_string(),
                line: None,
                column: None,
                key: String::new(),
                message: format!("cannot read the file: {source}"),
            };
            with_parts(py, e.to_string(), parts)
        }
        other => {
            let parts = Parts {
                file: String::new(),
                line: None,
                column: None,
                key: String::new(),
                message: other.to_string(),
            };
            with_parts(py, e.to_string(), parts)
        }
    }
}

/// An [`ExperimentError`] with message `text` and the attributes of `parts`.
fn with_parts(py: Python<'_>, text: String, parts: Parts) -> PyErr {
    let err = ExperimentError::new_err(text);
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("file", parts.file)?;
        value.setattr("line", parts.line)?;
        value.setattr("column", parts.column)?;
        value.setattr("key", parts.key)?;
        value.setattr("message", parts.message)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}
