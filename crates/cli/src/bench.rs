//! `ares bench`: robot-steps per second on one core for the fixed workloads.

use crate::Failure;
use crate::output::write_stdout;
use ares_sim::World;
use ares_sim::benchmark::{Workload, evaluate_all};
use clap::Args;
use std::time::Instant;

/// Arguments of `ares bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Which workload: arsim-default, epuck or all.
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
                "--workload {}: unknown workload; allowed are arsim-default, epuck, all",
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
        evaluate_all(&mut world, &mut brain, &poses, args.steps); // warm-up
        let mut rates = Vec::with_capacity(args.repeats);
        let mut totals = Default::default();
        for _ in 0..args.repeats {
            let started = Instant::now();
            totals = evaluate_all(&mut world, &mut brain, &poses, args.steps);
            rates.push(totals.steps as f64 / started.elapsed().as_secs_f64().max(1e-9));
        }
        rates.sort_by(f64::total_cmp);
        write_stdout(&format!(
            "{:<14} {:>6.3} M robot-steps/s  (min {:.3}, max {:.3}; {:.1} steps and {:.2} m per evaluation, {} of {} evaluations collided)\n",
            w.name(),
            rates[rates.len() / 2] / 1e6,
            rates[0] / 1e6,
            rates[rates.len() - 1] / 1e6,
            totals.steps as f64 / poses.len() as f64,
            totals.distance / poses.len() as f64,
            totals.collisions,
            poses.len()
        ))?;
    }
    Ok(())
}
