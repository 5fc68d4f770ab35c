//! [`Cluster`]: this process's place in a run: alone, or one rank of an MPI job.
//!
//! Without the `mpi` feature every process is alone and the coordinator of its own run. With
//! it, `mpirun -n N ares ...` starts N ranks of the same command (SPMD): every rank reads the
//! same files and evaluates its share of the work; rank 0, the coordinator, alone writes files,
//! draws the progress bar and prints.

use crate::Failure;
use ares_evo::{Evaluator, ParallelEvaluator};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// This process in its run.
#[derive(Debug)]
pub struct Cluster {
    #[cfg(feature = "mpi")]
    job: Option<ares_mpi::Job>,
    /// Set when a failure was reached by every rank together (a version or input mismatch):
    /// then the coordinator alone reports it and no rank needs to abort the others.
    failed_together: AtomicBool,
}

/// The evaluator of a command: threads, or ranks of threads.
#[derive(Debug)]
pub enum Engine {
    /// This process's threads.
    Threads(ParallelEvaluator),
    /// The ranks of an MPI job, each with its threads.
    #[cfg(feature = "mpi")]
    Ranks(ares_mpi::MpiEvaluator),
}

impl Evaluator for Engine {
    fn map<T, R>(&self, items: &[T], f: &(dyn Fn(usize, &T) -> R + Sync)) -> Vec<R>
    where
        T: Sync,
        R: Send + Serialize + DeserializeOwned,
    {
        match self {
            Engine::Threads(e) => e.map(items, f),
            #[cfg(feature = "mpi")]
            Engine::Ranks(e) => e.map(items, f),
        }
    }

    fn workers(&self) -> usize {
        match self {
            Engine::Threads(e) => e.workers(),
            #[cfg(feature = "mpi")]
            Engine::Ranks(e) => e.workers(),
        }
    }

    fn total(&self, local: u64) -> u64 {
        match self {
            Engine::Threads(e) => e.total(local),
            #[cfg(feature = "mpi")]
            Engine::Ranks(e) => e.total(local),
        }
    }
}

impl Cluster {
    /// Joins the MPI job this process was started in (with the `mpi` feature; a process
    /// started without `mpirun` is a job of one rank), or stands alone.
    pub fn join() -> Self {
        Self {
            #[cfg(feature = "mpi")]
            job: ares_mpi::Job::start(),
            failed_together: AtomicBool::new(false),
        }
    }

    /// The number of ranks (1 when alone).
    pub fn ranks(&self) -> usize {
        #[cfg(feature = "mpi")]
        if let Some(job) = &self.job {
            return job.size();
        }
        1
    }

    /// This process's rank (0 when alone).
    pub fn rank(&self) -> usize {
        #[cfg(feature = "mpi")]
        if let Some(job) = &self.job {
            return job.rank();
        }
        0
    }

    /// Whether this process writes files, draws progress and prints: rank 0.
    pub fn is_coordinator(&self) -> bool {
        self.rank() == 0
    }

    /// The evaluator of a command on `threads` threads per process. Collective under MPI:
    /// every rank checks that all run the same ares version.
    pub fn evaluator(&self, threads: usize) -> Result<Engine, Failure> {
        #[cfg(feature = "mpi")]
        if self.ranks() > 1 {
            return ares_mpi::MpiEvaluator::new(threads, env!("CARGO_PKG_VERSION"))
                .map(Engine::Ranks)
                .map_err(|e| self.together(e));
        }
        ParallelEvaluator::new(threads)
            .map(Engine::Threads)
            .map_err(|e| Failure::Other(anyhow::anyhow!("starting the evaluation threads: {e}")))
    }

    /// Checks that every rank holds the same inputs (`what`, as text whose bytes `inputs`
    /// gives; computed only under MPI). Collective under MPI; a no-op alone.
    pub fn agree(
        &self,
        engine: &Engine,
        what: &str,
        inputs: impl FnOnce() -> String,
    ) -> Result<(), Failure> {
        match engine {
            Engine::Threads(_) => {
                let _ = (what, inputs);
                Ok(())
            }
            #[cfg(feature = "mpi")]
            Engine::Ranks(e) => e
                .agree(what, ares_mpi::digest(inputs().as_bytes()))
                .map_err(|e| self.together(e)),
        }
    }

    /// With `ARES_MPI_TRAFFIC` set in the environment, prints this rank's part in the
    /// distributed evaluations of a command that ran `seconds` on stderr: maps, messages, bytes,
    /// time in maps and computing (for measuring the cost of distribution).
    pub fn report_traffic(&self, engine: &Engine, seconds: f64) {
        #[cfg(feature = "mpi")]
        if let Engine::Ranks(e) = engine
            && std::env::var_os("ARES_MPI_TRAFFIC").is_some()
        {
            let t = e.traffic();
            eprintln!(
                "traffic rank {}: {} maps, {} messages, {} bytes, {} broadcast bytes, {:.3} s in maps of {seconds:.3} s, {:.3} s computing",
                self.rank(),
                t.maps,
                t.messages,
                t.bytes,
                t.broadcast_bytes,
                t.in_map.as_secs_f64(),
                t.computing.as_secs_f64()
            );
        }
        let _ = (engine, seconds);
    }

    /// A failure every rank reached together.
    #[cfg(feature = "mpi")]
    fn together(&self, e: ares_mpi::MpiError) -> Failure {
        self.failed_together.store(true, Ordering::SeqCst);
        Failure::bad_input(e)
    }

    /// Reports `failure` once and gives the exit code. A rank of a job that failed alone ends
    /// the whole job (`MPI_Abort`) after saying so, so that no rank waits for it for ever.
    pub fn fail(&self, failure: &Failure) -> ExitCode {
        let code = failure.exit_code();
        let together = self.failed_together.load(Ordering::SeqCst);
        if self.ranks() == 1 || together {
            if self.is_coordinator() {
                eprintln!("error: {failure}");
            }
            return ExitCode::from(code);
        }
        #[cfg(feature = "mpi")]
        if let Some(job) = &self.job {
            if self.is_coordinator() {
                eprintln!("error: {failure}");
            } else {
                // The coordinator may be failing the same way (bad arguments): let it say so
                // first, once, and end the job.
                std::thread::sleep(std::time::Duration::from_secs(2));
                eprintln!("error: rank {}: {failure}", self.rank());
            }
            job.abort(i32::from(code));
        }
        eprintln!("error: {failure}");
        ExitCode::from(code)
    }
}
