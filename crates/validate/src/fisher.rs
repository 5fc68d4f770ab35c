//! Fisher's exact test of a 2 x 2 table: did two groups succeed (for example, solve a task) in
//! different proportions? The two-sided p value sums the hypergeometric probabilities of every
//! table with the same margins that is no more probable than the observed one, as SciPy's
//! `fisher_exact` does (with its relative tolerance of 1e-7 for ties of probability).

/// ln(n!) by summing logarithms (exact enough for the counts of replicates).
fn ln_factorial(n: u64) -> f64 {
    (2..=n).map(|k| (k as f64).ln()).sum()
}

/// The probability of `a` successes in the first group, with `row` runs in it, `col`
/// successes in all and `n` runs in all.
fn hypergeometric(a: u64, row: u64, col: u64, n: u64) -> f64 {
    let ln = ln_factorial(row) + ln_factorial(n - row) + ln_factorial(col) + ln_factorial(n - col)
        - ln_factorial(n)
        - ln_factorial(a)
        - ln_factorial(row - a)
        - ln_factorial(col - a)
        - ln_factorial(n - row + a - col);
    ln.exp()
}

/// The two-sided p value of Fisher's exact test for `a_solved` of `a_n` against `b_solved` of
/// `b_n`. None if a count exceeds its group.
pub fn fisher_exact(a_solved: u64, a_n: u64, b_solved: u64, b_n: u64) -> Option<f64> {
    if a_solved > a_n || b_solved > b_n {
        return None;
    }
    let (row, col, n) = (a_n, a_solved + b_solved, a_n + b_n);
    let lo = col.saturating_sub(n - row);
    let hi = row.min(col);
    if lo == hi {
        // One table has these margins: nothing could have come out otherwise.
        return Some(1.0);
    }
    let observed = hypergeometric(a_solved, row, col, n);
    let p: f64 = (lo..=hi)
        .map(|a| hypergeometric(a, row, col, n))
        .filter(|&p| p <= observed * (1.0 + 1e-7))
        .sum();
    Some(p.min(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_scipys_fisher_exact() {
        // scipy.stats.fisher_exact([[3, 1], [1, 3]]) -> p = 0.48571428571428527
        assert!((fisher_exact(3, 4, 1, 4).unwrap() - 0.485_714_285_714_285_7).abs() < 1e-12);
        // [[10, 0], [0, 10]]: 2 / C(20, 10) = 1.0825088224469026e-05
        let p = fisher_exact(10, 10, 0, 10).unwrap();
        assert!((p - 1.082_508_822_446_902_6e-5).abs() < 1e-15, "{p}");
        // [[7, 13], [1, 19]]: 0.0435960435960436 (exact rational arithmetic).
        let p = fisher_exact(7, 20, 1, 20).unwrap();
        assert!((p - 0.043_596_043_596_043_6).abs() < 1e-12, "{p}");
        // Equal proportions: p = 1.
        assert!((fisher_exact(5, 10, 5, 10).unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(fisher_exact(0, 10, 0, 10), Some(1.0));
        assert_eq!(fisher_exact(11, 10, 0, 10), None);
    }
}
