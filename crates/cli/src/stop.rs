//! Stopping `ares evolve` from outside the command, between two generations: the Python
//! package's Ctrl-C ([`request_stop`]). The run halts before the generation just evaluated is
//! logged, as if killed just after the previous generation's checkpoint, so `ares evolve
//! --resume` continues it with the bits of an uninterrupted run.

use ares_evo::{EvoError, GenerationReport, Observer, Progress};
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether a stop was asked for and not yet taken.
static STOP: AtomicBool = AtomicBool::new(false);

/// The message of a run stopped by [`request_stop`].
pub const STOPPED: &str = "stopped on request";

/// Asks every run of this process to stop at the end of its current generation.
pub fn request_stop() {
    STOP.store(true, Ordering::SeqCst);
}

/// Clears a stop request (before a new command starts).
pub fn clear_stop() {
    STOP.store(false, Ordering::SeqCst);
}

/// The observer that stops a run when asked; put first, so no other observer sees the
/// generation it stops at.
pub(crate) struct StopObserver;

impl Observer for StopObserver {
    fn generation(&mut self, _: &Progress, _: &GenerationReport<'_>) -> Result<(), EvoError> {
        if STOP.load(Ordering::SeqCst) {
            return Err(EvoError::Observer(STOPPED.into()));
        }
        Ok(())
    }
}
