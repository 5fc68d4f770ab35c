//! The eigendecomposition `C = B D^2 B^T` behind sampling, and the guard that keeps `C`
//! positive definite with a bounded condition number.

use nalgebra::{DMatrix, SymmetricEigen};

/// Above this condition number of `C` (ratio of its largest to its smallest eigenvalue) the
/// diagonal is loaded until the ratio is this (pycma's `maxcond` repair): rounding would
/// otherwise make small eigenvalues zero or negative. IPOP restarts before that (see
/// [`Termination::ConditionCov`](super::Termination::ConditionCov)).
pub(crate) const MAX_CONDITION: f64 = 1e14;

/// A decomposition: the basis `B` (row-major, column `k` the `k`-th eigenvector; empty for a
/// diagonal covariance), the scales `D` (square roots of the eigenvalues) and the condition
/// number of `C` as it was before any repair (infinite if an eigenvalue was not positive).
pub(crate) struct Decomposition {
    pub basis: Vec<f64>,
    pub scales: Vec<f64>,
    pub condition: f64,
}

/// Decomposes the full `n x n` row-major covariance, first made exactly symmetric (rounding
/// in the updates breaks symmetry by a few ulps); repairs `covariance` in place as described
/// at [`MAX_CONDITION`].
pub(crate) fn decompose_full(covariance: &mut [f64], n: usize) -> Decomposition {
    for i in 0..n {
        for j in 0..i {
            let mean = 0.5 * (covariance[i * n + j] + covariance[j * n + i]);
            covariance[i * n + j] = mean;
            covariance[j * n + i] = mean;
        }
    }
    let eigen = SymmetricEigen::new(DMatrix::from_row_slice(n, n, covariance));
    let mut values: Vec<f64> = eigen.eigenvalues.iter().copied().collect();
    let condition = repair(&mut values, |add| {
        for i in 0..n {
            covariance[i * n + i] += add;
        }
    });
    if condition.is_nan() {
        return reset(covariance, n, true);
    }
    let vectors = &eigen.eigenvectors;
    let basis = (0..n)
        .flat_map(|i| (0..n).map(move |k| vectors[(i, k)]))
        .collect();
    Decomposition {
        basis,
        scales: values.iter().map(|v| v.sqrt()).collect(),
        condition,
    }
}

/// The scales of a diagonal covariance (separable CMA-ES): `D_i = sqrt(C_ii)`, with the same
/// repair as [`decompose_full`].
pub(crate) fn decompose_diagonal(covariance: &mut [f64]) -> Decomposition {
    let mut values = covariance.to_vec();
    let condition = repair(&mut values, |add| {
        for c in covariance.iter_mut() {
            *c += add;
        }
    });
    if condition.is_nan() {
        let n = covariance.len();
        return reset(covariance, n, false);
    }
    Decomposition {
        basis: Vec::new(),
        scales: values.iter().map(|v| v.sqrt()).collect(),
        condition,
    }
}

/// The raw condition number of the eigenvalues `values`; loads them (and, through
/// `add_to_diagonal`, the covariance) so that the condition is at most [`MAX_CONDITION`].
/// NaN when the largest eigenvalue is not a positive finite number, which no finite update
/// produces but which the caller answers with a reset rather than a NaN.
fn repair(values: &mut [f64], add_to_diagonal: impl FnOnce(f64)) -> f64 {
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    if !(max.is_finite() && max > 0.0) {
        return f64::NAN;
    }
    let condition = if min > 0.0 { max / min } else { f64::INFINITY };
    if condition > MAX_CONDITION {
        let add = max / MAX_CONDITION - min;
        values.iter_mut().for_each(|v| *v += add);
        add_to_diagonal(add);
    }
    condition
}

/// The identity covariance, written into `covariance`.
fn reset(covariance: &mut [f64], n: usize, full: bool) -> Decomposition {
    let identity = |i: usize, j: usize| if i == j { 1.0 } else { 0.0 };
    let basis: Vec<f64> = (0..n * n).map(|k| identity(k / n, k % n)).collect();
    if full {
        covariance.copy_from_slice(&basis);
    } else {
        covariance.fill(1.0);
    }
    Decomposition {
        basis: if full { basis } else { Vec::new() },
        scales: vec![1.0; n],
        condition: 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `B D^2 B^T` rebuilds the covariance and `B` is orthonormal.
    #[test]
    fn decomposition_rebuilds_the_covariance() {
        let n = 3;
        let mut c = vec![4.0, 1.0, 0.5, 1.0 + 1e-15, 3.0, 0.2, 0.5, 0.2, 2.0];
        let d = decompose_full(&mut c, n);
        assert_eq!(c[3], c[1], "made symmetric");
        for i in 0..n {
            for j in 0..n {
                let rebuilt: f64 = (0..n)
                    .map(|k| d.basis[i * n + k] * d.scales[k].powi(2) * d.basis[j * n + k])
                    .sum();
                assert!((rebuilt - c[i * n + j]).abs() < 1e-12, "{i} {j}");
                let dot: f64 = (0..n)
                    .map(|k| d.basis[k * n + i] * d.basis[k * n + j])
                    .sum();
                assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
        assert!(d.condition > 1.0 && d.condition < 10.0);
    }

    #[test]
    fn ill_conditioned_and_degenerate_covariances_are_repaired() {
        // Rank one: eigenvalues 2 and 0 (or a rounding error either side of 0).
        let mut c = vec![1.0, 1.0, 1.0, 1.0];
        let d = decompose_full(&mut c, 2);
        assert!(d.condition > MAX_CONDITION, "{}", d.condition);
        let (lo, hi) = (d.scales[0].min(d.scales[1]), d.scales[0].max(d.scales[1]));
        assert!(lo > 0.0 && (hi * hi / (lo * lo) - MAX_CONDITION).abs() < 1e3);
        assert!(c[0] > 1.0 && c[1] == 1.0);

        let mut diagonal = vec![1.0, 1e-20, 4.0];
        let d = decompose_diagonal(&mut diagonal);
        assert!((d.condition - 4e20).abs() < 1e6);
        assert!(d.scales.iter().all(|s| *s > 0.0));

        let mut zero = vec![0.0; 4];
        let d = decompose_full(&mut zero, 2);
        assert_eq!(zero, [1.0, 0.0, 0.0, 1.0]);
        assert_eq!(d.scales, [1.0, 1.0]);
    }
}
