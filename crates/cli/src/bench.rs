//! `ares bench`: robot-steps per second on one core for the fixed workloads.

use crate::Failure;
use crate::output::write_stdout;
use ares_sim::World;
use ares_sim::benchmark::{Coverage, Workload, evaluate_all};
use clap::Args;
use std::time::Instant;

/// Side of the cells counted as visited (m).
const COVERAGE_CELL: f64 = 0.05;

/// Arguments of `ares bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Which workload: arsim-default, epuck, epuck-noise or all.
    #[arg(long, default_value = "all")]
    workload: String,
    /// Evaluations (start poses) per repeat.
    #[arg(long, default_value_t = 200)]
    evaluations: usize,
    /// Steps per evaluation.
    #[arg(long, default_value_t = 1000)]
    steps: u64,
    /// Timed repeats of the whole loop; the median is reported.
    #[arg(long, default_value_t = 5)]
    repeats: usize,
}

/// Runs `ares bench`.
pub fn run(args: &BenchArgs) -> Result<(), Failure> {
    let workloads: Vec<Workload> = if args.workload == "all" {
        Workload::ALL.to_vec()
    } else {
        vec![Workload::from_name(&args.workload).ok_or_else(|| {
            Failure::bad_input(format!(
                "--workload {}: unknown workload; allowed are arsim-default, epuck, epuck-noise, all",
                args.workload
            ))
        })?]
    };
    if args.evaluations == 0 || args.steps == 0 || args.repeats == 0 {
        return Err(Failure::bad_input(
            "--evaluations, --steps and --repeats must each be at least 1",
        ));
    }
    write_stdout(&format!(
        "one core, {} evaluations of {} steps per repeat, {} repeats (median, min, max)\n",
        args.evaluations, args.steps, args.repeats
    ))?;
    for w in workloads {
        let config = w.world_config();
        let poses = w.start_poses(args.evaluations, 2026);
        let mut world = World::new(&config, &Default::default());
        let mut brain = w.brain();
        // The warm-up also measures the work: how much of the arena the robots cover.
        let mut cells = Coverage::new(&config, COVERAGE_CELL);
        let work = evaluate_all(&mut world, &mut brain, &poses, args.steps, Some(&mut cells));
        let mut rates = Vec::with_capacity(args.repeats);
        for _ in 0..args.repeats {
            let started = Instant::now();
            let totals = evaluate_all(&mut world, &mut brain, &poses, args.steps, None);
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
