//! The Mann-Whitney U test (Wilcoxon rank-sum test) of two independent samples, two-sided,
//! computed as SciPy's `scipy.stats.mannwhitneyu(x, y, alternative='two-sided')` does with its
//! defaults (`use_continuity=True`, `method='auto'`, SciPy 1.17):
//!
//! - U is the statistic of `x`: the sum of the ranks of `x` in the pooled sample (tied values
//!   sharing their average rank) minus n1 (n1 + 1) / 2; it counts the pairs (xi, yj) with
//!   xi > yj, ties counting one half.
//! - The p value is twice the probability, under the null hypothesis, of a U at least as far
//!   from its mean n1 n2 / 2 as the larger of U and n1 n2 - U, capped at 1.
//! - 'auto' takes the exact distribution of U when either sample has at most 8 values and no
//!   value occurs twice in the pooled sample; otherwise the normal approximation, with the tie
//!   correction of the variance and a continuity correction of 1/2 towards the mean.
//!
//! The exact frequencies are counted in 128-bit integers; for samples too large for them (the
//! smaller of at most 8, the other of hundreds of thousands) the normal approximation is used.

use serde::{Deserialize, Serialize};

/// How the p value was computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The exact null distribution of U (small samples without ties).
    Exact,
    /// The normal approximation with tie and continuity corrections.
    Asymptotic,
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Method::Exact => "exact",
            Method::Asymptotic => "asymptotic",
        })
    }
}

/// The result of a two-sided Mann-Whitney U test.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MannWhitney {
    /// The U statistic of the first sample (SciPy's `statistic`).
    pub u: f64,
    /// The two-sided p value.
    pub p: f64,
    /// How `p` was computed.
    pub method: Method,
}

/// The two-sided Mann-Whitney U test of `x` against `y`, as SciPy computes it (see the module
/// docs). None if either sample is empty or holds NaN.
pub fn mann_whitney_u(x: &[f64], y: &[f64]) -> Option<MannWhitney> {
    if x.is_empty() || y.is_empty() || x.iter().chain(y).any(|v| v.is_nan()) {
        return None;
    }
    let (n1, n2) = (x.len(), y.len());
    let (ranks, ties) = average_ranks(&[x, y].concat());
    let r1: f64 = ranks[..n1].iter().sum();
    let u1 = r1 - (n1 * (n1 + 1)) as f64 / 2.0;
    let u2 = (n1 * n2) as f64 - u1;
    let u = u1.max(u2);
    let tied = ties.iter().any(|&t| t > 1);
    let exact = if (n1 <= 8 || n2 <= 8) && !tied {
        exact_sf(n1, n2, u as u64).map(|sf| (2.0 * sf).min(1.0))
    } else {
        None
    };
    Some(match exact {
        Some(p) => MannWhitney {
            u: u1,
            p,
            method: Method::Exact,
        },
        None => MannWhitney {
            u: u1,
            p: asymptotic_p(u, n1, n2, &ties),
            method: Method::Asymptotic,
        },
    })
}

/// The ranks (1-based, ties sharing their average rank) of `values` in their order, and the
/// sizes of the groups of equal values (1 for a value occurring once).
fn average_ranks(values: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut ranks = vec![0.0; values.len()];
    let mut ties = Vec::new();
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && values[order[end]] == values[order[start]] {
            end += 1;
        }
        // Positions start..end (0-based) share the rank mean of start+1..=end.
        let rank = (start + 1 + end) as f64 / 2.0;
        for &i in &order[start..end] {
            ranks[i] = rank;
        }
        ties.push(end - start);
        start = end;
    }
    (ranks, ties)
}

