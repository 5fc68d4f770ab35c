//! `ares simulate`: run one scenario file.

use crate::Failure;
use crate::output::write_stdout;
use anyhow::Context;
use ares_sim::export::svg::{SvgOptions, to_svg};
use ares_sim::export::{csv::to_csv, write_atomic};
use ares_sim::{MotionRecord, RunSummary, Scenario, World};
use clap::Args;
use serde::Serialize;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `ares simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario file (TOML).
    scenario: PathBuf,
    /// Write the trajectory as CSV here ("-" for standard output).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write the resolved scenario, summary and trajectory as JSON here ("-" for standard output).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Draw the arena, the path and the robot as SVG here.
    #[arg(long, value_name = "FILE")]
    svg: Option<PathBuf>,
    /// In the SVG, draw the IR sensors' rays at the final pose (ARSim's ShowSensorRays).
    #[arg(long)]
    rays: bool,
    /// In the SVG, draw the odometer's estimated path (ARSim's ShowOdometricGhost).
    #[arg(long)]
    ghost: bool,
}

#[derive(Serialize)]
struct SummaryJson<'a> {
    steps: u64,
    collided: bool,
    terminated_by_collision: bool,
    distance: f64,
    final_pose: ares_sim::Pose,
    final_odometer: ares_sim::Pose,
    #[serde(skip_serializing_if = "Option::is_none")]
    record: Option<&'a MotionRecord>,
}

#[derive(Serialize)]
struct RunJson<'a> {
    ares_version: &'static str,
    scenario_file: String,
    scenario: &'a ares_sim::ScenarioConfig,
    summary: SummaryJson<'a>,
}

/// Runs `ares simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), Failure> {
    let scenario = Scenario::load(&args.scenario).map_err(Failure::bad_input)?;
    for out in [&args.csv, &args.json, &args.svg].into_iter().flatten() {
        check_output_path(out)?;
    }
    let steps = scenario.config.steps;
    let mut world = scenario.world();
    let mut brain = scenario.brain();
    let wants_record = args.csv.is_some() || args.json.is_some() || args.svg.is_some();
    let mut record = wants_record.then(|| MotionRecord::new(&world, steps as usize + 1));
    let started = Instant::now();
    let summary = ares_sim::run(&mut world, &mut brain, steps, record.as_mut());
    let elapsed = started.elapsed().as_secs_f64();

    let mut outputs: Vec<(&Path, String)> = Vec::new();
    if let (Some(path), Some(rec)) = (&args.csv, &record) {
        outputs.push((path, to_csv(rec)));
    }
    if let Some(path) = &args.json {
        let doc = RunJson {
            ares_version: env!("CARGO_PKG_VERSION"),
            scenario_file: args.scenario.display().to_string(),
            scenario: &scenario.config,
            summary: summary_json(&world, &summary, record.as_ref()),
        };
        let text = serde_json::to_string_pretty(&doc).context("encoding the JSON output")?;
        outputs.push((path, text + "\n"));
    }
    if let (Some(path), Some(rec)) = (&args.svg, &record) {
        let options = SvgOptions {
            sensor_rays: args.rays,
            odometric_ghost: args.ghost,
        };
        outputs.push((path, to_svg(&world, rec, options)));
    }
    for (path, text) in &outputs {
        if path == &Path::new("-") {
            write_stdout(text)?;
        } else {
            write_atomic(path, text.as_bytes())
                .with_context(|| format!("{}: cannot write the file", path.display()))?;
        }
    }
    if outputs.is_empty() {
        write_stdout(&summary_text(
            &args.scenario,
            &scenario,
            &world,
            &summary,
            elapsed,
        ))?;
    }
    Ok(())
}

/// Refuses an output path whose folder does not exist, before any work is done.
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

fn summary_json<'a>(
    world: &World,
    s: &RunSummary,
    record: Option<&'a MotionRecord>,
) -> SummaryJson<'a> {
    SummaryJson {
        steps: s.steps,
        collided: s.collided,
        terminated_by_collision: s.terminated_by_collision,
        distance: s.distance,
        final_pose: world.state().pose,
        final_odometer: world.odometer_reading(),
        record,
    }
}

fn summary_text(
    file: &Path,
    scenario: &Scenario,
    world: &World,
    s: &RunSummary,
    elapsed: f64,
) -> String {
    let mut text = String::new();
    let c = &scenario.config;
    let st = world.state();
    let odo = world.odometer_reading();
    let odo_error = ((odo.x - st.pose.x).powi(2) + (odo.y - st.pose.y).powi(2)).sqrt();
    let _ = writeln!(
        text,
        "scenario  {} (physics {}, dt {} s, seed {}, brain {})",
        file.display(),
        c.physics.name(),
        c.dt,
        c.seed,
        c.brain.kind()
    );
    let ending = if s.terminated_by_collision {
        format!("ended by a collision at step {}", s.steps)
    } else if s.collided {
        "touched a wall".to_string()
    } else {
        "no collision".to_string()
    };
    let _ = writeln!(
        text,
        "steps     {} of {} ({:.2} s simulated), {ending}",
        s.steps,
        c.steps,
        world.time()
    );
    let _ = writeln!(
        text,
        "final     x {:.4} m, y {:.4} m, heading {:.4} rad, V {:.4} m/s, phi-dot {:.4} rad/s",
        st.pose.x, st.pose.y, st.pose.heading, st.v, st.phidot
    );
    let _ = writeln!(
        text,
        "path      {:.4} m travelled; the odometer, read before the last move, estimates ({:.4}, {:.4}) ({:.2e} m from the final pose)",
        s.distance, odo.x, odo.y, odo_error
    );
    let _ = writeln!(
        text,
        "wall time {:.3} ms ({:.3e} robot-steps/s)",
        elapsed * 1e3,
        s.steps as f64 / elapsed.max(1e-9)
    );
    text
}
