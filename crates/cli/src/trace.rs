//! The trace outputs shared by `ares simulate` and `ares replay`: a run's record as CSV, JSON
//! or an SVG drawing (or to standard output for "-"), written as the run goes by a
//! [`TraceSink`], so that a run of any length takes the same memory.
//!
//! The CSV rows go to the output as they come. The JSON document holds the record after the
//! run's outcome, so its values go to a scratch file and the document is assembled at the end.
//! The SVG's size depends on the whole path, so the path's points (every step's, as before: the
//! drawing is the one a record held in memory gives) go to scratch files and the drawing is
//! assembled at the end. Every file output is written to a temporary file beside it and moved
//! into place with the command's other outputs only when all are complete ([`Staging`]).
//!
//! A team's trace ([`TraceSink::open_team`]) is every robot's rows, step-major, with a leading
//! `robot` column in the CSV and JSON, and one path per robot in the drawing.

use crate::Failure;
use crate::io_paths::IoPaths;
use crate::output::Stdout;
use crate::staging::Staging;
use anyhow::Context;
use ares_sim::World;
use ares_sim::export::csv::CsvWriter;
use ares_sim::export::json::{JsonValues, splice_record};
use ares_sim::export::svg::{SvgOptions, SvgTrace, write_svg};
use ares_sim::export::team_svg::{TeamSvgTrace, write_team_svg};
use ares_sim::record::RowSink;
use clap::Args;
use std::fs::File;
use std::io::{BufReader, BufWriter, Seek, Write};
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

    /// Adds the outputs to the files the command writes.
    pub fn declare(&self, paths: &mut IoPaths) {
        for (flag, path) in [
            ("--csv", &self.csv),
            ("--json", &self.json),
            ("--svg", &self.svg),
        ] {
            if let Some(path) = path {
                paths.output(flag, path);
            }
        }
    }
}

/// Where a stream of text goes: standard output, or a file's temporary file.
type Out = Box<dyn Write + Send + Sync>;

/// A writer of 64 KiB chunks to `path`'s temporary file in `staging`, or to standard output.
fn open(staging: &mut Staging, path: &Path) -> Result<Out, Failure> {
    Ok(if path == Path::new("-") {
        Box::new(BufWriter::with_capacity(1 << 16, Stdout::default()))
    } else {
        Box::new(BufWriter::with_capacity(1 << 16, staging.create(path)?))
    })
}

/// A scratch file of `path` in `staging`, written in 64 KiB chunks.
fn scratch(staging: &mut Staging, path: &Path, label: &str) -> Result<BufWriter<File>, Failure> {
    Ok(BufWriter::with_capacity(
        1 << 16,
        staging.scratch(path, label)?,
    ))
}

/// A finished scratch file, to be read from its start.
fn reread(w: BufWriter<File>) -> std::io::Result<BufReader<File>> {
    let mut file = w.into_inner().map_err(|e| e.into_error())?;
    file.rewind()?;
    Ok(BufReader::with_capacity(1 << 16, file))
}

fn cannot_write(path: &Path) -> String {
    format!("{}: cannot write the file", path.display())
}

/// What numbers a team's rows by the team's step: a halted robot is not stepped, so its own
/// step and time stop where it halted while its rows go on.
#[derive(Clone, Copy)]
struct TeamClock {
    robots: u64,
    dt: f64,
    rows: u64,
    step: Option<usize>,
    time: Option<usize>,
}

/// The drawing of a lone robot's run or of a team's, its points in scratch files.
enum Drawing {
    Lone(SvgTrace<BufWriter<File>>),
    Team(TeamSvgTrace<BufWriter<File>>),
}