/// P(U >= `u`) under the null hypothesis for samples of sizes `n1` and `n2` without ties, for
/// `u` >= n1 n2 / 2: by symmetry, P(U <= n1 n2 - u). The frequencies of U are the coefficients
/// of the Gaussian binomial coefficient [n1 + n2 choose m]_q, m = min(n1, n2), counted exactly
/// in integers. None if they do not fit in 128 bits (samples of many thousands).
fn exact_sf(n1: usize, n2: usize, u: u64) -> Option<f64> {
    let (m, n) = (n1.min(n2), n1.max(n2));
    let k = (n1 * n2) as u64 - u;
    let k = usize::try_from(k).ok()?;
    // counts[v]: the number of arrangements with U = v, for v <= k.
    let mut counts = vec![0u128; k + 1];
    counts[0] = 1;
    let mut total: u128 = 1;
    for i in 1..=m {
        // Times 1 / (1 - q^i), then times (1 - q^(n + i)).
        for v in i..=k {
            counts[v] = counts[v].checked_add(counts[v - i])?;
        }
        for v in (n + i..=k).rev() {
            counts[v] -= counts[v - n - i];
        }
        // total = C(n + i, i)
        total = total.checked_mul((n + i) as u128)? / i as u128;
    }
    let mut below: u128 = 0;
    for c in &counts {
        below = below.checked_add(*c)?;
    }
    Some(below as f64 / total as f64)
}

/// The two-sided p value of `u` (the larger of U1 and U2) by the normal approximation, with
/// the tie correction of the variance and the continuity correction, as SciPy computes it.
fn asymptotic_p(u: f64, n1: usize, n2: usize, ties: &[usize]) -> f64 {
    let mu = (n1 * n2) as f64 / 2.0;
    let n = (n1 + n2) as f64;
    let tie_term: f64 = ties.iter().map(|&t| (t as f64).powi(3) - t as f64).sum();
    let s = ((n1 * n2) as f64 / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)))).sqrt();
    if s.is_nan() || s <= 0.0 {
        // Every value equal: no evidence of a difference.
        return 1.0;
    }
    let z = (u - mu - 0.5) / s;
    (2.0 * normal_cdf(-z)).clamp(0.0, 1.0)
}

