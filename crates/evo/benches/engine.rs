//! Engine overhead: what the executor and each optimiser cost per evaluation, with a fitness
//! function that costs next to nothing (the sum of the genes), at population 1000 and 30
//! genes (the shipped obstacle-avoidance network's size). Divide a generation's time by 1000
//! for the cost per evaluation.
//!
//! ```sh
//! cargo bench -p ares-evo --bench engine
//! ```

use ares_evo::{
    AnyOptimizer, Budget, CmaesParams, EvalContext, Executor, GaParams, OpenAiEsParams,
    OptimizerConfig, SerialEvaluator,
};
use criterion::{Criterion, criterion_group, criterion_main};

const POPULATION: usize = 1000;
const GENES: usize = 30;
const GENERATIONS: u64 = 5;

fn configs() -> Vec<OptimizerConfig> {
    vec![
        OptimizerConfig::Ga(GaParams {
            population: POPULATION,
            ..GaParams::default()
        }),
        OptimizerConfig::Cmaes(CmaesParams {
            population: Some(POPULATION),
            ..CmaesParams::default()
        }),
        OptimizerConfig::SepCmaes(CmaesParams {
            population: Some(POPULATION),
            ..CmaesParams::default()
        }),
        OptimizerConfig::OpenaiEs(OpenAiEsParams {
            population: POPULATION,
            ..OpenAiEsParams::default()
        }),
    ]
}

fn engine(c: &mut Criterion) {
    let fitness = |g: &[f64], _: &EvalContext| g.iter().sum::<f64>();
    let mut group = c.benchmark_group("engine-5-generations-of-1000");
    group.sample_size(10);
    for config in configs() {
        let optimizer = AnyOptimizer::new(&config, vec![(-5.0, 5.0); GENES], 1).unwrap();
        let run = Executor::new(&optimizer, &fitness, &SerialEvaluator, 1);
        let budget = Budget {
            generations: GENERATIONS,
            evaluations: 0,
            cost: 0,
        };
        group.bench_function(config.kind(), |b| {
            b.iter(|| run.run(run.initial_state(), budget, &mut []).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, engine);
criterion_main!(benches);
