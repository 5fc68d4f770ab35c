//! Each quality-diversity optimiser and novelty search on a toy problem through the
//! [`MpiEvaluator`], to check that a run over MPI ranks gives the bits of a single process:
//!
//! ```text
//! cargo build --release -p ares-mpi --features mpi --example qd_ranks
//! target/release/examples/qd_ranks > one.txt
//! mpirun --allow-run-as-root --oversubscribe -n 3 target/release/examples/qd_ranks > three.txt
//! diff one.txt three.txt
//! ```
//!
//! Rank 0 prints one line per optimiser: its kind, the archive's size and QD-score, and a
//! digest of the final state's every bit. The fitness splits into three parts (a task's
//! trials), so the parts of one evaluation, each with its descriptor, spread over the ranks.

use ares_evo::{
    AnyOptimizer, Budget, DescriptorSpace, EvalContext, Executor, FitnessFunction, Optimizer,
    OptimizerConfig,
};
use ares_mpi::{Job, MpiEvaluator, digest};

/// Sphere fitness; descriptor: the first two genes, shifted by the part (combined: the mean).
struct Toy;

impl FitnessFunction for Toy {
    fn evaluate(&self, genome: &[f64], ctx: &EvalContext) -> f64 {
        let parts: Vec<f64> = (0..3).map(|p| self.evaluate_part(genome, ctx, p)).collect();
        self.combine_parts(ctx, &parts)
    }
    fn parts(&self, _: &EvalContext) -> u64 {
        3
    }
    fn evaluate_part(&self, genome: &[f64], _: &EvalContext, part: u64) -> f64 {
        -genome.iter().map(|x| x * x).sum::<f64>() - 0.01 * part as f64
    }
    fn combine_parts(&self, _: &EvalContext, values: &[f64]) -> f64 {
        values.iter().sum::<f64>() / values.len() as f64
    }
    fn descriptor_space(&self) -> DescriptorSpace {
        DescriptorSpace::new(vec!["x".into(), "y".into()], vec![(-1.0, 1.0); 2])
    }
    fn evaluate_part_described(
        &self,
        genome: &[f64],
        ctx: &EvalContext,
        part: u64,
    ) -> (f64, Vec<f64>) {
        let shift = 0.01 * part as f64;
        (
            self.evaluate_part(genome, ctx, part),
            vec![genome[0] + shift, genome[1] - shift],
        )
    }
}

fn main() {
    let job = Job::start().expect("MPI starts once");
    let evaluator = MpiEvaluator::new(1, env!("CARGO_PKG_VERSION")).expect("the ranks agree");
    let configs = [
        r#"{"kind": "map-elites", "cells": 8, "batch": 20, "initial": 30}"#,
        r#"{"kind": "cvt-map-elites", "centroids": 30, "samples": 1000, "batch": 20, "initial": 30}"#,
        r#"{"kind": "cma-me", "cells": 8, "emitters": 3, "batch": 8}"#,
        r#"{"kind": "novelty-search", "population": 20, "k": 5}"#,
    ];
    for json in configs {
        let config: OptimizerConfig = serde_json::from_str(json).expect("a config");
        let o =
            AnyOptimizer::new_described(&config, vec![(-1.0, 1.0); 4], &Toy.descriptor_space(), 3)
                .expect("an optimiser");
        let run = Executor::new(&o, &Toy, &evaluator, 3);
        let budget = Budget {
            generations: 12,
            evaluations: 0,
            cost: 0,
        };
        let done = run
            .run(run.initial_state(), budget, &mut [])
            .expect("a run");
        let view = o.archive(&done.optimizer).expect("an archive");
        let state = format!("{:?} {:?}", done.optimizer, done.progress.champion);
        if job.rank() == 0 {
            println!(
                "{} elites {} qd_score {:?} state {:016x}",
                config.kind(),
                view.len(),
                view.qd_score(-10.0),
                digest(state.as_bytes())
            );
        }
    }
}
