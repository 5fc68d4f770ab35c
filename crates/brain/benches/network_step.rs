//! One step of the networks evolution evolves, with the genes and inputs fixed: the main job's
//! feedforward 4-4-2 (`experiments/obstacle-avoidance.toml`), a wider 8-8-2 as for the
//! e-puck's eight IR sensors, an Elman network of the same shape, and a CTRNN of 8 neurons.
//! The inputs change every step, as a robot's readings do.

use ares_brain::{NetworkKind, NetworkSpec};
use ares_sim::Brain;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

/// Steps per measured iteration.
const STEPS: usize = 1000;

fn spec(kind: NetworkKind, inputs: usize, hidden: usize) -> NetworkSpec {
    NetworkSpec {
        kind,
        inputs,
        hidden: vec![hidden],
        ..NetworkSpec::default()
    }
}

fn steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("network_step");
    group.throughput(Throughput::Elements(STEPS as u64));
    let cases = [
        ("feedforward-4-4-2", spec(NetworkKind::Feedforward, 4, 4)),
        ("feedforward-8-8-2", spec(NetworkKind::Feedforward, 8, 8)),
        ("elman-8-8-2", spec(NetworkKind::Recurrent, 8, 8)),
        ("ctrnn-8", spec(NetworkKind::Ctrnn, 8, 8)),
    ];
    for (name, spec) in cases {
        // Each gene spread over the middle four fifths of its own bounds.
        let genome: Vec<f64> = spec
            .bounds()
            .iter()
            .enumerate()
            .map(|(i, &(low, high))| low + (high - low) * (0.5 + 0.4 * ((i as f64) * 0.77).sin()))
            .collect();
        let mut network = spec.decode(&genome).expect("genes within their bounds");
        let readings: Vec<Vec<f64>> = (0..STEPS)
            .map(|t| {
                (0..spec.inputs)
                    .map(|k| (((t * 7 + k * 3) as f64) * 0.013).sin().abs())
                    .collect()
            })
            .collect();
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut sum = 0.0;
                for x in &readings {
                    let [l, r] = network.step(black_box(x), 0.01);
                    sum += l - r;
                }
                sum
            })
        });
    }
    group.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