/// The asked-for outputs of one run, taking its record's rows as they come (a
/// [`RowSink`]; a team's through [`TraceSink::team_row`]); [`TraceSink::finish`] completes
/// them.
pub struct TraceSink {
    /// The columns of the CSV and JSON: a team's start with `robot`.
    columns: Vec<String>,
    csv: Option<(PathBuf, CsvWriter<Out>)>,
    /// The JSON output, its record's values in a scratch file.
    json: Option<(PathBuf, JsonValues<BufWriter<File>>)>,
    /// The SVG output, its paths' points in scratch files.
    svg: Option<(PathBuf, SvgOptions, Drawing)>,
    /// A team's row with its robot index in front (room for one row, kept between rows).
    team_line: Vec<f64>,
    /// A team's clock: its size, dt, the rows taken so far, and the columns of `step` and
    /// `time` in a robot's row (see [`TraceSink::team_row`]).
    team_clock: Option<TeamClock>,
    /// The first failure to write a row, reported by [`TraceSink::finish`].
    error: Option<anyhow::Error>,
}

impl TraceSink {
    /// Opens the outputs of a run in `world` recorded with `columns`: temporary and scratch
    /// files in `staging`, the CSV's header written.
    pub fn open(
        outputs: &TraceOutputs,
        staging: &mut Staging,
        world: &World,
        columns: &[String],
    ) -> Result<Self, Failure> {
        Self::open_with(outputs, staging, columns.to_vec(), |staging, path| {
            let ghost = match outputs.ghost {
                true => Some(scratch(staging, path, "odometer")?),
                false => None,
            };
            let path_points = scratch(staging, path, "path")?;
            Ok(Drawing::Lone(SvgTrace::new(
                world,
                columns,
                path_points,
                ghost,
            )))
        })
    }

    /// Opens the outputs of a run of the team `robots` (their worlds, in team order), each
    /// robot's rows recorded with `columns`: the CSV and JSON get a leading `robot` column.
    /// Give it the rows with [`TraceSink::team_row`], step-major.
    pub fn open_team(
        outputs: &TraceOutputs,
        staging: &mut Staging,
        robots: &[World],
        columns: &[String],
    ) -> Result<Self, Failure> {
        let mut team_columns = Vec::with_capacity(columns.len() + 1);
        team_columns.push("robot".to_string());
        team_columns.extend_from_slice(columns);
        let mut sink = Self::open_with(outputs, staging, team_columns, |staging, path| {
            let points = scratch(staging, path, "points")?;
            Ok(Drawing::Team(TeamSvgTrace::new(robots, columns, points)))
        })?;
        sink.team_line = Vec::with_capacity(columns.len() + 1);
        let find = |name: &str| columns.iter().position(|c| c == name);
        sink.team_clock = Some(TeamClock {
            robots: robots.len().max(1) as u64,
            dt: robots.first().map_or(0.0, World::dt),
            rows: 0,
            step: find("step"),
            time: find("time"),
        });
        Ok(sink)
    }

    fn open_with(
        outputs: &TraceOutputs,
        staging: &mut Staging,
        columns: Vec<String>,
        drawing: impl FnOnce(&mut Staging, &Path) -> Result<Drawing, Failure>,
    ) -> Result<Self, Failure> {
        let csv = match &outputs.csv {
            Some(path) => Some((
                path.clone(),
                CsvWriter::new(open(staging, path)?, &columns)
                    .with_context(|| cannot_write(path))?,
            )),
            None => None,
        };
        let json = match &outputs.json {
            Some(path) => Some((
                path.clone(),
                JsonValues::new(scratch(staging, path, "values")?),
            )),
            None => None,
        };
        let svg = match &outputs.svg {
            Some(path) => {
                let options = SvgOptions {
                    sensor_rays: outputs.rays,
                    odometric_ghost: outputs.ghost,
                };
                Some((path.clone(), options, drawing(staging, path)?))
            }
            None => None,
        };
        Ok(Self {
            columns,
            csv,
            json,
            svg,
            team_line: Vec::new(),
            team_clock: None,
            error: None,
        })
    }

