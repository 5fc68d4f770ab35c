//! The search algorithms behind [`Optimizer`](crate::Optimizer) other than the genetic
//! algorithm.

pub mod openai_es;

#[cfg(test)]
pub(crate) mod test_loop;

use crate::EvoError;

/// Refuses unusable gene bounds: none at all, or a bound that is not finite, has `lo > hi` or
/// an infinite width.
pub(crate) fn check_bounds(bounds: &[(f64, f64)]) -> Result<(), EvoError> {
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
