//! # ares-mpi: evaluation spread over MPI ranks
//!
//! [`MpiEvaluator`] is an [`ares_evo::Evaluator`] over the processes of an MPI job (rsmpi over
//! OpenMPI), each rank with its own rayon threads. The job runs SPMD: every rank runs the same
//! command, reads the same files and calls [`Evaluator::map`](ares_evo::Evaluator::map) with
//! the same items in the same order; only unit indices and results cross.
//!
//! - Rank 0, the coordinator, hands out chunks of unit indices on request, shrinking as the
//!   work runs out ([`chunk`], guided self-scheduling), so that uneven units (trials that end
//!   early at a collision) balance. On one thread it answers every waiting request, then
//!   computes a chunk of one unit per own thread, and again: a request waits at most one unit.
//! - Workers ask for their next chunk before computing the one they hold (so the answer is
//!   there when they are done), and send back each chunk's results (postcard bytes, so NaN and
//!   every bit of an `f64` cross unchanged).
//! - Rank 0 then sends every worker the whole ordered result vector, so every rank leaves `map` with
//!   the same results and runs on with the same state: nothing else needs to be sent.
//!
//! Each unit is a pure function of its index (every random draw comes from a seeded stream),
//! so the results are bit for bit those of a single process, for any number of ranks and
//! threads. [`MpiEvaluator::new`] refuses ranks of different ares versions, and
//! [`MpiEvaluator::agree`] ranks whose inputs differ; every rank reaches the same verdict.
//!
//! ## The `mpi` feature
//!
//! The evaluator needs the crate's `mpi` feature (and OpenMPI to build); without it only the
//! MPI-free parts ([`chunk`], [`digest`], [`MpiError`], [`Traffic`]) are built, so that the
//! workspace builds and tests on machines without MPI.
//!
#![cfg_attr(
    feature = "mpi",
    doc = "\n[`MpiEvaluator`]: crate::MpiEvaluator\n[`MpiEvaluator::new`]: crate::MpiEvaluator::new\n[`MpiEvaluator::agree`]: crate::MpiEvaluator::agree"
)]
#![cfg_attr(
    not(feature = "mpi"),
    doc = "\n[`MpiEvaluator`]: #the-mpi-feature\n[`MpiEvaluator::new`]: #the-mpi-feature\n[`MpiEvaluator::agree`]: #the-mpi-feature"
)]

mod agreement;
mod chunk;
mod error;
#[cfg(feature = "mpi")]
mod evaluator;
#[cfg(feature = "mpi")]
mod job;
mod traffic;
#[cfg(feature = "mpi")]
mod wire;

pub use agreement::digest;
pub use chunk::chunk;
pub use error::MpiError;
#[cfg(feature = "mpi")]
pub use evaluator::MpiEvaluator;
#[cfg(feature = "mpi")]
pub use job::Job;
pub use traffic::Traffic;
