//! `ares bench`: robot-steps per second on one core for the fixed workloads, the lone robot's
//! and the swarms'.

use crate::Failure;
use crate::output::write_stdout;
use ares_sim::benchmark::{Coverage, Workload, evaluate_batched};
use ares_sim::swarm_benchmark::{SwarmWorkload, evaluate_swarm};
use ares_sim::{World, WorldBatch};
use clap::Args;
use std::time::Instant;

/// Side of the cells counted as visited (m).
const COVERAGE_CELL: f64 = 0.05;

/// Arguments of `ares bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Which workload: arsim-default, epuck, epuck-noise, swarm-10, swarm-100 or all.
    #[arg(long, default_value = "all")]
    workload: String,
    /// Evaluations (start poses) per repeat [default: 200; for the swarms 10, as Enki's cases b
    /// and c].
    #[arg(long)]
    evaluations: Option<usize>,
    /// Steps per evaluation [default: 1000; for swarm-10 10000, as Enki's case b].
    #[arg(long)]
    steps: Option<u64>,
    /// Timed repeats of the whole loop; the median is reported.
    #[arg(long, default_value_t = 5)]
    repeats: usize,
    /// Worlds of the lone-robot workloads stepped together, stage by stage (1: one after
    /// another). Every figure but the speed is the same for any number.
    #[arg(long, default_value_t = BATCH_LANES)]
    lanes: usize,
}

/// Worlds stepped together unless told (see [`WorldBatch`]): enough for a core to overlap
/// their chains of dependent work, few enough that their state stays in the first-level cache.
/// The figures do not depend on it, only the speed.
const BATCH_LANES: usize = 8;
/// Evaluations per repeat of the lone-robot workloads unless told.
const EVALUATIONS: usize = 200;
/// Steps per evaluation of the lone-robot workloads unless told.
const STEPS: u64 = 1000;
/// Evaluations per repeat of the swarm workloads unless told (Enki's E for cases b and c).
const SWARM_EVALUATIONS: usize = 10;

/// Runs `ares bench`.
pub fn run(args: &BenchArgs) -> Result<(), Failure> {
    let (workloads, swarms): (Vec<Workload>, Vec<SwarmWorkload>) = if args.workload == "all" {
        (Workload::ALL.to_vec(), SwarmWorkload::ALL.to_vec())
    } else if let Some(w) = Workload::from_name(&args.workload) {
        (vec![w], Vec::new())
    } else if let Some(w) = SwarmWorkload::from_name(&args.workload) {
        (Vec::new(), vec![w])
    } else {
        return Err(Failure::bad_input(format!(
            "--workload {}: unknown workload; allowed are arsim-default, epuck, epuck-noise, swarm-10, swarm-100, all",
            args.workload
        )));
    };
    if args.evaluations == Some(0) || args.steps == Some(0) || args.repeats == 0 || args.lanes == 0
    {
        return Err(Failure::bad_input(
            "--evaluations, --steps, --repeats and --lanes must each be at least 1",
        ));
    }
    if !workloads.is_empty() {
        lone_robots(args, &workloads)?;
    }
    for w in swarms {
        swarm(args, w)?;
    }
    Ok(())
}

/// The lone-robot workloads, under one header.
fn lone_robots(args: &BenchArgs, workloads: &[Workload]) -> Result<(), Failure> {
    let evaluations = args.evaluations.unwrap_or(EVALUATIONS);
    let steps = args.steps.unwrap_or(STEPS);
    write_stdout(&format!(
        "one core, {} evaluations of {} steps per repeat, {} repeats (median, min, max)\n",
        evaluations, steps, args.repeats
    ))?;
    for &w in workloads {
        let config = w.world_config();
        let poses = w.start_poses(evaluations, 2026);
        let lanes = args.lanes.min(poses.len());
        let mut batch = WorldBatch::new(vec![World::new(&config, &Default::default()); lanes]);
        let mut brains = vec![w.brain(); lanes];
        // The warm-up also measures the work: how much of the arena the robots cover.
        let cells = Coverage::new(&config, COVERAGE_CELL);
        let work = evaluate_batched(&mut batch, &mut brains, &poses, steps, Some(&cells));
        let mut rates = Vec::with_capacity(args.repeats);
        for _ in 0..args.repeats {
            let started = Instant::now();
            let totals = evaluate_batched(&mut batch, &mut brains, &poses, steps, None);
            rates.push(totals.steps as f64 / started.elapsed().as_secs_f64().max(1e-9));
        }
        rates.sort_by(f64::total_cmp);
        let n = poses.len() as f64;
        write_stdout(&format!(
            "{:<14} {:>6.3} M robot-steps/s  (min {:.3}, max {:.3}; {:.1} steps and {:.2} m per evaluation, {:.1} cells of {} cm visited, a wall within reach {:.0}% of steps, {:.1} steps in contact, {} of {} evaluations touched a wall)\n",
            w.name(),
            rates[rates.len() / 2] / 1e6,
            rates[0] / 1e6,
            rates[rates.len() - 1] / 1e6,
            work.steps as f64 / n,
            work.distance / n,
            work.cells_visited as f64 / n,
            COVERAGE_CELL * 100.0,
            100.0 * work.sensing_steps as f64 / work.steps.max(1) as f64,
            work.contact_steps as f64 / n,
            work.collisions,
            poses.len()
        ))?;
    }
    Ok(())
}

/// One swarm workload, with a header of its own (its team size and evaluation length).
fn swarm(args: &BenchArgs, w: SwarmWorkload) -> Result<(), Failure> {
    let evaluations = args.evaluations.unwrap_or(SWARM_EVALUATIONS);
    let steps = args.steps.unwrap_or(w.steps());
    write_stdout(&format!(
        "one core, {} robots in a {} m arena, {} evaluations of {} steps per repeat, {} repeats (median, min, max)\n",
        w.robots(),
        w.side(),
        evaluations,
        steps,
        args.repeats
    ))?;
    let starts = w.all_start_poses(2026, evaluations);
    let mut team = w.swarm(&starts[0]);
    let mut brains = w.brains();
    // The warm-up also measures the work: how far the robots go and how often they touch.
    let work = evaluate_swarm(&mut team, &mut brains, &starts, steps);
    let mut rates = Vec::with_capacity(args.repeats);
    for _ in 0..args.repeats {
        let started = Instant::now();
        let totals = evaluate_swarm(&mut team, &mut brains, &starts, steps);
        rates.push(totals.robot_steps as f64 / started.elapsed().as_secs_f64().max(1e-9));
    }
    rates.sort_by(f64::total_cmp);
    write_stdout(&format!(
        "{:<14} {:>6.3} M robot-steps/s  (min {:.3}, max {:.3}; {} robot-steps per repeat, {:.2} m per robot per evaluation, {:.5} robot-robot contacts and {:.5} wall contacts per robot-step)\n",
        w.name(),
        rates[rates.len() / 2] / 1e6,
        rates[0] / 1e6,
        rates[rates.len() - 1] / 1e6,
        work.robot_steps,
        work.path_per_robot(w.robots()),
        work.robot_contact_rate(),
        work.wall_contact_rate(),
    ))?;
    Ok(())
}