/// The standard normal distribution function, as Cephes' `ndtr` (SciPy's `special.ndtr`)
/// computes it from erf and erfc.
fn normal_cdf(a: f64) -> f64 {
    let x = a * std::f64::consts::FRAC_1_SQRT_2;
    let z = x.abs();
    if z < std::f64::consts::FRAC_1_SQRT_2 {
        0.5 + 0.5 * libm::erf(x)
    } else {
        let y = 0.5 * libm::erfc(z);
        if x > 0.0 { 1.0 - y } else { y }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_close(got: f64, want: f64, what: &str) {
        let scale = want.abs().max(f64::MIN_POSITIVE);
        assert!(
            (got - want).abs() <= 1e-12 * scale,
            "{what}: got {got:e}, SciPy gives {want:e}"
        );
    }

    /// Checks `mann_whitney_u(x, y)` against SciPy's U, p and path.
    fn assert_scipy(x: &[f64], y: &[f64], u: f64, p: f64, method: Method) {
        let r = mann_whitney_u(x, y).expect("non-empty samples without NaN");
        assert_eq!(r.u, u, "U of {x:?} against {y:?}");
        assert_close(r.p, p, "p");
        assert_eq!(r.method, method);
    }

    #[test]
    fn separated_samples_by_hand() {
        // x entirely below y: no pair with x > y, so U = 0; exact p = 2 / C(5, 2) = 0.2.
        let r = mann_whitney_u(&[1.0, 2.0, 3.0], &[4.0, 5.0]).unwrap();
        assert_eq!((r.u, r.method), (0.0, Method::Exact));
        assert!((r.p - 0.2).abs() < 1e-15);
        // Swapped: U = n1 n2 = 6, same p.
        let r = mann_whitney_u(&[4.0, 5.0], &[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(r.u, 6.0);
        assert!((r.p - 0.2).abs() < 1e-15);
    }

    #[test]
    fn ties_count_one_half_by_hand() {
        // Pairs (x, y): (1,1) tie, (1,3) less, (2,1) greater, (2,3) less: U = 1 + 0.5.
        let r = mann_whitney_u(&[1.0, 2.0], &[1.0, 3.0]).unwrap();
        assert_eq!((r.u, r.method), (1.5, Method::Asymptotic));
    }

    // The expected values below were computed once with SciPy 1.17.1 (numpy 2.4.6):
    //     from scipy.stats import mannwhitneyu
    //     r = mannwhitneyu(x, y, alternative='two-sided')   # method='auto'
    //     print(repr(float(r.statistic)), repr(float(r.pvalue)))

    #[test]
    fn exact_path_matches_scipy() {
        // 0.08225108225108226 = 2 * 19 / C(11, 5)
        assert_scipy(
            &[1.2, 3.4, 0.5, 2.2, 5.1],
            &[4.0, 6.3, 2.9, 7.7, 3.3, 8.1],
            5.0,
            0.08225108225108226,
            Method::Exact,
        );
        // One sample of 3, the other of 20: still exact.
        assert_scipy(
            &[0.31, 0.72, 0.05],
            &[
                0.11, 0.22, 0.33, 0.44, 0.55, 0.66, 0.77, 0.88, 0.99, 1.1, 1.21, 1.32, 1.43, 1.54,
                1.65, 1.76, 1.87, 1.98, 2.09, 2.2,
            ],
            8.0,
            0.04630152456239412,
            Method::Exact,
        );
        assert_scipy(&[1.0, 2.0, 3.0], &[4.0, 5.0], 0.0, 0.2, Method::Exact);
    }

    #[test]
    fn asymptotic_path_with_ties_matches_scipy() {
        assert_scipy(
            &[1.0, 2.0, 2.0, 3.0, 3.0, 3.0, 4.0, 5.0, 9.0, 10.0],
            &[2.0, 3.0, 4.0, 4.0, 5.0, 6.0, 6.0, 7.0, 8.0, 8.0, 11.0],
            33.0,
            0.12740537338179253,
            Method::Asymptotic,
        );
        // Small samples, but tied: asymptotic.
        assert_scipy(
            &[0.5, 0.5, 0.7],
            &[0.5, 0.9, 1.0, 1.0],
            2.0,
            0.19474217283959172,
            Method::Asymptotic,
        );
        // Every value equal: p = 1.
        assert_scipy(&[1.0, 1.0, 1.0], &[1.0, 1.0], 3.0, 1.0, Method::Asymptotic);
    }

    #[test]
    fn asymptotic_path_without_ties_matches_scipy() {
        // Both samples larger than 8.
        assert_scipy(
            &[0.13, 0.92, 0.41, 0.77, 0.05, 0.66, 0.38, 0.29, 0.84, 0.51],
            &[
                0.95, 0.62, 0.71, 0.88, 0.47, 0.99, 0.58, 0.81, 0.74, 0.69, 0.91, 0.36,
            ],
            33.0,
            0.08057521395813547,
            Method::Asymptotic,
        );
    }

    #[test]
    fn empty_or_nan_samples_are_not_tested() {
        assert!(mann_whitney_u(&[], &[1.0]).is_none());
        assert!(mann_whitney_u(&[1.0], &[f64::NAN]).is_none());
    }

    #[test]
    fn exact_distribution_by_hand() {
        // P(U >= n1 n2) = 1 / C(n1 + n2, n1): one arrangement of 330.
        assert_eq!(exact_sf(4, 7, 28), Some(1.0 / 330.0));
        // Sizes 3 and 3: U = 0..9 occurs 1, 1, 2, 3, 3, 3, 3, 2, 1, 1 times in 20.
        assert_eq!(exact_sf(3, 3, 8), Some(2.0 / 20.0));
        assert_eq!(exact_sf(3, 3, 5), Some(10.0 / 20.0));
    }
}
