//! Robot-steps per second for the fixed workloads (the same loops as `ares bench`): each
//! iteration runs 1000-step evaluations from 20 start poses, resetting the world in between,
//! one world after another and, as `ares bench` does, 8 worlds stepped together in a batch.

use ares_sim::benchmark::{Workload, evaluate_all, evaluate_batched};
use ares_sim::{World, WorldBatch};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn workloads(c: &mut Criterion) {
    let mut group = c.benchmark_group("evaluations");
    for w in Workload::ALL {
        let poses = w.start_poses(20, 2026);
        let mut world = World::new(&w.world_config(), &Default::default());
        let mut brain = w.brain();
        let steps = evaluate_all(&mut world, &mut brain, &poses, 1000, None).steps;
        group.throughput(Throughput::Elements(steps));
        group.bench_function(w.name(), |b| {
            b.iter(|| {
                black_box(evaluate_all(
                    &mut world,
                    &mut brain,
                    black_box(&poses),
                    1000,
                    None,
                ))
            })
        });
        let mut batch = WorldBatch::new(vec![world.clone(); 8]);
        let mut brains = vec![w.brain(); 8];
        group.bench_function(format!("{}-batch-8", w.name()), |b| {
            b.iter(|| {
                black_box(evaluate_batched(
                    &mut batch,
                    &mut brains,
                    black_box(&poses),
                    1000,
                    None,
                ))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, workloads);
criterion_main!(benches);
