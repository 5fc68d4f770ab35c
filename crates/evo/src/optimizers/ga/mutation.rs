//! Mutation: creep (normal perturbation, clamped), multi-scale creep (the same at a
//! log-uniform width) or redraw (uniform within bounds).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::MutationKind;
use super::params::MULTI_SCALE_DECADES;

/// A gene drawn uniformly in `[lo, hi]` (one draw).
pub(crate) fn uniform_gene((lo, hi): (f64, f64), rng: &mut ChaCha8Rng) -> f64 {
    (lo + rng.random::<f64>() * (hi - lo)).clamp(lo, hi)
}

/// Mutates each gene of `genome` with probability `probability`. Draws, per gene in order: one
/// uniform for whether it mutates; if it does, one standard normal (creep), one uniform `u`
/// then one standard normal (multi-scale), or one uniform (redraw). Creep adds
/// `creep_width * (hi - lo)` times the normal and clamps to the bounds; multi-scale the same
/// with `creep_width * 10^(-3u)`.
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
            MutationKind::MultiScale => {
                let u: f64 = rng.random();
                let z: f64 = StandardNormal.sample(rng);
                let width = creep_width * 10f64.powf(-MULTI_SCALE_DECADES * u);
                (*gene + z * width * (hi - lo)).clamp(lo, hi)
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
            kind in 0usize..3,
        ) {
            let bounds: Vec<(f64, f64)> = genes.iter().map(|&(lo, span, _)| (lo, lo + span)).collect();
            let mut genome: Vec<f64> =
                genes.iter().map(|&(lo, span, t)| (lo + t * span).min(lo + span)).collect();
            let kind = [MutationKind::Creep, MutationKind::MultiScale, MutationKind::Redraw][kind];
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
        for kind in [
            MutationKind::Creep,
            MutationKind::MultiScale,
            MutationKind::Redraw,
        ] {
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
    fn multi_scale_widths_are_log_uniform_over_three_decades() {
        // Width 0.1 of a range of 2: standard deviations from 0.2 down to 0.0002, log-uniform.
        // Then P(|step| > 0.2) = 0.018 (0.32 for plain creep of width 0.1: |z| > 1),
        // P(|step| < 0.0002) = 0.11 (0.0008 for plain creep) and the median |step| is 0.0034
        // (0.13 for plain creep), computed from a million draws of the formula.
        let n = 30000;
        let bounds = vec![(-1.0, 1.0); n];
        let mut g = vec![0.0; n];
        mutate(
            MutationKind::MultiScale,
            &mut g,
            &bounds,
            1.0,
            0.1,
            &mut rng(4),
        );
        let share = |keep: &dyn Fn(f64) -> bool| {
            g.iter().filter(|x| keep(x.abs())).count() as f64 / n as f64
        };
        let large = share(&|x| x > 0.2);
        let tiny = share(&|x| x < 0.0002);
        let mut steps: Vec<f64> = g.iter().map(|x| x.abs()).collect();
        steps.sort_by(f64::total_cmp);
        let median = steps[n / 2];
        assert!((0.012..0.024).contains(&large), "{large}");
        assert!((0.09..0.13).contains(&tiny), "{tiny}");
        assert!((0.0028..0.0041).contains(&median), "{median}");
    }

    #[test]
    fn a_fixed_gene_stays_fixed() {
        let mut r = rng(3);
        assert_eq!(uniform_gene((2.5, 2.5), &mut r), 2.5);
        let mut g = vec![2.5];
        mutate(MutationKind::Creep, &mut g, &[(2.5, 2.5)], 1.0, 0.1, &mut r);
        mutate(
            MutationKind::MultiScale,
            &mut g,
            &[(2.5, 2.5)],
            1.0,
            0.1,
            &mut r,
        );
        assert_eq!(g, vec![2.5]);
    }
}
