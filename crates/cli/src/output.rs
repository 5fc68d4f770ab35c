//! Writing to standard output without panicking when the reader goes away.

use crate::Failure;
use std::io::Write;

/// Writes to standard output; a reader that closed the pipe early (`| head`) is not an error.
pub fn write_stdout(text: &str) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(anyhow::Error::new(e)
            .context("writing to standard output")
            .into()),
        _ => Ok(()),
    }
}
