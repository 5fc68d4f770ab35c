//! The centroids of CVT-MAP-Elites: k-means (Lloyd's iterations) over a seeded uniform sample
//! of the descriptor's box.

use ares_rng::{Purpose, RngKey};
use rand::RngExt;

use crate::DescriptorSpace;
use crate::kdtree::KdTree;

/// `centroids` centroids of the descriptor space `space`, in its units: `samples` points drawn
/// uniformly in the box normalised to \[0, 1\] per dimension (point `i`'s coordinates from
/// `(seed, Initialisation, generation u64::MAX, individual i, trial 1)`), clustered by k-means
/// from the first `centroids` points, with at most `iterations` Lloyd iterations (each assigns
/// every sample to its nearest centroid, ties by lower index, and moves each centroid to the
/// mean of its samples, summed in sample order; a centroid without samples stays). A pure
/// function of its arguments.
pub fn kmeans_centroids(
    space: &DescriptorSpace,
    centroids: usize,
    samples: usize,
    iterations: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    let dim = space.dims().max(1);
    let samples = samples.max(centroids);
    let points: Vec<Vec<f64>> = (0..samples)
        .map(|i| {
            let key = RngKey {
                seed,
                generation: u64::MAX,
                individual: i as u64,
                trial: 1,
                robot: 0,
            };
            let mut rng = key.stream(Purpose::Initialisation);
            (0..dim).map(|_| rng.random::<f64>()).collect()
        })
        .collect();
    let mut centres: Vec<Vec<f64>> = points[..centroids].to_vec();
    let mut assignment = vec![usize::MAX; samples];
    for _ in 0..iterations {
        let tree = KdTree::new(dim, &centres);
        let mut changed = false;
        for (a, p) in assignment.iter_mut().zip(&points) {
            let c = tree.nearest(p, 1)[0].1;
            if *a != c {
                *a = c;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        let mut sums = vec![vec![0.0; dim]; centroids];
        let mut counts = vec![0usize; centroids];
        for (&a, p) in assignment.iter().zip(&points) {
            counts[a] += 1;
            for (s, x) in sums[a].iter_mut().zip(p) {
                *s += x;
            }
        }
        for ((c, s), &n) in centres.iter_mut().zip(&sums).zip(&counts) {
            if n > 0 {
                *c = s.iter().map(|s| s / n as f64).collect();
            }
        }
    }
    centres
        .iter()
        .map(|c| {
            c.iter()
                .zip(&space.bounds)
                .map(|(&u, &(lo, hi))| (lo + u * (hi - lo)).clamp(lo, hi))
                .collect()
        })
        .collect()
}
