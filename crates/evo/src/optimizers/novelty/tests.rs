use super::*;
use proptest::prelude::*;

/// Novelty by brute force: every distance to the others, sorted, the `k` smallest averaged.
fn brute(population: &[Vec<f64>], archive: &[Vec<f64>], k: usize) -> Vec<f64> {
    population
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let mut d: Vec<f64> = population
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, o)| o)
                .chain(archive)
                .map(|o| crate::kdtree::distance2(b, o).sqrt())
                .collect();
            d.sort_by(f64::total_cmp);
            d.truncate(k);
            if d.is_empty() {
                0.0
            } else {
                d.iter().sum::<f64>() / d.len() as f64
            }
        })
        .collect()
}

proptest! {
    #[test]
    fn novelty_is_the_brute_force_k_nearest_mean(
        population in prop::collection::vec(prop::collection::vec(0.0f64..1.0, 2), 1..40),
        archive in prop::collection::vec(prop::collection::vec(0.0f64..1.0, 2), 0..120),
        duplicates in 0usize..5,
        k in 1usize..20,
    ) {
        // Duplicated behaviours (distance 0) are the hard case for excluding oneself.
        let mut population = population;
        for d in 0..duplicates.min(population.len()) {
            let copy = population[d].clone();
            population.push(copy);
        }
        let fast = novelty_scores(&population, &archive, k);
        let slow = brute(&population, &archive, k);
        prop_assert_eq!(fast.len(), slow.len());
        for (a, b) in fast.iter().zip(&slow) {
            prop_assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{} vs {}", a, b);
        }
    }
}

#[test]
fn novelty_of_known_points() {
    let population = vec![vec![0.0, 0.0], vec![3.0, 4.0], vec![0.0, 0.0]];
    // Point 0: the others are at 0 and 5; k = 1 takes 0, k = 2 the mean 2.5.
    assert_eq!(novelty_scores(&population, &[], 1), vec![0.0, 5.0, 0.0]);
    assert_eq!(novelty_scores(&population, &[], 2), vec![2.5, 5.0, 2.5]);
    assert_eq!(
        novelty_scores(&population, &[vec![3.0, 0.0]], 1),
        vec![0.0, 4.0, 0.0]
    );
    assert_eq!(novelty_scores(&[vec![1.0]], &[], 3), vec![0.0]);
}
