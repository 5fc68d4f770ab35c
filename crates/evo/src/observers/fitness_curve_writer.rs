//! [`FitnessCurveWriter`]: the fitness curve as an append-only log, and as a JSON file at the
//! end of each session.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::atomic::write_json_atomic;
use crate::fitness_log::complete_lines;
use crate::{EvoError, GenerationReport, Observer, Progress};

/// Appends each generation's [`GenerationStats`](crate::GenerationStats) as one JSON line to a
/// log (flushed to disk before the executor's checkpoint of that generation), and writes the
/// whole history, a JSON array, to the curve file atomically when the session ends.
///
/// The cost of a generation does not grow with the run: the log only grows at its end, and the
/// curve file is written once per session. At every moment the log holds every checkpointed
/// generation (perhaps one more, and a partial line after a kill, which
/// [`restore_history`](crate::restore_history) and [`read_fitness_log`](crate::read_fitness_log)
/// leave out), and the curve file is whole (the last session's).
#[derive(Debug)]
pub struct FitnessCurveWriter {
    curve: PathBuf,
    log: PathBuf,
    file: Option<File>,
}

impl FitnessCurveWriter {
    /// A writer of the curve file `curve` and the log `log` (their folder must exist).
    pub fn new(curve: impl Into<PathBuf>, log: impl Into<PathBuf>) -> Self {
        Self {
            curve: curve.into(),
            log: log.into(),
            file: None,
        }
    }
}

/// Opens the log at `path` for appending after its first `keep` lines, cutting off what
/// follows them (a generation the last session logged but did not checkpoint, or a partial
/// line). A link at its name is refused, never followed (the log is written in place).
fn open_log(path: &Path, keep: usize) -> Result<File, EvoError> {
    let io = |e: std::io::Error| EvoError::Io(format!("{}: {e}", path.display()));
    let mut file = ares_rng::in_place::open_read_write(path, true).map_err(io)?;
    let bytes = if keep == 0 {
        0
    } else {
        let mut text = Vec::new();
        file.read_to_end(&mut text).map_err(io)?;
        let ends = complete_lines(&text);
        let Some(&end) = ends.get(keep - 1) else {
            return Err(EvoError::Io(format!(
                "{}: the fitness log holds {} generations, the run {keep}",
                path.display(),
                ends.len()
            )));
        };
        end as u64
    };
    file.set_len(bytes).map_err(io)?;
    file.seek(SeekFrom::End(0)).map_err(io)?;
    Ok(file)
}

impl Observer for FitnessCurveWriter {
    fn start(&mut self, progress: &Progress, _until: u64) -> Result<(), EvoError> {
        self.file = Some(open_log(&self.log, progress.history.len())?);
        Ok(())
    }

    fn generation(
        &mut self,
        _progress: &Progress,
        report: &GenerationReport<'_>,
    ) -> Result<(), EvoError> {
        let io = |e: std::io::Error| EvoError::Io(format!("{}: {e}", self.log.display()));
        let Some(file) = self.file.as_mut() else {
            return Err(EvoError::Io(format!(
                "{}: the fitness log was not opened (no start of the session)",
                self.log.display()
            )));
        };
        let mut line = serde_json::to_vec(report.stats).map_err(|e| EvoError::Serialise {
            path: self.log.clone(),
            reason: e.to_string(),
        })?;
        line.push(b'\n');
        file.write_all(&line).map_err(io)?;
        file.sync_data().map_err(io)
    }

    fn finish(&mut self, progress: &Progress) -> Result<(), EvoError> {
        self.file = None;
        write_json_atomic(&self.curve, &progress.history, true)
    }
}
