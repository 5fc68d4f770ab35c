//! `ares.evolve` and `ares.resume`: what `ares evolve` runs, in this process, stopped cleanly
//! by Python's Ctrl-C.

use crate::error::ExperimentError;
use ares_cli::Failure;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::ffi::OsString;
use std::path::PathBuf;
use std::time::Duration;

/// How often the waiting thread looks for Ctrl-C.
const POLL: Duration = Duration::from_millis(50);

/// Runs `ares ARGS` on a thread of its own while this one, the GIL released between looks,
/// watches for Python's signals: on Ctrl-C (KeyboardInterrupt) the run is asked to stop after
/// its current generation (its checkpoint intact, so `resume` continues it with the bits of an
/// uninterrupted run) and the KeyboardInterrupt is raised once it has.
fn run_command(py: Python<'_>, args: Vec<OsString>) -> PyResult<()> {
    ares_cli::clear_stop();
    let worker = std::thread::spawn(move || ares_cli::run_args(args));
    let mut interrupted = None;
    while !worker.is_finished() {
        py.detach(|| std::thread::sleep(POLL));
        if interrupted.is_none()
            && let Err(e) = py.check_signals()
        {
            ares_cli::request_stop();
            interrupted = Some(e);
        }
    }
    let result = worker
        .join()
        .map_err(|_| PyRuntimeError::new_err("ares evolve panicked"))?;
    if let Some(e) = interrupted {
        return Err(e);
    }
    result.map_err(|f| match f {
        Failure::BadInput(m) => ExperimentError::new_err(m.0),
        other => PyRuntimeError::new_err(other.to_string()),
    })
}

/// The flags shared by `evolve` and `resume`.
fn common(args: &mut Vec<OsString>, generations: Option<u64>, threads: Option<usize>, quiet: bool) {
    if let Some(g) = generations {
        args.extend(["--generations".into(), g.to_string().into()]);
    }
    if let Some(t) = threads {
        args.extend(["--threads".into(), t.to_string().into()]);
    }
    if quiet {
        args.push("--quiet".into());
    }
}

/// Evolves the experiment file `experiment` into the run folder `out` (made; it must not
/// exist yet, or be empty), exactly as `ares evolve EXPERIMENT -o OUT` does, with its flags
/// `--seed`, `--replicates` (then `out` holds one folder per seed, `seed-S`), `--generations`,
/// `--threads` and `--quiet`. Ctrl-C stops it after the current generation, raising
/// KeyboardInterrupt; `resume(out)` continues it. A bad file raises `ares.ExperimentError`.
#[pyfunction]
#[allow(clippy::too_many_arguments)] // the command's flags, each a keyword argument in Python
#[pyo3(signature = (experiment, out, seed=None, replicates=None, generations=None, threads=None, quiet=true))]
pub fn evolve(
    py: Python<'_>,
    experiment: PathBuf,
    out: PathBuf,
    seed: Option<u64>,
    replicates: Option<u64>,
    generations: Option<u64>,
    threads: Option<usize>,
    quiet: bool,
) -> PyResult<()> {
    let mut args: Vec<OsString> = vec!["ares".into(), "evolve".into(), experiment.into()];
    args.extend(["--out".into(), out.into()]);
    if let Some(s) = seed {
        args.extend(["--seed".into(), s.to_string().into()]);
    }
    if let Some(n) = replicates {
        args.extend(["--replicates".into(), n.to_string().into()]);
    }
    common(&mut args, generations, threads, quiet);
    run_command(py, args)
}

/// Continues the stopped (or finished, with more `generations`) run or replicates folder
/// `run`, as `ares evolve --resume RUN` does.
#[pyfunction]
#[pyo3(signature = (run, generations=None, threads=None, quiet=true))]
pub fn resume(
    py: Python<'_>,
    run: PathBuf,
    generations: Option<u64>,
    threads: Option<usize>,
    quiet: bool,
) -> PyResult<()> {
    let mut args: Vec<OsString> = vec!["ares".into(), "evolve".into(), "--resume".into()];
    args.push(run.into());
    common(&mut args, generations, threads, quiet);
    run_command(py, args)
}
