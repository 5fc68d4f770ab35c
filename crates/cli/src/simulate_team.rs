//! `ares simulate` on a scenario with a `[team]`: the robots run together in one
//! [`ares_sim::Swarm`], and the outputs carry every robot.
//!
//! A team of one writes exactly what the same robot alone writes (the same CSV, JSON summary
//! and drawing, with no robot column), as a team of one steps exactly as a lone robot; a team
//! of two or more writes the team layout of [`TraceSink::open_team`].

use crate::Failure;
use crate::output::write_stdout;
use crate::simulate::{RunJson, SimulateArgs, summary_json, summary_text};
use crate::staging::Staging;
use crate::team_rows::TeamRecords;
use crate::trace::TraceSink;
use anyhow::Context;
use ares_sim::export::json::RECORD_SLOT;
use ares_sim::{MotionRecord, Pose, RunSummary, Scenario, Swarm, TeamSummary, World, run_team};
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;
use std::time::Instant;

/// The most robots the text summary lists one by one (the JSON lists all).
const LISTED: usize = 20;

/// The JSON summary of a team's run.
#[derive(Serialize)]
struct TeamSummaryJson {
    steps: u64,
    /// Whether the run ended early because every robot had halted.
    terminated_by_collision: bool,
    /// Pairs of bodies touching after a step, summed over the steps.
    robot_contacts: u64,
    /// Path length summed over the robots (m).
    distance: f64,
    /// Collision steps summed over the robots.
    collisions: u64,
    robots: Vec<RobotJson>,
    /// Where the record goes ([`RECORD_SLOT`], replaced as the document is written).
    record: &'static str,
}

/// One robot's part of a team's JSON summary.
#[derive(Serialize)]
struct RobotJson {
    robot: usize,
    distance: f64,
    collisions: u64,
    final_pose: Pose,
    final_odometer: Pose,
}

/// Runs `ares simulate` on the team `scenario` (its paths already checked).
pub fn run(args: &SimulateArgs, scenario: &Scenario) -> Result<(), Failure> {
    let steps = scenario.config.steps;
    let mut swarm = scenario.swarm();
    let mut brains = scenario.brains();
    if !args.outputs.any() {
        let started = Instant::now();
        let summary = run_team(&mut swarm, &mut brains, steps, None);
        let elapsed = started.elapsed().as_secs_f64();
        return write_stdout(&text(&args.scenario, scenario, &swarm, &summary, elapsed));
    }
    let mut staging = Staging::new();
    let robots = swarm.robots();
    let columns = MotionRecord::new(&robots[0], 1).columns().to_vec();
    let lone = swarm.len() == 1;
    let (summary, sink) = if lone {
        let sink = TraceSink::open(&args.outputs, &mut staging, &robots[0], &columns)?;
        let mut records = [MotionRecord::new(&robots[0], 1).streaming_to(Box::new(sink))];
        let summary = run_team(&mut swarm, &mut brains, steps, Some(&mut records));
        let [record] = records;
        let sink = record
            .into_sink::<TraceSink>()
            .context("the motion record lost its outputs")?;
        (summary, *sink)
    } else {
        let sink = TraceSink::open_team(&args.outputs, &mut staging, robots, &columns)?;
        let records = robots.iter().map(|w| MotionRecord::new(w, 1)).collect();
        let mut team = TeamRecords::new(records, sink);
        let summary = run_team(&mut swarm, &mut brains, steps, Some(team.records()));
        (summary, team.into_trace()?)
    };
    let robots = swarm.robots();
    sink.finish(robots, &mut staging, || {
        let (scenario_file, config) = (args.scenario.display().to_string(), &scenario.config);
        let text = if lone {
            serde_json::to_string_pretty(&RunJson {
                ares_version: env!("CARGO_PKG_VERSION"),
                scenario_file,
                scenario: config,
                summary: summary_json(&robots[0], &as_lone(&summary)),
            })
        } else {
            serde_json::to_string_pretty(&RunJson {
                ares_version: env!("CARGO_PKG_VERSION"),
                scenario_file,
                scenario: config,
                summary: team_json(robots, &summary),
            })
        };
        Ok(text.context("encoding the JSON output")? + "\n")
    })?;
    staging.commit()
}

/// A team of one's summary as the lone robot's.
fn as_lone(s: &TeamSummary) -> RunSummary {
    RunSummary {
        steps: s.steps,
        collided: s.collisions() > 0,
        terminated_by_collision: s.terminated_by_collision,
        distance: s.robots[0].distance,
    }
}

fn team_json(robots: &[World], s: &TeamSummary) -> TeamSummaryJson {
    TeamSummaryJson {
        steps: s.steps,
        terminated_by_collision: s.terminated_by_collision,
        robot_contacts: s.robot_contacts,
        distance: s.distance(),
        collisions: s.collisions(),
        robots: robots
            .iter()
            .zip(&s.robots)
            .enumerate()
            .map(|(robot, (w, t))| RobotJson {
                robot,
                distance: t.distance,
                collisions: t.collisions,
                final_pose: w.state().pose,
                final_odometer: w.odometer_reading(),
            })
            .collect(),
        record: RECORD_SLOT,
    }
}

/// The text summary: a team of one's is the lone robot's; a team's gives the team's totals,
/// then each robot's final pose, path length and collisions.
fn text(file: &Path, scenario: &Scenario, swarm: &Swarm, s: &TeamSummary, elapsed: f64) -> String {
    let robots = swarm.robots();
    if robots.len() == 1 {
        return summary_text(file, scenario, &robots[0], &as_lone(s), elapsed);
    }
    let c = &scenario.config;
    let n = robots.len();
    let mut text = String::new();
    let _ = writeln!(
        text,
        "scenario  {} (physics {}, dt {} s, seed {}, brain {}, team of {n} robots)",
        file.display(),
        c.physics.name(),
        c.dt,
        c.seed,
        c.brain.kind()
    );
    let ending = if s.terminated_by_collision {
        format!("ended at step {} when every robot had collided", s.steps)
    } else if s.collisions() > 0 {
        format!("{} of {n} robots collided", s.robots_collided())
    } else {
        "no collision".to_string()
    };
    let _ = writeln!(
        text,
        "steps     {} of {} ({:.2} s simulated), {ending}",
        s.steps,
        c.steps,
        s.steps as f64 * c.dt
    );
    let _ = writeln!(
        text,
        "team      {:.4} m travelled in all, {} collision steps, {} robot-robot contacts (pairs touching after a step, summed over the steps)",
        s.distance(),
        s.collisions(),
        s.robot_contacts
    );
    for (i, (w, t)) in robots.iter().zip(&s.robots).enumerate().take(LISTED) {
        let p = w.state().pose;
        let _ = writeln!(
            text,
            "robot {i:<3} x {:.4} m, y {:.4} m, heading {:.4} rad; path {:.4} m, {} collision steps",
            p.x, p.y, p.heading, t.distance, t.collisions
        );
    }
    if n > LISTED {
        let _ = writeln!(
            text,
            "          ... and {} more robots (every one is in --json)",
            n - LISTED
        );
    }
    let _ = writeln!(
        text,
        "wall time {:.3} ms ({:.3e} robot-steps/s)",
        elapsed * 1e3,
        (s.steps * n as u64) as f64 / elapsed.max(1e-9)
    );
    text
}
