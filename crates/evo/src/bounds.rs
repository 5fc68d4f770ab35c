//! Checks of gene bounds and of genomes against them, shared by every optimiser.

use crate::EvoError;

/// Refuses unusable bounds: none at all, or one that is not finite, has `lo > hi` or an
/// infinite width.
pub fn check_bounds(bounds: &[(f64, f64)]) -> Result<(), EvoError> {
    if bounds.is_empty() {
        return Err(EvoError::InvalidBounds(
            "genome bounds: a genome needs at least one gene".into(),
        ));
    }
    for (i, &(lo, hi)) in bounds.iter().enumerate() {
        if !(lo.is_finite() && hi.is_finite() && lo <= hi && (hi - lo).is_finite()) {
            return Err(EvoError::InvalidBounds(format!(
                "bounds of gene {i} = ({lo}, {hi}): must be finite numbers with lo <= hi \
                 and a finite width hi - lo"
            )));
        }
    }
    Ok(())
}

/// Why `genomes` do not fit `bounds` (length, non-finite or out-of-bounds genes), if they do
/// not.
pub fn check_genomes(genomes: &[Vec<f64>], bounds: &[(f64, f64)]) -> Result<(), String> {
    for (i, genome) in genomes.iter().enumerate() {
        if genome.len() != bounds.len() {
            return Err(format!(
                "genome {i} has {} genes, the bounds give {}",
                genome.len(),
                bounds.len()
            ));
        }
        for (j, (&x, &(lo, hi))) in genome.iter().zip(bounds).enumerate() {
            if !(lo <= x && x <= hi) {
                return Err(format!(
                    "gene {j} of genome {i} is {x}, outside its bounds [{lo}, {hi}]"
                ));
            }
        }
    }
    Ok(())
}