    /// Takes robot `robot`'s next row of a team's run (see [`TraceSink::open_team`]); rows
    /// come step-major, every robot's row of a step in team order. The CSV and JSON give each
    /// row the team's step and time (what a robot that has not halted shows itself; a halted
    /// robot's rows repeat where it stopped, at the team's step).
    pub fn team_row(&mut self, robot: usize, row: &[f64]) {
        if self.error.is_some() {
            return;
        }
        let mut line = std::mem::take(&mut self.team_line);
        line.clear();
        line.push(robot as f64);
        line.extend_from_slice(row);
        if let Some(clock) = &mut self.team_clock {
            let step = clock.rows / clock.robots;
            clock.rows += 1;
            if let Some(v) = clock.step.and_then(|j| line.get_mut(1 + j)) {
                *v = step as f64;
            }
            if let Some(v) = clock.time.and_then(|j| line.get_mut(1 + j)) {
                // As World::time computes it, so that a robot still going reads the same bits.
                *v = step as f64 * clock.dt;
            }
        }
        let written = self
            .write_columns(&line)
            .and_then(|()| match &mut self.svg {
                Some((path, _, Drawing::Team(w))) => {
                    w.row(robot, row).with_context(|| cannot_write(path))
                }
                _ => Ok(()),
            });
        self.team_line = line;
        if let Err(e) = written {
            self.error = Some(e);
        }
    }

    /// Writes a row of the CSV and JSON columns.
    fn write_columns(&mut self, row: &[f64]) -> anyhow::Result<()> {
        if let Some((path, w)) = &mut self.csv {
            w.row(row).with_context(|| cannot_write(path))?;
        }
        if let Some((path, w)) = &mut self.json {
            w.row(row).with_context(|| cannot_write(path))?;
        }
        Ok(())
    }

    fn write_row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        self.write_columns(row)?;
        if let Some((path, _, Drawing::Lone(w))) = &mut self.svg {
            w.row(row).with_context(|| cannot_write(path))?;
        }
        Ok(())
    }

    /// Completes every output of the run that ended in `robots` (the lone robot's world, or
    /// the team's worlds): the JSON document is `json`'s text (called only if asked for;
    /// serde_json's pretty text with [`ares_sim::export::json::RECORD_SLOT`] where the record
    /// goes) with the record spliced in, the drawing shows the worlds at their end. File
    /// outputs stay in `staging` until it is committed. Returns whether any output went to
    /// standard output.
    pub fn finish(
        self,
        robots: &[World],
        staging: &mut Staging,
        json: impl FnOnce() -> Result<String, Failure>,
    ) -> Result<bool, Failure> {
        if let Some(e) = self.error {
            return Err(e.into());
        }
        let mut to_stdout = false;
        if let Some((path, w)) = self.csv {
            w.finish().with_context(|| cannot_write(&path))?;
            to_stdout |= path == Path::new("-");
        }
        if let Some((path, values)) = self.json {
            let doc = json()?;
            let mut out = open(staging, &path)?;
            values
                .finish()
                .and_then(reread)
                .and_then(|values| splice_record(&doc, &self.columns, values, &mut out))
                .and_then(|()| out.flush())
                .with_context(|| cannot_write(&path))?;
            to_stdout |= path == Path::new("-");
        }
        if let Some((path, options, trace)) = self.svg {
            let mut out = open(staging, &path)?;
            (|| {
                match trace {
                    Drawing::Lone(trace) => {
                        let paths = trace.finish()?;
                        let ghost = paths.ghost.map(reread).transpose()?;
                        let points = reread(paths.path)?;
                        let world = robots
                            .first()
                            .ok_or_else(|| std::io::Error::other("a drawing of no robot"))?;
                        write_svg(&mut out, world, options, paths.lo, paths.hi, points, ghost)?;
                    }
                    Drawing::Team(trace) => {
                        let paths = trace.finish()?;
                        let file = paths.points.into_inner().map_err(|e| e.into_error())?;
                        let paths = ares_sim::export::team_svg::TeamSvgPaths {
                            points: file,
                            lo: paths.lo,
                            hi: paths.hi,
                            steps: paths.steps,
                        };
                        write_team_svg(&mut out, robots, options, paths)?;
                    }
                }
                out.flush()
            })()
            .with_context(|| cannot_write(&path))?;
            to_stdout |= path == Path::new("-");
        }
        Ok(to_stdout)
    }
}

impl RowSink for TraceSink {
    fn row(&mut self, row: &[f64]) {
        if self.error.is_none()
            && let Err(e) = self.write_row(row)
        {
            self.error = Some(e);
        }
    }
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
