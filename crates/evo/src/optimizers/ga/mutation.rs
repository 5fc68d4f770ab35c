//! Mutation: creep (normal perturbation, clamped) or redraw (uniform within bounds).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::MutationKind;

/// A gene drawn uniformly in `[lo, hi]` (one draw).
pub(crate) fn uniform_gene((lo, hi): (f64, f64), rng: &mut ChaCha8Rng) -> f64 {
    (lo + rng.random::<f64>() * (hi - lo)).clamp(lo, hi)
}

/// Mutates each gene of `genome` with probability `probability`. Draws, per gene in order: one
/// uniform for whether it mutates; if it does, one standard normal (creep) or one uniform
/// (redraw). Creep adds `creep_width * (hi - lo)` times the normal and clamps to the bounds.
pub(crate) fn mutate(
    kind: MutationKind,
    genome: &mut [f64],
    bounds: &[(f64, f64)],
    probability: f64,
    creep_width: f64,
    rng: &mut ChaCha8Rng,
) {
    for (gene, &(lo, hi)) in genome.iter_mut().zip(bounds) {
        if rng.random::<f64>() >= probability {
            continue;
        }
        *gene = match kind {
            MutationKind::Creep => {
                let z: f64 = StandardNormal.sample(rng);
                (*gene + z * creep_width * (hi - lo)).clamp(lo, hi)
            }
            MutationKind::Redraw => uniform_gene((lo, hi), rng),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ares_rng::{Purpose, RngKey};
    use proptest::prelude::*;

    fn rng(seed: u64) -> ChaCha8Rng {
        RngKey::from_seed(seed).stream(Purpose::Breeding)
    }

    proptest! {
        #[test]
        fn creep_and_redraw_stay_within_bounds(
            seed in any::<u64>(),
            genes in proptest::collection::vec((-1e6f64..1e6, 0.0f64..1e6, 0.0f64..=1.0), 1..20),
            width in 1e-6f64..10.0,
            probability in 0.0f64..=1.0,
            redraw in any::<bool>(),
        ) {
            let bounds: Vec<(f64, f64)> = genes.iter().map(|&(lo, span, _)| (lo, lo + span)).collect();
            let mut genome: Vec<f64> =
                genes.iter().map(|&(lo, span, t)| (lo + t * span).min(lo + span)).collect();
            let kind = if redraw { MutationKind::Redraw } else { MutationKind::Creep };
            let mut r = rng(seed);
            for _ in 0..5 {
                mutate(kind, &mut genome, &bounds, probability, width, &mut r);
                for (x, &(lo, hi)) in genome.iter().zip(&bounds) {
                    prop_assert!(x.is_finite() && lo <= *x && *x <= hi, "{x} outside [{lo}, {hi}]");
                }
            }
        }
    }

    #[test]
    fn probability_zero_changes_nothing_and_one_changes_everything() {
        let bounds = vec![(-1.0, 1.0); 50];
        let original: Vec<f64> = (0..50).map(|i| f64::from(i) / 50.0 - 0.5).collect();
        for kind in [MutationKind::Creep, MutationKind::Redraw] {
            let mut g = original.clone();
            mutate(kind, &mut g, &bounds, 0.0, 0.1, &mut rng(1));
            assert_eq!(g, original);
            mutate(kind, &mut g, &bounds, 1.0, 0.1, &mut rng(1));
            assert!(g.iter().zip(&original).all(|(a, b)| a != b));
        }
    }

    #[test]
    fn creep_width_is_relative_to_the_bounds() {
        // Width 0.01 of a range of 200: standard deviation 2, far from the bounds.
        let bounds = vec![(-100.0, 100.0); 4000];
        let mut g = vec![0.0; 4000];
        mutate(MutationKind::Creep, &mut g, &bounds, 1.0, 0.01, &mut rng(2));
        let sd = (g.iter().map(|x| x * x).sum::<f64>() / 4000.0).sqrt();
        assert!((sd - 2.0).abs() < 0.1, "{sd}");
    }

    #[test]
    fn a_fixed_gene_stays_fixed() {
        let mut r = rng(3);
        assert_eq!(uniform_gene((2.5, 2.5), &mut r), 2.5);
        let mut g = vec![2.5];
        mutate(MutationKind::Creep, &mut g, &[(2.5, 2.5)], 1.0, 0.1, &mut r);
        assert_eq!(g, vec![2.5]);
    }
}
