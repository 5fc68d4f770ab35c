//! Crossover: one child from two parents.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::Crossover;

/// The child of `a` and `b` under `kind`. Draws: single-point — one cut point in
/// `1..len` (none for a genome of one gene, which is copied from `a`); uniform — one draw per
/// gene, taking `b`'s gene when it is below 1/2.
pub(crate) fn crossover(kind: Crossover, a: &[f64], b: &[f64], rng: &mut ChaCha8Rng) -> Vec<f64> {
    match kind {
        Crossover::SinglePoint => {
            if a.len() < 2 {
                return a.to_vec();
            }
            let cut = rng.random_range(1..a.len());
            a[..cut].iter().chain(&b[cut..]).copied().collect()
        }
        Crossover::Uniform => a
            .iter()
            .zip(b)
            .map(|(&x, &y)| if rng.random::<f64>() < 0.5 { y } else { x })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ares_rng::{Purpose, RngKey};

    #[test]
    fn single_point_takes_a_prefix_of_a_and_a_suffix_of_b() {
        let a = [1.0; 6];
        let b = [2.0; 6];
        let mut cuts = [0u32; 6];
        for i in 0..600 {
            let mut rng = RngKey::individual(1, 0, i as u64).stream(Purpose::Breeding);
            let c = crossover(Crossover::SinglePoint, &a, &b, &mut rng);
            let cut = c.iter().position(|&x| x == 2.0).unwrap();
            assert!(c[..cut].iter().all(|&x| x == 1.0) && c[cut..].iter().all(|&x| x == 2.0));
            cuts[cut] += 1;
        }
        // The cut is never 0 (a copy of b) and covers 1..6 evenly.
        assert_eq!(cuts[0], 0);
        assert!(cuts[1..].iter().all(|&n| n > 80), "{cuts:?}");
    }

    #[test]
    fn uniform_mixes_genes_from_both() {
        let a: Vec<f64> = (0..1000).map(f64::from).collect();
        let b: Vec<f64> = (0..1000).map(|i| -f64::from(i) - 1.0).collect();
        let mut rng = RngKey::from_seed(3).stream(Purpose::Breeding);
        let c = crossover(Crossover::Uniform, &a, &b, &mut rng);
        let from_b = c.iter().zip(&b).filter(|(x, y)| x == y).count();
        assert!(
            c.iter()
                .zip(a.iter().zip(&b))
                .all(|(x, (p, q))| x == p || x == q)
        );
        assert!((430..=570).contains(&from_b), "{from_b}");
    }

    #[test]
    fn a_single_gene_is_copied() {
        let mut rng = RngKey::from_seed(3).stream(Purpose::Breeding);
        assert_eq!(
            crossover(Crossover::SinglePoint, &[4.0], &[5.0], &mut rng),
            vec![4.0]
        );
    }
}
