//! A bootstrap interval of A12: both samples resampled with replacement, A12 of each resample,
//! and the 2.5% and 97.5% quantiles of those (the percentile method, as
//! `scipy.stats.bootstrap(..., method="percentile")`). The draws come from their own named
//! stream ([`Purpose::Bootstrap`]), so a report's intervals are the same bits on every run.

use crate::a12::a12;
use crate::quantiles::quantile;
use ares_rng::{Purpose, RngKey};
use rand::RngExt;

/// Resamples per interval: the quantiles' own Monte Carlo error is then about 0.01 in A12.
pub const RESAMPLES: usize = 2000;

/// The 95% percentile-bootstrap interval of `a12(x, y)` from the stream of `key`, as
/// `[low, high]`. None if either sample is empty or holds NaN.
pub fn a12_interval(x: &[f64], y: &[f64], key: RngKey) -> Option<[f64; 2]> {
    a12(x, y)?;
    let mut rng = key.stream(Purpose::Bootstrap);
    let (mut xs, mut ys) = (vec![0.0; x.len()], vec![0.0; y.len()]);
    let mut values = Vec::with_capacity(RESAMPLES);
    for _ in 0..RESAMPLES {
        for v in &mut xs {
            *v = x[rng.random_range(0..x.len())];
        }
        for v in &mut ys {
            *v = y[rng.random_range(0..y.len())];
        }
        values.push(a12(&xs, &ys)?);
    }
    Some([quantile(&values, 0.025)?, quantile(&values, 0.975)?])
}

#[cfg(test)]
mod tests {
    use super::*;

    const X: [f64; 10] = [0.61, 0.55, 0.58, 0.63, 0.57, 0.6, 0.52, 0.59, 0.62, 0.56];
    const Y: [f64; 10] = [0.54, 0.57, 0.5, 0.53, 0.58, 0.51, 0.55, 0.49, 0.56, 0.52];

    /// scipy 1.17's `bootstrap((X, Y), a12, vectorized=False, paired=False,
    /// n_resamples=200000, method="percentile", random_state=1)`: [0.665, 0.985]; ours may
    /// differ by the Monte Carlo error of 2000 resamples.
    #[test]
    fn the_interval_matches_scipy_within_its_monte_carlo_error() {
        let [low, high] = a12_interval(&X, &Y, RngKey::from_seed(1)).unwrap();
        assert!((low - 0.665).abs() < 0.02, "low {low}");
        assert!((high - 0.985).abs() < 0.02, "high {high}");
        let point = a12(&X, &Y).unwrap();
        assert!(low < point && point < high, "{low} < {point} < {high}");
    }

    #[test]
    fn the_interval_is_a_pure_function_of_the_key_and_narrows_with_more_runs() {
        let key = RngKey::from_seed(7);
        assert_eq!(a12_interval(&X, &Y, key), a12_interval(&X, &Y, key));
        assert_ne!(
            a12_interval(&X, &Y, key),
            a12_interval(&X, &Y, RngKey::from_seed(8))
        );
        let (x4, y4): (Vec<f64>, Vec<f64>) = (X.repeat(4), Y.repeat(4));
        let [a, b] = a12_interval(&X, &Y, key).unwrap();
        let [c, d] = a12_interval(&x4, &y4, key).unwrap();
        assert!(d - c < b - a, "[{c}, {d}] within [{a}, {b}]");
        assert_eq!(a12_interval(&[], &Y, key), None);
        assert_eq!(a12_interval(&[f64::NAN], &Y, key), None);
    }

    #[test]
    fn identical_samples_give_a_point_at_one_half() {
        assert_eq!(
            a12_interval(&[1.0; 5], &[1.0; 5], RngKey::from_seed(3)),
            Some([0.5, 0.5])
        );
    }
}
