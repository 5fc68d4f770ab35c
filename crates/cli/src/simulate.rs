//! `ares simulate`: run one scenario file.

use crate::Failure;
use crate::io_paths::IoPaths;
use crate::output::write_stdout;
use crate::staging::Staging;
use crate::trace::{TraceOutputs, TraceSink};
use anyhow::Context;
use ares_sim::export::json::RECORD_SLOT;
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
    pub(crate) scenario: PathBuf,
    /// Outputs.
    #[command(flatten)]
    pub(crate) outputs: TraceOutputs,
}

#[derive(Serialize)]
pub(crate) struct SummaryJson {
    steps: u64,
    collided: bool,
    terminated_by_collision: bool,
    distance: f64,
    final_pose: ares_sim::Pose,
    final_odometer: ares_sim::Pose,
    /// Where the record goes ([`RECORD_SLOT`], replaced as the document is written).
    record: &'static str,
}

/// The JSON output's document: `S` is the summary of a lone robot's run or of a team's.
#[derive(Serialize)]
pub(crate) struct RunJson<'a, S> {
    pub(crate) ares_version: &'static str,
    pub(crate) scenario_file: String,
    pub(crate) scenario: &'a ares_sim::ScenarioConfig,
    pub(crate) summary: S,
}

/// Runs `ares simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), Failure> {
    let scenario = Scenario::load(&args.scenario).map_err(Failure::bad_input)?;
    args.outputs.check()?;
    let mut paths = IoPaths::new();
    paths.input("the scenario file", &args.scenario);
    args.outputs.declare(&mut paths);
    paths.check()?;
    if scenario.is_team() {
        return crate::simulate_team::run(args, &scenario);
    }
    let steps = scenario.config.steps;
    let mut world = scenario.world();
    let mut brain = scenario.brain();
    if !args.outputs.any() {
        let started = Instant::now();
        let summary = ares_sim::run(&mut world, &mut brain, steps, None);
        let elapsed = started.elapsed().as_secs_f64();
        return write_stdout(&summary_text(
            &args.scenario,
            &scenario,
            &world,
            &summary,
            elapsed,
        ));
    }
    let mut staging = Staging::new();
    let record = MotionRecord::new(&world, 1);
    let sink = TraceSink::open(&args.outputs, &mut staging, &world, record.columns())?;
    let mut record = record.streaming_to(Box::new(sink));
    let summary = ares_sim::run(&mut world, &mut brain, steps, Some(&mut record));
    let sink = record
        .into_sink::<TraceSink>()
        .context("the motion record lost its outputs")?;
    sink.finish(std::slice::from_ref(&world), &mut staging, || {
        let doc = RunJson {
            ares_version: env!("CARGO_PKG_VERSION"),
            scenario_file: args.scenario.display().to_string(),
            scenario: &scenario.config,
            summary: summary_json(&world, &summary),
        };
        let text = serde_json::to_string_pretty(&doc).context("encoding the JSON output")?;
        Ok(text + "\n")
    })?;
    staging.commit()
}

pub(crate) fn summary_json(world: &World, s: &RunSummary) -> SummaryJson {
    SummaryJson {
        steps: s.steps,
        collided: s.collided,
        terminated_by_collision: s.terminated_by_collision,
        distance: s.distance,
        final_pose: world.state().pose,
        final_odometer: world.odometer_reading(),
        record: RECORD_SLOT,
    }
}

pub(crate) fn summary_text(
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
