//! The trace outputs shared by `ares simulate` and `ares replay`: a run's record as CSV, JSON
//! or an SVG drawing, each written atomically (or to standard output for "-").

use crate::Failure;
use crate::output::write_stdout;
use anyhow::Context;
use ares_sim::export::svg::{SvgOptions, to_svg};
use ares_sim::export::{csv::to_csv, write_atomic};
use ares_sim::{MotionRecord, World};
use clap::Args;
use std::path::{Path, PathBuf};

/// Where to write a trace, and what to draw.
#[derive(Debug, Args)]
pub struct TraceOutputs {
    /// Write the trace (one row per step) as CSV here ("-" for standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the run's settings, outcome and trace as JSON here ("-" for standard output).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Draw the arena, the path and the robot as SVG here.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// In the SVG, draw the IR sensors' rays at the final pose (ARSim's ShowSensorRays).
    #[arg(long)]
    pub rays: bool,
    /// In the SVG, draw the odometer's estimated path (ARSim's ShowOdometricGhost).
    #[arg(long)]
    pub ghost: bool,
}

impl TraceOutputs {
    /// Whether any output is asked for.
    pub fn any(&self) -> bool {
        self.csv.is_some() || self.json.is_some() || self.svg.is_some()
    }

    /// Refuses unusable output paths before any work is done.
    pub fn check(&self) -> Result<(), Failure> {
        [&self.csv, &self.json, &self.svg]
            .into_iter()
            .flatten()
            .try_for_each(|p| check_output_path(p))
    }

    /// The asked-for outputs of a finished run, in memory: CSV and SVG from the record and the
    /// world at its end, JSON from `json` (called only if asked for).
    pub fn render(
        &self,
        world: &World,
        record: &MotionRecord,
        json: impl FnOnce() -> Result<String, Failure>,
    ) -> Result<Vec<(PathBuf, String)>, Failure> {
        let mut outputs = Vec::new();
        if let Some(path) = &self.csv {
            outputs.push((path.clone(), to_csv(record)));
        }
        if let Some(path) = &self.json {
            outputs.push((path.clone(), json()?));
        }
        if let Some(path) = &self.svg {
            let options = SvgOptions {
                sensor_rays: self.rays,
                odometric_ghost: self.ghost,
            };
            outputs.push((path.clone(), to_svg(world, record, options)));
        }
        Ok(outputs)
    }
}

/// Writes each output (atomically, or to standard output for "-"); returns whether any went
/// to standard output.
pub fn write_outputs(outputs: &[(PathBuf, String)]) -> Result<bool, Failure> {
    let mut to_stdout = false;
    for (path, text) in outputs {
        if path == Path::new("-") {
            write_stdout(text)?;
            to_stdout = true;
        } else {
            write_atomic(path, text.as_bytes())
                .with_context(|| format!("{}: cannot write the file", path.display()))?;
        }
    }
    Ok(to_stdout)
}

/// Refuses an output path whose folder does not exist, or that is a folder.
pub fn check_output_path(path: &Path) -> Result<(), Failure> {
    if path == Path::new("-") {
        return Ok(());
    }
    if path.is_dir() {
        return Err(Failure::bad_input(format!(
            "{}: is a folder; give a file name for the output",
            path.display()
        )));
    }
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => {
            Err(Failure::bad_input(format!(
                "{}: the folder {} does not exist",
                path.display(),
                dir.display()
            )))
        }
        _ => Ok(()),
    }
}
