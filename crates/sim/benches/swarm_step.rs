//! Robot-steps per second for the swarm workloads (the same loops as `ares bench --workload
//! swarm-10` and `swarm-100`): each iteration runs one evaluation of the workload's length from
//! the jittered grid start, the team reset before it.

use ares_sim::swarm_benchmark::{SwarmWorkload, evaluate_swarm};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn swarms(c: &mut Criterion) {
    let mut group = c.benchmark_group("swarm evaluations");
    group.sample_size(10);
    for w in SwarmWorkload::ALL {
        let starts = w.all_start_poses(2026, 1);
        let mut team = w.swarm(&starts[0]);
        let mut brains = w.brains();
        group.throughput(Throughput::Elements(w.steps() * w.robots() as u64));
        group.bench_function(w.name(), |b| {
            b.iter(|| {
                black_box(evaluate_swarm(
                    &mut team,
                    &mut brains,
                    black_box(&starts),
                    w.steps(),
                ))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, swarms);
criterion_main!(benches);
