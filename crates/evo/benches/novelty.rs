//! The k-nearest search of novelty search as its archive grows: one query (k = 15) in a k-d
//! tree of 10^5 behaviours (2 dimensions, a final position; 10, a sampled trajectory), the
//! tree's construction, and a generation's novelty (100 behaviours against an archive of
//! 10^5, tree included), beside a brute-force query for scale.
//!
//! ```sh
//! cargo bench -p ares-evo --bench novelty
//! ```

use ares_evo::kdtree::{KdTree, distance2};
use ares_evo::novelty_scores;
use ares_rng::{Purpose, RngKey};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::RngExt;
use std::hint::black_box;

const ARCHIVE: usize = 100_000;
const K: usize = 15;

fn points(n: usize, dim: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = RngKey::from_seed(seed).stream(Purpose::Sampling);
    (0..n)
        .map(|_| (0..dim).map(|_| rng.random::<f64>()).collect())
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("novelty");
    for dim in [2, 10] {
        let archive = points(ARCHIVE, dim, 1);
        let queries = points(1000, dim, 2);
        let tree = KdTree::new(dim, &archive);
        let mut i = 0;
        group.bench_function(BenchmarkId::new("query_k15_in_1e5", dim), |b| {
            b.iter(|| {
                i = (i + 1) % queries.len();
                black_box(tree.nearest(&queries[i], K))
            })
        });
        group.bench_function(BenchmarkId::new("brute_force_query_in_1e5", dim), |b| {
            b.iter(|| {
                i = (i + 1) % queries.len();
                let mut d: Vec<f64> = archive.iter().map(|p| distance2(&queries[i], p)).collect();
                d.select_nth_unstable_by(K, f64::total_cmp);
                black_box(d[K])
            })
        });
        group.sample_size(10);
        group.bench_function(BenchmarkId::new("build_tree_1e5", dim), |b| {
            b.iter(|| black_box(KdTree::new(dim, &archive)))
        });
        let population = points(100, dim, 3);
        group.bench_function(BenchmarkId::new("generation_100_vs_1e5", dim), |b| {
            b.iter(|| black_box(novelty_scores(&population, &archive, K)))
        });
        group.sample_size(100);
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
