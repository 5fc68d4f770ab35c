//! The sign test: do a group's runs lie above a single reference (a baseline controller's
//! fitness) more or less often than chance? Runs equal to the reference are dropped; the
//! two-sided p value is the exact binomial one for a fair coin, as SciPy's
//! `binomtest(k, n, 0.5)` gives it (twice the smaller tail, at most 1).
//!
//! A baseline is one controller, not a group, so Mann-Whitney does not apply; the sign test
//! asks only the question a reader has of it: do evolved runs beat it more often than not?

/// ln C(n, k), by summing logarithms (exact enough for the counts of replicates).
fn ln_choose(n: u64, k: u64) -> f64 {
    let k = k.min(n - k);
    (0..k)
        .map(|i| ((n - i) as f64).ln() - ((i + 1) as f64).ln())
        .sum()
}

/// The two-sided p value of the sign test for `above` runs above the reference and `below`
/// below it (1 when there is no run besides ties).
pub fn sign_test(above: u64, below: u64) -> f64 {
    let n = above + below;
    if n == 0 {
        return 1.0;
    }
    let k = above.min(below);
    let ln_half = -(n as f64) * std::f64::consts::LN_2;
    let tail: f64 = (0..=k).map(|i| (ln_choose(n, i) + ln_half).exp()).sum();
    (2.0 * tail).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `scipy.stats.binomtest(k, n, 0.5).pvalue` (SciPy 1.17).
    #[test]
    fn p_values_match_scipy() {
        let cases = [
            (3, 20, 0.0025768280029296875),
            (10, 20, 1.0),
            (0, 20, 1.9073486328125e-06),
            (17, 20, 0.0025768280029296875),
            (1, 1, 1.0),
            (0, 5, 0.0625),
            (7, 12, 0.7744140625),
            (20, 20, 1.9073486328125e-06),
            (29, 60, 0.8974218269914307),
        ];
        for (above, n, scipy) in cases {
            let p = sign_test(above, n - above);
            assert!(
                (p - scipy).abs() <= 1e-12 * scipy.max(1e-300),
                "{above}/{n}: {p} vs {scipy}"
            );
        }
        assert_eq!(sign_test(0, 0), 1.0);
    }
}
