//! A distribution-free confidence interval of a median, from order statistics.

use serde::{Deserialize, Serialize};

/// An interval `[low, high]` between two order statistics of a sample and the probability
/// that it covers the population's median.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MedianInterval {
    /// The lower end, the k-th smallest value.
    pub low: f64,
    /// The upper end, the k-th largest value.
    pub high: f64,
    /// Its coverage, P(X(k) <= median <= X(n-k+1)) = 1 - 2 P(Binomial(n, 1/2) < k).
    pub coverage: f64,
}

/// The narrowest interval `[X(k), X(n+1-k)]` whose coverage is at least 95%, or the whole
/// sample's range `[min, max]` with its (lower) coverage when even that falls short (fewer
/// than 6 values). None for an empty sample or one holding NaN.
pub fn median_interval(values: &[f64]) -> Option<MedianInterval> {
    if values.is_empty() || values.iter().any(|v| v.is_nan()) {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    // P(Binomial(n, 1/2) = i) for i = 0..n, summed from below.
    let mut below = 0.0; // P(B < k)
    let mut coverage_of = Vec::with_capacity(n / 2 + 1);
    let mut p = 0.5f64.powi(n as i32); // P(B = 0)
    for k in 1..=n.div_ceil(2) {
        below += p;
        coverage_of.push((k, 1.0 - 2.0 * below));
        p *= (n - (k - 1)) as f64 / k as f64;
    }
    let (k, coverage) = coverage_of
        .iter()
        .rev()
        .find(|&&(_, c)| c >= 0.95)
        .copied()
        .unwrap_or((1, coverage_of[0].1));
    Some(MedianInterval {
        low: sorted[k - 1],
        high: sorted[n - k],
        coverage,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ten_values_give_the_second_and_ninth() {
        let v: Vec<f64> = (1..=10).map(f64::from).rev().collect();
        let ci = median_interval(&v).unwrap();
        assert_eq!((ci.low, ci.high), (2.0, 9.0));
        // 1 - 2 (1 + 10) / 1024
        assert!(
            (ci.coverage - (1.0 - 22.0 / 1024.0)).abs() < 1e-15,
            "{ci:?}"
        );
    }

    #[test]
    fn small_samples_fall_back_to_the_range() {
        let ci = median_interval(&[3.0, 1.0, 2.0, 5.0, 4.0]).unwrap();
        assert_eq!((ci.low, ci.high), (1.0, 5.0));
        assert!((ci.coverage - (1.0 - 2.0 / 32.0)).abs() < 1e-15);
        let six = median_interval(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
        assert_eq!((six.low, six.high), (1.0, 6.0));
        assert!(six.coverage >= 0.95);
        assert_eq!(median_interval(&[]), None);
        let one = median_interval(&[7.0]).unwrap();
        assert_eq!((one.low, one.high, one.coverage), (7.0, 7.0, 0.0));
    }
}
