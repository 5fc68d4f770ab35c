//! The portable functions of `ares_sim::math` against the C library's, over 1024 arguments
//! spread as a network's net inputs (tanh, exp) and a robot's headings (sine and cosine) are.

use ares_sim::math;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn functions(c: &mut Criterion) {
    let net_inputs: Vec<f64> = (0..1024)
        .map(|i| ((i as f64) * 0.618).sin() * 6.0)
        .collect();
    let headings: Vec<f64> = (0..1024)
        .map(|i| ((i as f64) * 0.377).sin() * std::f64::consts::PI)
        .collect();
    let mut group = c.benchmark_group("math");
    group.throughput(Throughput::Elements(1024));
    let mut case = |name: &str, xs: &[f64], f: &dyn Fn(&[f64]) -> f64| {
        group.bench_function(name, |b| b.iter(|| f(black_box(xs))));
    };
    // Each function inlined into its own loop, as in the step.
    case("tanh/ares", &net_inputs, &|xs| {
        xs.iter().map(|&x| math::tanh(x)).sum()
    });
    case("tanh/libc", &net_inputs, &|xs| {
        xs.iter().map(|&x| x.tanh()).sum()
    });
    case("exp/ares", &net_inputs, &|xs| {
        xs.iter().map(|&x| math::exp(x)).sum()
    });
    case("exp/libc", &net_inputs, &|xs| {
        xs.iter().map(|&x| x.exp()).sum()
    });
    let sc = |(s, c): (f64, f64)| s + c;
    case("sin_cos/ares", &headings, &|xs| {
        xs.iter().map(|&x| sc(math::sin_cos(x))).sum()
    });
    case("sin_cos/libc", &headings, &|xs| {
        xs.iter().map(|&x| sc(x.sin_cos())).sum()
    });
    group.finish();
}

criterion_group!(benches, functions);
criterion_main!(benches);
